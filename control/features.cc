#include "control/features.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "control/error.h"
#include "util/format.h"

namespace gaitlab {
namespace {

int require_role(const RobotDescription& robot, BodyRole role, std::string_view role_name) {
  const int body = robot.body_with_role(role);
  if (body < 0) {
    throw ControllerError(robot_label(robot) + ": feature set 'seed26' needs a body with role '" +
                          std::string(role_name) + "', and none has it");
  }
  return body;
}

}  // namespace

std::string_view to_string(FeatureSet set) {
  switch (set) {
    case FeatureSet::kSeed26:
      return "seed26";
    case FeatureSet::kSeed26Terrain:
      return "seed26_terrain";
    case FeatureSet::kBodies:
      return "bodies";
  }
  return "unknown";
}

std::optional<FeatureSet> parse_feature_set(std::string_view name) {
  if (name == "seed26") return FeatureSet::kSeed26;
  if (name == "seed26_terrain") return FeatureSet::kSeed26Terrain;
  if (name == "bodies") return FeatureSet::kBodies;
  return std::nullopt;
}

std::string_view feature_set_names() {
  return "seed26, seed26_terrain, bodies";
}

void FeatureExtractor::set_ground(const WorldSettings& settings) {
  ground_height_ = settings.ground_height;
  terrain_ = settings.terrain;
}

FeatureExtractor::FeatureExtractor(const RobotDescription& robot, FeatureSet set,
                                   double clock_period)
    : set_(set), clock_period_(clock_period), mirror_(mirror_joints(robot)) {
  if (!(clock_period >= 0.0) || !std::isfinite(clock_period)) {
    throw ControllerError(robot_label(robot) + ": clock period " + format_double(clock_period) +
                          " s: must be 0 (no clock) or a positive number of seconds");
  }
  if (set != FeatureSet::kBodies) {
    head_ = require_role(robot, BodyRole::kHead, "head");
    left_foot_ = require_role(robot, BodyRole::kLeftFoot, "left_foot");
    right_foot_ = require_role(robot, BodyRole::kRightFoot, "right_foot");
  }
  bodies_.resize(robot.bodies.size());
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const BodyDesc& b = robot.bodies[i];
    bodies_[i].center = b.mass.center;
    bodies_[i].mass = b.fixed ? 0.0 : b.mass.mass;
    total_mass_ += bodies_[i].mass;
  }
  if (!(total_mass_ > 0.0)) {
    throw ControllerError(robot_label(robot) +
                          ": the centre of mass is undefined, the movable bodies have no mass");
  }
  // A prismatic joint's position is a length, never wrapped like an unlimited angle.
  for (const JointDesc& j : robot.joints) limited_.push_back(j.limited || j.prismatic());
  const auto coordinate = [](const JointDesc& j) {
    return (j.prismatic() ? "position:" : "angle:") + j.name;
  };
  if (set == FeatureSet::kBodies) {
    for (const JointDesc& j : robot.joints) {
      if (j.limited || j.prismatic()) {
        names_.push_back(coordinate(j));
      } else {
        names_.push_back("sin:" + j.name);
        names_.push_back("cos:" + j.name);
      }
      names_.push_back("rate:" + j.name);
    }
    for (const char* name : {"com_vx", "com_vy", "com_y"}) names_.emplace_back(name);
    for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
      if (bodies_[i].mass == 0.0) continue;
      for (const char* what : {"sin:", "cos:", "omega:", "y:"}) {
        names_.push_back(what + robot.bodies[i].name);
      }
    }
  } else {
    for (const JointDesc& j : robot.joints) names_.push_back(coordinate(j));
    for (const char* name : {"com_vx", "com_vy", "com_y", "right_foot_x", "right_foot_y",
                             "right_foot_angle", "left_foot_x", "left_foot_y", "left_foot_angle",
                             "head_x", "head_y", "head_vx", "head_vy"}) {
      names_.emplace_back(name);
    }
  }
  if (set == FeatureSet::kSeed26Terrain) {
    for (double d : kTerrainSampleOffsets) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "terrain:%+.2f", d);
      names_.emplace_back(buf);
    }
  }
  if (clock_period_ > 0.0) {
    names_.emplace_back("clock_sin");
    names_.emplace_back("clock_cos");
  }
  size_ = static_cast<int>(names_.size());
}

