#include "physics/backend.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "physics/engine_limits.h"
#include "physics/error.h"
#include "util/format.h"

namespace gaitlab {

namespace {
std::string where(std::string_view backend, const char* what) {
  return "backend " + std::string(backend) + ": " + what;
}
}  // namespace

void PhysicsBackend::reset(const RobotDescription& robot, const WorldSettings& settings,
                           std::span<const BodyState> initial, double time) {
  built_ = false;  // a reset that throws leaves no world, not half of one
  if (!initial.empty() && initial.size() != robot.bodies.size()) {
    throw SimulationError(where(name(), "reset: initial pose has ") +
                          std::to_string(initial.size()) + " bodies, the robot has " +
                          std::to_string(robot.bodies.size()));
  }
  if (!(time >= 0.0 && time < std::numeric_limits<double>::infinity())) {
    throw SimulationError(where(name(), "reset: the start time ") + format_double(time) +
                          " s is not a time >= 0");
  }
  try {
    validate_for_engines(robot, settings);
  } catch (const SimulationError& e) {
    throw with_context(e, where(name(), "reset"));
  }
  if (!settings.terrain.flat() && !capabilities().terrain) {
    throw SimulationError(where(name(), "reset: terrain is not supported by this backend yet"));
  }
  for (std::size_t b = 0; b < initial.size(); ++b) {
    const BodyState& s = initial[b];
    for (double v : {s.x, s.y, s.angle, s.vx, s.vy, s.omega}) {
      if (!std::isfinite(v)) {
        throw SimulationError(where(name(), "reset: body '") + robot.bodies[b].name +
                              "' has a non-finite initial state");
      }
    }
  }
  robot_ = &robot;
  anchor_bodies_.clear();
  anchor_points_.clear();
  anchor_made_at_.clear();
  // Two feet; reserved so that anchoring a foot while stepping does not allocate.
  anchor_bodies_.reserve(std::max<std::size_t>(2, robot.bodies.size()));
  anchor_points_.reserve(std::max<std::size_t>(2, robot.bodies.size()));
  anchor_made_at_.reserve(std::max<std::size_t>(2, robot.bodies.size()));
  body_count_ = static_cast<int>(robot.bodies.size());
  joint_count_ = static_cast<int>(robot.joints.size());
  time_ = time;
  messages_.count = 0;
  messages_.first.clear();
  external_force_.assign(robot.bodies.size(), Vec2{});
  external_forces_ = 0;
  EngineMessageScope messages(messages_);
  DoReset(robot, settings, initial);
  built_ = true;
}

void PhysicsBackend::read_joints(std::span<JointState> out) const {
  require_world("read_joints");
  if (static_cast<int>(out.size()) != joint_count_) {
    throw SimulationError(where(name(), "read_joints: wrong number of joints"));
  }
  DoReadJoints(out);
}

void PhysicsBackend::step(std::span<const double> torques, double dt) {
  require_world("step");
  if (static_cast<int>(torques.size()) != joint_count_) {
    throw SimulationError(where(name(), "step: ") + std::to_string(torques.size()) +
                          " torques for " + std::to_string(joint_count_) + " joints");
  }
  if (!(dt > 0.0)) throw SimulationError(where(name(), "step: dt must be > 0"));
  for (std::size_t j = 0; j < torques.size(); ++j) {
    if (!std::isfinite(torques[j])) {
      const JointDesc& joint = robot_->joints[j];
      throw SimulationError(where(name(), "step: joint '") + joint.name + "' (child body '" +
                            robot_->bodies[joint.child].name + "') has a non-finite torque " +
                            format_double(torques[j]) + " at t = " + format_double(time_) + " s");
    }
  }
  EngineMessageScope messages(messages_);
  DoStep(torques, dt);
  time_ += dt;
}

void PhysicsBackend::read_state(State& out) const {
  require_world("read_state");
  DoReadState(out);
  out.time = time_;
  read_anchors(out);
}

void PhysicsBackend::read_anchors(State& out) const {
  out.anchors.assign(anchor_points_.begin(), anchor_points_.end());
  out.anchor_bodies.assign(anchor_bodies_.begin(), anchor_bodies_.end());
  out.anchor_forces.resize(anchor_bodies_.size());
  for (std::size_t i = 0; i < anchor_bodies_.size(); ++i) {
    out.anchor_forces[i] = time_ > anchor_made_at_[i] ? DoAnchorForce(anchor_bodies_[i]) : 0.0;
  }
}

void PhysicsBackend::set_external_force(int body, Vec2 force) {
  require_body(body, "set_external_force");
  if (!std::isfinite(force.x) || !std::isfinite(force.y)) {
    throw SimulationError(where(name(), "set_external_force: body '") + robot_->bodies[body].name +
                          "' gets a non-finite force");
  }
  const bool was = external_force_[body] != Vec2{}, is = force != Vec2{};
  external_forces_ += static_cast<int>(is) - static_cast<int>(was);
  external_force_[body] = force;
  DoSetExternalForce(body, force);
}

void PhysicsBackend::add_anchor(int body, Vec2 ground_point) {
  require_body(body, "add_anchor");
  if (!capabilities().foot_anchoring) {
    throw SimulationError(where(name(), "add_anchor: this backend has no foot anchoring"));
  }
  if (!std::isfinite(ground_point.x) || !std::isfinite(ground_point.y)) {
    throw SimulationError(where(name(), "add_anchor: body '") + robot_->bodies[body].name +
                          "' gets a non-finite anchor point");
  }
  if (robot_->bodies[body].fixed) {
    throw SimulationError(where(name(), "add_anchor: body '") + robot_->bodies[body].name +
                          "' is fixed");
  }
  remove_anchor(body);
  EngineMessageScope messages(messages_);
  DoAddAnchor(body, ground_point);
  anchor_bodies_.push_back(body);
  anchor_points_.push_back(ground_point);
  anchor_made_at_.push_back(time_);
}

void PhysicsBackend::remove_anchor(int body) {
  require_body(body, "remove_anchor");
  if (!capabilities().foot_anchoring) {
    throw SimulationError(where(name(), "remove_anchor: this backend has no foot anchoring"));
  }
  const auto it = std::find(anchor_bodies_.begin(), anchor_bodies_.end(), body);
  if (it == anchor_bodies_.end()) return;
  EngineMessageScope messages(messages_);
  DoRemoveAnchor(body);
  const auto i = it - anchor_bodies_.begin();
  anchor_bodies_.erase(it);
  anchor_points_.erase(anchor_points_.begin() + i);
  anchor_made_at_.erase(anchor_made_at_.begin() + i);
}

bool PhysicsBackend::has_anchor(int body) const {
  return std::find(anchor_bodies_.begin(), anchor_bodies_.end(), body) != anchor_bodies_.end();
}

void PhysicsBackend::DoAddAnchor(int, Vec2) {}
void PhysicsBackend::DoRemoveAnchor(int) {}
double PhysicsBackend::DoAnchorForce(int) const {
  return 0.0;
}

void PhysicsBackend::require_world(const char* what) const {
  if (!built_) throw SimulationError(where(name(), what) + ": no world (call reset first)");
}

void PhysicsBackend::require_body(int body, const char* what) const {
  require_world(what);
  if (body < 0 || body >= body_count_) {
    throw SimulationError(where(name(), what) + ": no body " + std::to_string(body));
  }
}

}  // namespace gaitlab
