#include "physics/simulation.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "physics/engine_limits.h"
#include "physics/error.h"
#include "util/format.h"

namespace gaitlab {

Simulation::Simulation(std::unique_ptr<PhysicsBackend> backend) : backend_(std::move(backend)) {}

void Simulation::reset(const RobotDescription& robot, const WorldSettings& settings,
                       std::span<const BodyState> initial) {
  if (settings.anchoring.enabled && !backend_->capabilities().foot_anchoring) {
    throw SimulationError("backend " + std::string(backend_->name()) +
                          ": foot anchoring is not supported by this backend");
  }
  anchoring_.reset();
  robot_ = nullptr;
  if (settings.anchoring.enabled) {
    // The ground's height at x: flat at ground_height, or the terrain's profile.
    FootAnchoring::GroundHeight ground = FootAnchoring::flat_ground(settings.ground_height);
    if (!settings.terrain.flat()) {
      ground = [base = settings.ground_height, terrain = settings.terrain](double x) {
        return base + terrain.height_at(x);
      };
    }
    anchoring_.emplace(robot, settings.anchoring, std::move(ground));
  }
  robot_ = &robot;
  settings_ = settings;
  backend_->reset(robot, settings, initial);
  const std::size_t joints = robot.joints.size();
  springs_.assign(joints, SpringCommand{});
  extra_torques_.assign(joints, 0.0);
  joints_.assign(joints, JointState{});
  torques_.assign(joints, 0.0);
  energy_ = 0.0;
  backend_->read_state(state_);
  update_anchors();
}

void Simulation::update_anchors() {
  if (!anchoring_) return;
  const std::span<const AnchorChange> changes = anchoring_->update(state_);
  if (changes.empty()) return;
  for (const AnchorChange& c : changes) {
    if (c.kind == AnchorChange::Kind::kAdd) {
      backend_->add_anchor(c.body, c.ground_point);
    } else {
      backend_->remove_anchor(c.body);
    }
  }
  backend_->read_anchors(state_);
}

void Simulation::substep(double dt) {
  backend_->read_joints(joints_);
  const std::vector<JointDesc>& descs = robot_->joints;
  double power = 0.0;  // W: the actuators' |torque x rate|, summed over the joints
  for (std::size_t j = 0; j < descs.size(); ++j) {
    if (!(std::abs(joints_[j].rate) <= kMaxJointRate)) blown_up(static_cast<int>(j));
    const SpringCommand& s = springs_[j];
    const double spring =
        s.stiffness * (s.rest - joints_[j].angle) - settings_.spring_damping * joints_[j].rate;
    const double limit = descs[j].max_torque;
    const double actuator = std::clamp(spring, -limit, limit);
    torques_[j] = actuator + extra_torques_[j];
    power += std::abs(actuator * joints_[j].rate);
  }
  energy_ += power * dt;
  backend_->step(torques_, dt);
}

void Simulation::step() {
  if (robot_ == nullptr) throw SimulationError("simulation: step before reset");
  const double dt = settings_.physics_dt();
  energy_ = 0.0;
  for (int i = 0; i < settings_.substeps; ++i) substep(dt);
  backend_->read_state(state_);
  check_finite();
  update_anchors();
}

void Simulation::blown_up(int joint) const {
  const JointDesc& j = robot_->joints[static_cast<std::size_t>(joint)];
  throw SimulationError("backend " + std::string(backend_->name()) + ": joint " +
                        quote_for_message(j.name) + " turns at " +
                        format_double(joints_[static_cast<std::size_t>(joint)].rate) +
                        " rad/s at t = " + format_double(backend_->time()) +
                        " s: the simulation has blown up (a body too light for the joint's "
                        "strength or damping at this timestep?)");
}

void Simulation::check_finite() const {
  for (std::size_t b = 0; b < state_.bodies.size(); ++b) {
    const BodyState& s = state_.bodies[b];
    for (double v : {s.x, s.y, s.angle, s.vx, s.vy, s.omega}) {
      if (!std::isfinite(v)) {
        std::ostringstream msg;
        msg << "backend " << backend_->name() << ": body '" << robot_->bodies[b].name
            << "' has a non-finite state at t = " << state_.time << " s";
        throw SimulationError(msg.str());
      }
    }
  }
}

}  // namespace gaitlab
