// The robot description: plain, immutable values that say what a robot (or a plain scene) is.
// A backend builds its engine objects from a RobotDescription and never changes it. Everything
// here is in SI units and radians; degrees are converted by the loader.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "util/value.h"

namespace gaitlab {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Vec2&, const Vec2&) = default;
};

inline Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
inline Vec2 operator-(Vec2 a, Vec2 b) {
  return {a.x - b.x, a.y - b.y};
}
inline Vec2 operator*(double s, Vec2 a) {
  return {s * a.x, s * a.y};
}
// Rotates v by angle (radians, counter-clockwise).
Vec2 rotate(Vec2 v, double angle);
// Maps a point given in a body frame (origin at `position`, rotated by `angle`) to the world.
inline Vec2 to_world(Vec2 local, Vec2 position, double angle) {
  return position + rotate(local, angle);
}
// The inverse of to_world.
Vec2 to_local(Vec2 world, Vec2 position, double angle);

enum class ShapeKind { kBox, kPolygon, kCircle, kCapsule };

// A 2D shape in its body's frame. Which fields are used depends on `kind`:
// box: half_extents, centred on the body origin; polygon: vertices (convex, counter-clockwise,
// 3 to 8 of them); circle: radius, centred; capsule: the segment from (-half_length, 0) to
// (half_length, 0) swept by radius.
struct Shape {
  ShapeKind kind = ShapeKind::kBox;
  Vec2 half_extents;
  std::vector<Vec2> vertices;
  double radius = 0.0;
  double half_length = 0.0;
};

// Mass, centre of mass (in the body frame) and moment of inertia about the centre of mass,
// computed once from the 2D shape with the mass spread uniformly over its area (the seed
// paper's choice). Every backend gives each body exactly these values.
struct MassProperties {
  double mass = 0.0;
  Vec2 center;
  double inertia = 0.0;  // kg m^2, about the centre of mass, axis z
};

enum class BodyRole { kNone, kHead, kLeftFoot, kRightFoot };

struct BodyDesc {
  std::string name;
  Shape shape;
  Vec2 position;       // world position of the body origin in the initial pose
  double angle = 0.0;  // world angle in the initial pose
  MassProperties mass;
  double friction = 0.8;     // may be +infinity ("inf" in TOML)
  double restitution = 0.0;  // 0 = no bounce
  BodyRole role = BodyRole::kNone;
  bool fixed = false;  // a static body (a pendulum's pivot, a wall): infinite mass
  // The body's collision group ("" = the default group of its articulation): bodies of one
  // group never collide with each other (physics/engine_rules.h, BodyCollisions).
  std::string collision_group;
};

// A revolute joint turns the child about the anchor; a prismatic joint slides it along an
// axis fixed in the parent (the seed paper's leg shock absorbers), its relative rotation locked.
enum class JointType { kRevolute, kPrismatic };

// Index of the world's static ground when used as a joint's parent.
inline constexpr int kGround = -1;

// One joint. A joint has one coordinate, in the State's JointState::angle: for a revolute joint
// the angle (rad), child angle - parent angle - reference_angle; for a prismatic joint the
// position (m) of the child's anchor relative to the parent's along `axis`. Both are zero in the
// initial pose. Its "torque" (Simulation, PhysicsBackend::step) is a torque (N m) about the
// anchor, or for a prismatic joint a force (N) pushing the child along +axis.
struct JointDesc {
  std::string name;
  JointType type = JointType::kRevolute;
  int parent = kGround;      // body index, or kGround
  int child = 0;             // body index
  Vec2 anchor;               // world position in the initial pose
  Vec2 local_anchor_parent;  // the anchor in the parent's frame (world frame for kGround)
  Vec2 local_anchor_child;   // the anchor in the child's frame
  // Joint angle = child angle - parent angle - reference_angle; zero in the initial pose. A
  // prismatic joint holds it at zero.
  double reference_angle = 0.0;
  bool limited = false;
  double lower = 0.0;  // radians relative to the reference, or metres along the axis
  double upper = 0.0;
  // Strength: the largest spring constant (N m/rad, or N/m) and torque (N m, or force N) the
  // controller may use.
  double max_stiffness = 0.0;
  double max_torque = 0.0;
  int mirror = -1;  // index of the left/right partner joint, or -1
  // Prismatic only. The axis: a unit vector in the parent's frame (the world's for kGround).
  Vec2 axis{1.0, 0.0};
  // The passive spring and damper along it: force = stiffness (rest - x) - damping v. When
  // `actuated`, the controller chooses stiffness (0 to max_stiffness) and rest (within the
  // limits) at the control rate instead, and `damping` still acts.
  double stiffness = 0.0;  // N/m
  double rest = 0.0;       // m, the spring's rest position along the axis
  double damping = 0.0;    // N s/m
  bool actuated = false;

  bool prismatic() const { return type == JointType::kPrismatic; }
  // Whether the controller drives this joint (two outputs): revolute joints always, prismatic
  // ones only when actuated.
  bool driven() const { return !prismatic() || actuated; }
};

struct RobotDescription {
  std::string name;
  std::string source;  // the file it was loaded from, for messages
  std::vector<BodyDesc> bodies;
  std::vector<JointDesc> joints;
  // The file's [world] settings (and [world.ENGINE] options as "ENGINE.KEY"), as written: the
  // world a robot asks for is WorldSettings' defaults with these applied (physics/world.h).
  std::vector<Setting> world;
  std::uint64_t hash = 0;  // a hash of the canonical content; controller files check it

  int find_body(std::string_view body_name) const;  // -1 if absent
  int find_joint(std::string_view joint_name) const;
  int body_with_role(BodyRole role) const;  // -1 if no body has it
  // The joints the controller drives (JointDesc::driven), in the description's order.
  std::vector<int> driven_joints() const;
  double total_mass() const;
};

}  // namespace gaitlab
