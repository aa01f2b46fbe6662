#include "physics/simulation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "physics/engine_limits.h"
#include "physics/error.h"
#include "physics/geometry.h"
#include "util/format.h"

namespace gaitlab {

Simulation::Simulation(std::unique_ptr<PhysicsBackend> backend) : backend_(std::move(backend)) {}

void Simulation::reset(const RobotDescription& robot, const WorldSettings& settings,
                       std::span<const BodyState> initial, double time) {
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
  backend_->reset(robot, settings, initial, time);
  const std::size_t joints = robot.joints.size();
  springs_.assign(joints, SpringCommand{});
  extra_torques_.assign(joints, 0.0);
  drives_.clear();
  for (const JointDesc& j : robot.joints) drives_.push_back(drive_of(j, settings));
  joints_.assign(joints, JointState{});
  torques_.assign(joints, 0.0);
  energy_ = 0.0;
  moving_mass_ = 0.0;
  for (const BodyDesc& b : robot.bodies) moving_mass_ += b.fixed ? 0.0 : b.mass.mass;
  passive_energy_.reset();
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

Simulation::JointDrive Simulation::drive_of(const JointDesc& joint, const WorldSettings& settings) {
  JointDrive d;
  if (!joint.prismatic()) {
    d.damping = settings.spring_damping;
    d.limit = joint.max_torque;
    d.max_rate = settings.explosion.angular_speed;
    d.wraps = !joint.limited;
    return d;
  }
  // A shock absorber's damper is a part of the leg, not of the actuator: it acts whatever the
  // spring's clamp, and on a passive joint, whose spring is its own, unclamped.
  d.linear = true;
  d.damping = joint.damping;
  d.max_rate = settings.explosion.speed;
  d.own_spring = !joint.actuated;
  d.limit = joint.actuated ? joint.max_torque : std::numeric_limits<double>::infinity();
  d.spring = SpringCommand{joint.stiffness, joint.rest};
  return d;
}

void Simulation::substep(double dt) {
  backend_->read_joints(joints_);
  double power = 0.0;  // W: the actuators' |torque x rate|, summed over the joints
  for (std::size_t j = 0; j < drives_.size(); ++j) {
    const JointDrive& d = drives_[j];
    const JointState& q = joints_[j];
    // Here, at the substep: an explicit spring on a body too light for it at this timestep
    // blows up within a control step, and ODE would go on to abort (dxLDLTRemove) once its
    // numbers lose all precision.
    if (!(std::abs(q.rate) <= d.max_rate)) joint_blown_up(j);
    const SpringCommand& s = d.own_spring ? d.spring : springs_[j];
    const double damper = d.damping * q.rate;
    const double spring =
        s.stiffness * spring_error(d.wraps, s.rest, q.angle) - (d.linear ? 0.0 : damper);
    const double actuator = std::clamp(spring, -d.limit, d.limit);
    torques_[j] = actuator - (d.linear ? damper : 0.0) + extra_torques_[j];
    if (!d.own_spring) power += std::abs(actuator * q.rate);
  }
  energy_ += power * dt;
  backend_->step(torques_, dt);
}

void Simulation::step() {
  if (robot_ == nullptr) throw SimulationError("simulation: step before reset");
  const double dt = settings_.physics_dt();
  if (!passive()) {
    passive_energy_.reset();
  } else if (!passive_energy_) {
    passive_energy_ = mechanical_energy(*robot_, settings_, state_);
  }
  energy_ = 0.0;
  for (int i = 0; i < settings_.substeps; ++i) substep(dt);
  backend_->read_state(state_);
  check_state();
  update_anchors();
}

bool Simulation::passive() const {
  for (std::size_t j = 0; j < springs_.size(); ++j) {
    if (!drives_[j].own_spring && springs_[j].stiffness != 0.0) return false;
  }
  for (double t : extra_torques_) {
    if (t != 0.0) return false;
  }
  return !backend_->has_external_forces();
}

void Simulation::check_state() const {
  const ExplosionLimits& limit = settings_.explosion;
  for (std::size_t b = 0; b < state_.bodies.size(); ++b) {
    const BodyDesc& body = robot_->bodies[b];
    const BodyState& s = state_.bodies[b];
    for (double v : {s.x, s.y, s.angle, s.vx, s.vy, s.omega}) {
      if (!std::isfinite(v)) blown_up(b, "has a non-finite state");
    }
    if (body.fixed) continue;
    const Vec2 c = center_of_mass(body, s), v = center_of_mass_velocity(body, s);
    // Squares first: the per-step path takes no square root unless a bound is passed.
    if (v.x * v.x + v.y * v.y > limit.speed * limit.speed) {
      blown_up(b, "moves at " + format_double(std::hypot(v.x, v.y)) +
                      " m/s, beyond explosion_speed (" + format_double(limit.speed) + " m/s)");
    }
    if (std::abs(s.omega) > limit.angular_speed) {
      blown_up(b, "turns at " + format_double(std::abs(s.omega)) +
                      " rad/s, beyond explosion_angular_speed (" +
                      format_double(limit.angular_speed) + " rad/s)");
    }
    if (c.x * c.x + c.y * c.y > limit.distance * limit.distance) {
      blown_up(b, "is " + format_double(std::hypot(c.x, c.y)) +
                      " m from the origin, beyond explosion_distance (" +
                      format_double(limit.distance) + " m)");
    }
  }
  if (!passive_energy_) return;
  const double gain = mechanical_energy(*robot_, settings_, state_) - *passive_energy_;
  if (!(gain > limit.energy_gain * moving_mass_)) return;
  // The body with the most kinetic energy is the one the engine threw.
  std::size_t fastest = 0;
  double most = -1.0;
  for (std::size_t b = 0; b < state_.bodies.size(); ++b) {
    const BodyDesc& body = robot_->bodies[b];
    if (body.fixed) continue;
    const Vec2 v = center_of_mass_velocity(body, state_.bodies[b]);
    const double kinetic = body.mass.mass * (v.x * v.x + v.y * v.y) +
                           body.mass.inertia * state_.bodies[b].omega * state_.bodies[b].omega;
    if (kinetic > most) most = kinetic, fastest = b;
  }
  blown_up(fastest, "moves in a passive scene whose energy rose by " +
                        format_double(gain / moving_mass_) +
                        " J/kg, beyond explosion_energy_gain (" + format_double(limit.energy_gain) +
                        " J/kg)");
}

void Simulation::blown_up(std::size_t body, const std::string& why) const {
  throw SimulationError("backend " + std::string(backend_->name()) + ": body " +
                        quote_for_message(robot_->bodies[body].name) + " " + why +
                        " at t = " + format_double(state_.time) + " s: the simulation blew up");
}

void Simulation::joint_blown_up(std::size_t joint) const {
  const bool linear = drives_[joint].linear;
  throw SimulationError(
      "backend " + std::string(backend_->name()) + ": joint " +
      quote_for_message(robot_->joints[joint].name) + (linear ? " slides at " : " turns at ") +
      format_double(joints_[joint].rate) +
      (linear
           ? " m/s, beyond explosion_speed (" + format_double(settings_.explosion.speed) + " m/s)"
           : " rad/s, beyond explosion_angular_speed (" +
                 format_double(settings_.explosion.angular_speed) + " rad/s)") +
      " at t = " + format_double(backend_->time()) + " s: the simulation blew up");
}

}  // namespace gaitlab