void FeatureExtractor::check(const State& state, std::span<double> out) const {
  if (state.bodies.size() != bodies_.size() || state.joints.size() != mirror_.size()) {
    throw ControllerError("features: the State has " + std::to_string(state.bodies.size()) +
                          " bodies and " + std::to_string(state.joints.size()) +
                          " joints, the robot " + std::to_string(bodies_.size()) + " and " +
                          std::to_string(mirror_.size()));
  }
  if (out.size() != static_cast<std::size_t>(size_)) {
    throw ControllerError("features: output has " + std::to_string(out.size()) +
                          " values, expected " + std::to_string(size_));
  }
}

FeatureExtractor::Point FeatureExtractor::centre_of(const State& state, int body) const {
  const BodyState& s = state.bodies[body];
  const Vec2 r = rotate(bodies_[body].center, s.angle);
  return {{s.x + r.x, s.y + r.y}, {s.vx - s.omega * r.y, s.vy + s.omega * r.x}, s.angle};
}

std::size_t FeatureExtractor::fill_bodies(const State& state, std::span<double> out) const {
  std::size_t k = 0;
  for (std::size_t j = 0; j < limited_.size(); ++j) {
    const double a = state.joints[j].angle;
    if (limited_[j]) {
      out[k++] = a;
    } else {
      out[k++] = std::sin(a);
      out[k++] = std::cos(a);
    }
    out[k++] = state.joints[j].rate;
  }
  const Point c = centre_of_mass(state);
  out[k++] = c.velocity.x;
  out[k++] = c.velocity.y;
  out[k++] = c.position.y;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].mass == 0.0) continue;
    const Point p = centre_of(state, static_cast<int>(i));
    out[k++] = std::sin(p.angle);
    out[k++] = std::cos(p.angle);
    out[k++] = state.bodies[i].omega;
    out[k++] = p.position.y;
  }
  return k;
}

FeatureExtractor::Point FeatureExtractor::centre_of_mass(const State& state) const {
  Point c;
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].mass == 0.0) continue;
    const Point p = centre_of(state, static_cast<int>(i));
    c.position = c.position + bodies_[i].mass * p.position;
    c.velocity = c.velocity + bodies_[i].mass * p.velocity;
  }
  c.position = (1.0 / total_mass_) * c.position;
  c.velocity = (1.0 / total_mass_) * c.velocity;
  return c;
}

void FeatureExtractor::fill(const State& state, std::span<double> out, bool mirrored) const {
  check(state, out);
  if (set_ == FeatureSet::kBodies) {
    if (mirrored) {
      throw ControllerError("features: feature set 'bodies' has no mirrored form");
    }
    const std::size_t k = fill_bodies(state, out);
    if (clock_period_ > 0.0) {
      const double phase = 2.0 * std::numbers::pi * state.time / clock_period_;
      out[k] = std::sin(phase);
      out[k + 1] = std::cos(phase);
    }
    return;
  }
  std::size_t k = 0;
  for (std::size_t j = 0; j < mirror_.size(); ++j) {
    const int source =
        mirrored && mirror_[j].partner >= 0 ? mirror_[j].partner : static_cast<int>(j);
    out[k++] = state.joints[source].angle;
  }

  const Point c = centre_of_mass(state);
  const Vec2 com = c.position;
  out[k++] = c.velocity.x;
  out[k++] = c.velocity.y;
  out[k++] = com.y;

  const int first_foot = mirrored ? left_foot_ : right_foot_;
  const int second_foot = mirrored ? right_foot_ : left_foot_;
  for (int foot : {first_foot, second_foot}) {
    const Point p = centre_of(state, foot);
    out[k++] = p.position.x - com.x;
    out[k++] = p.position.y;
    out[k++] = p.angle;
  }

  const Point head = centre_of(state, head_);
  out[k++] = head.position.x - com.x;
  out[k++] = head.position.y;
  out[k++] = head.velocity.x;
  out[k++] = head.velocity.y;

  if (set_ == FeatureSet::kSeed26Terrain) {
    for (double d : kTerrainSampleOffsets) {
      out[k++] = ground_height_ + terrain_.height_at(com.x + d) - com.y;
    }
  }
  if (clock_period_ > 0.0) {
    const double phase = 2.0 * std::numbers::pi * state.time / clock_period_;
    const double sign = mirrored ? -1.0 : 1.0;  // half a period on: sin and cos negated
    out[k++] = sign * std::sin(phase);
    out[k++] = sign * std::cos(phase);
  }
}

void FeatureExtractor::compute(const State& state, std::span<double> out) const {
  fill(state, out, false);
}

void FeatureExtractor::compute_mirrored(const State& state, std::span<double> out) const {
  fill(state, out, true);
}

}  // namespace gaitlab
