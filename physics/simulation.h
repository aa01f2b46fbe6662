// Simulation: the engine-neutral stepping loop. The controller chooses, at the control rate, a
// spring (stiffness k, rest angle r) per joint; the spring torque k (r - a) - c w, clamped to
// the joint's strength, is re-evaluated from the current joint angle and rate at every physics
// substep, here and only here, over the backend's primitive "apply torques, advance dt". Why:
// an explicit spring on a light segment is unstable when k dt^2 / I is large (docs/engines.md: at
// 1/60 s the humanoid blows apart; at 8 substeps of 1/480 s it stands).
#pragma once

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "physics/backend.h"
#include "physics/foot_anchoring.h"

namespace gaitlab {

// A joint's spring. For a prismatic joint (robots/description.h) the same Hooke's law along its
// axis: k in N/m, r in metres.
struct SpringCommand {
  double stiffness = 0.0;  // k, N m/rad (N/m)
  double rest = 0.0;       // r, radians (joint angle convention), or metres
};

// The spring's error r - a for joint angle a. A joint without limits turns without end (the
// wheel robot's axle): its angle counts whole turns, but a rest angle is an orientation, so the
// error is taken the short way round, within [-pi, pi]. Otherwise a spring could not turn such a
// joint more than half a turn from its start, whatever rest angle a controller asked for. A
// prismatic joint's error is a length, never wrapped. `wraps`: a revolute joint without limits.
inline double spring_error(bool wraps, double rest, double angle) {
  const double error = rest - angle;
  return wraps ? std::remainder(error, 2.0 * std::numbers::pi) : error;
}

class Simulation {
 public:
  explicit Simulation(std::unique_ptr<PhysicsBackend> backend);

  // Builds a fresh episode (PhysicsBackend::reset: `initial` bodies, the clock from `time`).
  // Springs start at zero stiffness (a passive robot).
  void reset(const RobotDescription& robot, const WorldSettings& settings,
             std::span<const BodyState> initial = {}, double time = 0.0);

  // One spring per joint, held until changed; write them between control steps. A passive
  // prismatic joint (not JointDesc::driven) ignores its entry: its spring is the description's.
  std::span<SpringCommand> springs() { return springs_; }
  // Extra torque per joint, added after the spring's clamp (tests, scripted pushes).
  std::span<double> extra_torques() { return extra_torques_; }

  // Advances one control step (settings.substeps physics substeps), then reads the State and
  // checks it: a non-finite value, or a body past settings.explosion's bounds (too fast, too
  // far, or a passive scene gaining energy), throws SimulationError naming backend, body and
  // time.
  // With settings.anchoring.enabled, FootAnchoring then decides from that State which feet to
  // anchor or release, the backend makes and removes its joints (between steps, never inside
  // one), and State::anchors lists the anchors in force for the next control step. reset()
  // does the same after reading the initial State; as no engine has reported a contact before
  // its first step, a robot that starts standing has its feet anchored after the first
  // control step, the first State whose contacts press them. A joint turning faster than
  // settings.explosion.angular_speed at a substep throws SimulationError (blown up) there.
  void step();

  const State& state() const { return state_; }
  // J: the joints' actuator work in the last control step, the sum over joints and substeps of
  // |clamped spring torque x joint rate| dt (rates at the start of each substep); what an
  // energy cost of a gait counts (extra_torques, a disturbance, are not counted).
  double step_energy() const { return energy_; }
  const WorldSettings& settings() const { return settings_; }
  const RobotDescription& robot() const { return *robot_; }
  PhysicsBackend& backend() { return *backend_; }
  const PhysicsBackend& backend() const { return *backend_; }

 private:
  void substep(double dt);
  // A non-finite value or a body past settings.explosion's bounds throws (blown_up).
  void check_state() const;
  bool passive() const;
  [[noreturn]] void blown_up(std::size_t body, const std::string& why) const;
  // Throws the SimulationError of a joint turning faster than explosion.angular_speed.
  [[noreturn]] void joint_blown_up(std::size_t joint) const;
  void update_anchors();

  // How each joint's force is made at a substep, fixed for the episode: the spring's damping,
  // its clamp, the rate beyond which the joint has blown up, and a passive prismatic joint's
  // own spring.
  struct JointDrive {
    double damping = 0.0;     // revolute: spring_damping, inside the clamp; prismatic: its damper
    double limit = 0.0;       // the clamp of the spring (max_torque, max_force; inf when passive)
    double max_rate = 0.0;    // rad/s or m/s: explosion.angular_speed or explosion.speed
    bool linear = false;      // prismatic: the damper acts outside the clamp
    bool own_spring = false;  // passive prismatic: `spring` instead of springs_[j]
    bool wraps = false;       // a revolute joint without limits: spring_error's short way round
    SpringCommand spring;
  };
  static JointDrive drive_of(const JointDesc& joint, const WorldSettings& settings);

  std::unique_ptr<PhysicsBackend> backend_;
  const RobotDescription* robot_ = nullptr;
  WorldSettings settings_;
  std::vector<SpringCommand> springs_;
  std::vector<double> extra_torques_;
  std::vector<JointDrive> drives_;
  std::vector<JointState> joints_;  // scratch, reused every substep
  std::vector<double> torques_;     // scratch, reused every substep
  State state_;
  double energy_ = 0.0;
  double moving_mass_ = 0.0;  // kg, of the bodies that are not fixed
  // The mechanical energy when the scene last became passive; empty while it is driven.
  std::optional<double> passive_energy_;
  std::optional<FootAnchoring> anchoring_;  // when settings.anchoring.enabled
};

}  // namespace gaitlab
