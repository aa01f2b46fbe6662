#include "robots/description.h"

#include <cmath>

namespace gaitlab {

Vec2 rotate(Vec2 v, double angle) {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

Vec2 to_local(Vec2 world, Vec2 position, double angle) {
  return rotate(world - position, -angle);
}

int RobotDescription::find_body(std::string_view body_name) const {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].name == body_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotDescription::find_joint(std::string_view joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

int RobotDescription::body_with_role(BodyRole role) const {
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    if (bodies[i].role == role) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> RobotDescription::driven_joints() const {
  std::vector<int> out;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    if (joints[j].driven()) out.push_back(static_cast<int>(j));
  }
  return out;
}

double RobotDescription::total_mass() const {
  double sum = 0.0;
  for (const BodyDesc& b : bodies) {
    if (!b.fixed) sum += b.mass.mass;
  }
  return sum;
}

}  // namespace gaitlab
