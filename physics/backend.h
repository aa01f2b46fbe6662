// PhysicsBackend: what every engine must do, behind one interface. Each engine is one subclass
// in its own folder (physics/box2d/, physics/ode/, physics/bullet/, physics/mujoco/), registered
// by name in physics/registry.cc. The public methods are non-virtual: they check their inputs
// once, here, and call the private Do* overrides, so every backend gets the same checks for free.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "physics/engine_messages.h"
#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

// What a backend supports, so that a test can skip with a reason instead of failing.
struct Capabilities {
  bool foot_anchoring = false;     // can make and remove a ground anchor on a foot
  bool three_dimensional = false;  // a 3D engine held to the plane: z and tilt may leak
  bool terrain = false;            // builds WorldSettings::terrain (else only flat ground)
};

class PhysicsBackend {
 public:
  virtual ~PhysicsBackend() = default;
  PhysicsBackend(const PhysicsBackend&) = delete;
  PhysicsBackend& operator=(const PhysicsBackend&) = delete;

  // The registry name: "box2d", "ode", "bullet", "mujoco".
  std::string_view name() const { return DoName(); }
  Capabilities capabilities() const { return DoCapabilities(); }

  // Builds a fresh world for one episode from the description and the settings, throwing away
  // any previous one. `initial`, when not empty, holds one BodyState per body and replaces the
  // description's pose and its zero velocities (a non-finite value in it throws
  // SimulationError naming the body). The world's clock starts at `time` (a state taken over
  // from another episode goes on at its own time; a negative or non-finite time throws
  // SimulationError). The description must outlive the episode.
  void reset(const RobotDescription& robot, const WorldSettings& settings,
             std::span<const BodyState> initial = {}, double time = 0.0);

  // Joint angles and rates (a prismatic joint: its position along the axis, m, and its rate,
  // m/s; robots/description.h); cheap, called at every physics substep. out.size() == joints.
  void read_joints(std::span<JointState> out) const;
  // Applies one torque per joint (positive accelerates the child counter-clockwise relative to
  // the parent; the parent gets the reaction; a prismatic joint's is a force in N pushing the
  // child along the axis, at its anchor) for one substep of dt seconds, and advances.
  // A non-finite torque throws SimulationError naming the joint and its child body; it never
  // reaches the engine.
  void step(std::span<const double> torques, double dt);
  // Fills the whole engine-neutral State; read once per control step.
  void read_state(State& out) const;

  // A force (N) at the body's centre of mass, held over every following step until changed.
  void set_external_force(int body, Vec2 force);

  // Foot anchoring primitives. When to anchor is decided in physics/ (FootAnchoring); the
  // backend only makes and removes its engine's joint. Requires capabilities().foot_anchoring.
  //
  // add_anchor(body, p): from the next step on, the point of `body` that is at the world point
  // p now (p is on the ground, at or just below the body) keeps x = p.x: its horizontal
  // motion is blocked; its vertical motion and the body's rotation about it stay free (no
  // vertical force, no torque from the anchor). The horizontal force is limited to
  // settings.anchoring.max_force when that is finite (beyond it the body slides, resisted by
  // max_force), unlimited otherwise. The body keeps colliding with the ground. Anchoring a
  // body that already has an anchor replaces it (the old one is removed first). Called
  // between steps only.
  // remove_anchor(body): the body is free again; a body without an anchor is left alone.
  // reset() drops every anchor. read_state() lists the anchors in force in State::anchors.
  void add_anchor(int body, Vec2 ground_point);
  void remove_anchor(int body);
  bool has_anchor(int body) const;
  // Writes State::anchors, State::anchor_bodies and State::anchor_forces (read_state does this
  // too).
  void read_anchors(State& out) const;

  // What the engine said about itself since reset() (physics/engine_messages.h).
  const EngineMessages& engine_messages() const { return messages_; }
  // Whether any body has a non-zero external force (set_external_force): a driven scene.
  bool has_external_forces() const { return external_forces_ > 0; }

  int body_count() const { return body_count_; }
  int joint_count() const { return joint_count_; }
  double time() const { return time_; }

 protected:
  PhysicsBackend() = default;

 private:
  virtual std::string_view DoName() const = 0;
  virtual Capabilities DoCapabilities() const = 0;
  virtual void DoReset(const RobotDescription& robot, const WorldSettings& settings,
                       std::span<const BodyState> initial) = 0;
  virtual void DoReadJoints(std::span<JointState> out) const = 0;
  virtual void DoStep(std::span<const double> torques, double dt) = 0;
  virtual void DoReadState(State& out) const = 0;
  virtual void DoSetExternalForce(int body, Vec2 force) = 0;
  // Called by add_anchor / remove_anchor after their checks: DoAddAnchor only for a body that
  // has no anchor, DoRemoveAnchor only for one that has (the one DoAddAnchor made), never
  // during DoStep. DoReset must forget all anchors with the old world.
  virtual void DoAddAnchor(int body, Vec2 ground_point);
  virtual void DoRemoveAnchor(int body);
  // The horizontal force (N, +x) the anchor of `body` put on it in the last step; called only
  // for an anchor that has been through a step since it was made.
  virtual double DoAnchorForce(int body) const;

  void require_world(const char* what) const;
  void require_body(int body, const char* what) const;

  const RobotDescription* robot_ = nullptr;  // of the current episode, for messages
  int body_count_ = 0;
  int joint_count_ = 0;
  double time_ = 0.0;
  bool built_ = false;
  EngineMessages messages_;
  std::vector<Vec2> external_force_;  // per body, to count the non-zero ones
  int external_forces_ = 0;
  std::vector<int> anchor_bodies_;      // bodies with an anchor, in the order they got it
  std::vector<Vec2> anchor_points_;     // their ground points
  std::vector<double> anchor_made_at_;  // time_ when each was made: no force before a step
};

}  // namespace gaitlab
