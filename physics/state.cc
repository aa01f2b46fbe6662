#include "physics/state.h"

namespace gaitlab {

double State::normal_force(int body) const {
  double sum = 0.0;
  for (const ContactPoint& c : contacts) {
    if (c.body == body) sum += c.normal_force;
  }
  return sum;
}

bool State::in_contact(int body) const {
  for (const ContactPoint& c : contacts) {
    if (c.body == body) return true;
  }
  return false;
}

}  // namespace gaitlab
