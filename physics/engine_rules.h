// Rules every engine backend applies the same way, written once here so that no backend holds
// its own copy (each is a decision with its reason; the backends cite these names).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

// The ground is at least this long on either side of x = 0 (m), flat where there is no terrain:
// Box2D's and Bullet's ground boxes, and every engine's terrain continued flat beyond its
// profile. ODE's flat ground is an infinite plane. A walker at 2 m/s covers 80 m in 40 s.
inline constexpr double kGroundHalfLength = 1000.0;

// A body angle that does not wrap at +-pi: the `wrapped` angle an engine reports, taken to be
// within half a turn of the previous unwrapped one (a body turns less than pi in one step).
double unwrap_angle(double previous, double wrapped);

// ODE's and Bullet's joint stops engage only once the joint is past them, so a joint that
// reaches a stop fast overshoots by up to rate dt in that step. Both backends engage a stop one
// step early instead: when the joint, at `angle` moving at `rate`, would pass its lower or
// upper stop within a step of dt, that stop is put at the current angle for this step only.
enum class StopToEngage { kNone, kLower, kUpper };
StopToEngage stop_reached_within_step(double angle, double rate, double dt, double lower,
                                      double upper);

// A prismatic joint (robots/description.h) seen from its two bodies, each given by a point of
// its own (its centre of mass, or its origin) with that point's world position and velocity,
// its world angle and angular velocity. The ground is a PlanarFrame of zeros.
struct PlanarFrame {
  Vec2 position;
  double angle = 0.0;
  Vec2 velocity;
  double omega = 0.0;
};
// The axis in the world: the joint's axis turned with the parent.
Vec2 prismatic_world_axis(const JointDesc& joint, const PlanarFrame& parent);
// The joint's position along its axis and its rate, from the two bodies: the child's anchor
// relative to the parent's, along the parent's axis. `parent_anchor` and `child_anchor` are the
// anchors from each frame's point in that body's frame (the ground's: the world anchor). What
// Box2D's b2PrismaticJoint::GetJointTranslation and GetJointSpeed report, for the engines that
// do not report it in gaitlab's terms.
JointState prismatic_state(const JointDesc& joint, const PlanarFrame& parent, Vec2 parent_anchor,
                           const PlanarFrame& child, Vec2 child_anchor);

// A force-limited foot anchor gave way in a step when its horizontal force reached its bound
// (up to round-off): it then holds the foot where it is, not where it was anchored.
bool anchor_gave_way(double force, double max_force);

// The polygon `vertices` (convex, either winding, in their order) with each edge moved inward
// by `inset`, each vertex where its two neighbouring edges meet: the polygon that, rounded by a
// disc of radius `inset` (an engine's skin or margin), has the described outline. nullopt
// when that polygon is not valid: an edge would flip or become shorter than min_edge.
std::optional<std::vector<Vec2>> inset_polygon(const std::vector<Vec2>& vertices, double inset,
                                               double min_edge);

// The largest inset, `inset` halved as often as needed (down to `smallest`, then 0), for which
// inset_polygon is valid: {the inset polygon, the inset used}; nullopt if not even 0 works.
struct InsetPolygon {
  std::vector<Vec2> vertices;
  double inset = 0.0;
};
std::optional<InsetPolygon> largest_valid_inset(const std::vector<Vec2>& vertices, double inset,
                                                double smallest, double min_edge);

// Every moving body must have a positive mass and moment of inertia: a zero mass would make
// Bullet's body static without a word, and Box2D and ODE assert on it. "" or why not.
std::string mass_problem(const BodyDesc& body);

// A contact's friction (may be +infinity: each backend turns that into its engine's largest)
// and restitution, mixed from its two surfaces by mix_friction and mix_restitution
// (physics/settings.h): what every backend gives its engine, so that the numbers of a robot
// file mean the same everywhere.
struct ContactMix {
  double friction = 0.0;
  double restitution = 0.0;
};
// A body on the world's ground.
ContactMix ground_contact(const BodyDesc& body, const WorldSettings& settings);
// Two bodies on each other.
ContactMix body_contact(const BodyDesc& a, const BodyDesc& b);

// Which bodies collide with each other (every body collides with the ground). Two bodies
// collide unless (a) they are in the same collision group, (b) a joint joins them directly
// (parent and child: Box2D's and MuJoCo's own default, since a hinge's two parts overlap at
// the hinge), or (c) both are fixed (nothing could move them apart). A body's group is the one
// its `collision_group` names (shared by every body that names it), or else the default group
// of its articulation: the bodies joined by joints (a joint to the ground joins nothing) share
// one, so a robot's own parts never collide with each other (the seed paper's humanoid),
// while separate free bodies of a scene (a stack of boxes) do. Computed once per world.
class BodyCollisions {
 public:
  explicit BodyCollisions(const RobotDescription& robot);

  // Per body: its group, 0, 1, ... (default groups, numbered by their lowest body, before the
  // named ones, numbered in the order they first appear).
  int group(int body) const { return groups_[static_cast<std::size_t>(body)]; }
  int group_count() const { return group_count_; }
  bool collide(int a, int b) const {
    return collide_[static_cast<std::size_t>(a) * bodies_ + static_cast<std::size_t>(b)] != 0;
  }
  // Every pair (a, b), a < b, that collides, ordered by a, then b.
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  // The body_contact of two bodies that collide, mixed once here (backends ask per step).
  const ContactMix& mix(int a, int b) const {
    return mix_[static_cast<std::size_t>(a) * bodies_ + static_cast<std::size_t>(b)];
  }

 private:
  std::size_t bodies_ = 0;
  int group_count_ = 0;
  std::vector<int> groups_;
  std::vector<char> collide_;    // bodies_ x bodies_, symmetric
  std::vector<ContactMix> mix_;  // bodies_ x bodies_, set for the pairs that collide
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace gaitlab
