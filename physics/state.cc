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

double State::normal_force_between(int a, int b) const {
  double sum = 0.0;
  for (const BodyContact& c : body_contacts) {
    if ((c.body_a == a && c.body_b == b) || (c.body_a == b && c.body_b == a)) {
      sum += c.normal_force;
    }
  }
  return sum;
}

}  // namespace gaitlab
