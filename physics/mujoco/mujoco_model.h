// The MuJoCo model of a RobotDescription, shared by the backend and the bare loop so that both
// step the very same mjModel: the MJCF text (built in memory), its compilation through an
// mjVFS, and where each description body and joint ended up in it. MuJoCo's headers are
// included only in this folder.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "physics/mujoco/mujoco_options.h"
#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

// MuJoCo's kinematic tree for the description's bodies. Bodies joined by the description's
// joints become one tree, as in MuJoCo's walker2d: its root has slide x, slide z and a hinge
// about y (the description's plane x-y is MuJoCo's x-z; counter-clockwise is about -y), every
// other body a hinge at the joint's anchor (a prismatic joint: a slide along its axis, whose
// qpos is the description's joint position either way round). A fixed body is welded to the
// world, and a joint whose parent is the ground or a fixed body hangs its child from it.
struct MujocoLink {
  enum Kind { kFixed, kRoot, kHinge, kSlide };
  Kind kind = kFixed;
  int body = 0;       // description body
  int parent = -1;    // description body it hangs from (kHinge), -1: the world
  int joint = -1;     // description joint of a kHinge
  double rho = 0.0;   // its frame's angle relative to the parent's at joint angle 0
  double sign = 1.0;  // -1 when the description's child is MuJoCo's parent (the hinge flips)
  // A kHinge's anchor in its parent's frame (the world's: a world point); a kFixed's position.
  Vec2 at_parent;
  Vec2 at_body;        // and in its own
  double angle = 0.0;  // a kFixed body's angle
  // A kSlide's axis, in the body's own frame (MJCF's joint axis) and in its parent's, pointing
  // where the description's joint position grows.
  Vec2 axis_body, axis_parent;
  int qpos = 0, dof = 0;  // a kRoot's three (x, z, angle) or a kHinge's or kSlide's one
};

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// A foot's anchor (physics/backend.h add_anchor): a spatial tendon from a site on the foot to a
// site on the world kAnchorLever metres ahead at the same height, whose length then measures
// the foot point's horizontal motion (a vertical motion dz changes it by dz^2 / 2 lever only).
// Held by a tendon equality (unlimited force) or the tendon's friction loss (max_force).
inline constexpr double kAnchorLever = 1000.0;
struct MujocoAnchor {
  int foot_site = -1, world_site = -1, tendon = -1, equality = -1;
};

// A limited hinge: MuJoCo's joint id and the description's range.
struct MujocoStop {
  int joint = 0, qpos = 0, dof = 0;
  double lower = 0.0, upper = 0.0;
};

struct MujocoLayout {
  std::vector<MujocoLink> links;  // parents before children
  std::vector<int> body_id;       // per description body: its MuJoCo body id
  std::vector<int> joint_qpos;    // per description joint: its hinge's qpos address
  std::vector<int> joint_dof;     // and its dof address
  std::vector<int> geom_of_body;  // per description body: its geom
  std::vector<int> pair_of_body;  // and its contact pair with the ground
  // The contact pairs between bodies that collide (BodyCollisions, physics/engine_rules.h).
  struct BodyPair {
    int pair = 0;
    int body_a = 0, body_b = 0;  // description bodies, body_a < body_b
  };
  std::vector<BodyPair> body_pairs;
  std::vector<MujocoAnchor> anchors;  // per description body (tendon -1: not a foot)
  std::vector<MujocoStop> stops;      // the limited hinges
  int ground_geom = -1;
};

// The MJCF text of the robot in this world (options: mujoco.KEY). Throws SimulationError when
// the joints close a loop (a tree is all MuJoCo's joints build) or a body has no mass.
std::string mujoco_xml(const RobotDescription& robot, const WorldSettings& settings,
                       const MujocoOptions& options);

// Compiles `xml` (from mujoco_xml of the same robot and settings) and fills the terrain's
// heights; throws SimulationError with MuJoCo's message if it does not compile.
ModelPtr compile_mujoco_model(const std::string& xml, const WorldSettings& settings);

// Where the description's bodies and joints are in a model compiled from mujoco_xml.
MujocoLayout mujoco_layout(const RobotDescription& robot, const mjModel& m);

// Sets qpos and qvel to the description's pose (or `initial`, one BodyState per body) at rest.
void set_mujoco_pose(const RobotDescription& robot, const MujocoLayout& layout, const mjModel& m,
                     mjData& d, std::span<const BodyState> initial);

// Every body's world angle, angular velocity, origin and origin velocity from qpos and qvel,
// along the tree in the plane (the spans have one entry per description body).
void planar_state(const MujocoLayout& layout, const mjData& d, std::span<double> angle,
                  std::span<double> omega, std::span<Vec2> position, std::span<Vec2> velocity);

// MuJoCo's joint limit, like ODE's and Bullet's stops, acts only once the joint is past it, so a
// joint reaching it fast overshoots by up to rate dt. As those backends do (engine_rules.h,
// stop_reached_within_step), a stop the joint would pass within this step of dt is put at the
// current angle (1e-9 rad inside it, so that MuJoCo sees it reached) for this step only:
// engage_stops_early before mj_step, restore_stops after it. Called by the backend and the bare
// loop alike.
void engage_stops_early(const MujocoLayout& layout, mjModel& m, const mjData& d, double dt);
void restore_stops(const MujocoLayout& layout, mjModel& m);

}  // namespace gaitlab
