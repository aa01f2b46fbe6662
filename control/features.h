// State features: what the controller sees of the world, computed from the engine-neutral State
// only (never from an engine), so that every backend feeds the network the same numbers.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "control/mirror.h"
#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

// Which features. kSeed26 is the seed paper's set; kSeed26Terrain adds terrain sensing (the
// paper's lost enhancement: "a read of the height of the terrain at various points below the
// walker").
enum class FeatureSet { kSeed26, kSeed26Terrain, kBodies };

std::string_view to_string(FeatureSet set);  // "seed26", "seed26_terrain", "bodies"
std::optional<FeatureSet> parse_feature_set(std::string_view name);  // nullopt if unknown
// "seed26, seed26_terrain, bodies": for messages.
std::string_view feature_set_names();

// Where kSeed26Terrain samples the ground, in metres ahead of (+) or behind (-) the centre of
// mass.
inline constexpr double kTerrainSampleOffsets[] = {-0.5, -0.25, 0.0, 0.25, 0.5, 1.0};

// The seed set, for a robot with J joints (J = 13 on the humanoid, so 26 features), in this
// fixed order (an index here is an index into the network's input):
//   0 .. J-1   joint angles, in the description's joint order (rad)
//   J + 0      centre of mass vx (m/s)
//   J + 1      centre of mass vy (m/s)
//   J + 2      centre of mass y (m)
//   J + 3      right foot x - centre of mass x (m)
//   J + 4      right foot y (m)
//   J + 5      right foot absolute angle (rad)
//   J + 6      left foot x - centre of mass x (m)
//   J + 7      left foot y (m)
//   J + 8      left foot absolute angle (rad)
//   J + 9      head x - centre of mass x (m)
//   J + 10     head y (m)
//   J + 11     head vx (m/s)
//   J + 12     head vy (m/s)
// kSeed26Terrain appends, for each offset d of kTerrainSampleOffsets (6 values),
//   J + 13 + i  ground height at x = com x + d, minus com y (m; negative: the ground is below)
// read from the ground given by set_ground() (flat at height 0 until it is called). The
// samples do not change under a left/right swap (they lie in the sagittal plane).
// A clock (clock_period T > 0, gaitlab's: the seed paper's network sees no time) appends last
//   sin(2 pi t / T), cos(2 pi t / T)   with t the State's time since the world was reset,
// a phase the network can turn into a rhythm of period T. In the mirrored features the clock is
// half a period on (both values negated), so that in mirrored control the left leg does what
// the right leg did T / 2 earlier: one policy, legs in antiphase, the pattern of a walk.
// kBodies (gaitlab's, for robots without the head and feet roles the seed set needs: the
// seed paper's wheel robot, scenes) reads every joint and body alike, in this order:
//   per joint, in the description's order: a limited joint's angle (rad), or for a joint
//                 without limits, whose angle grows turn after turn, sin and cos of it; then
//                 its rate (rad/s)
//   centre of mass vx, vy (m/s), y (m)
//   per movable body, in the description's order: sin and cos of its angle, its angular
//                 velocity (rad/s), the height of its centre of mass (m)
// It has no mirrored form (compute_mirrored throws ControllerError): mirrored control needs
// the seed sets. A clock, when asked for, comes last as with the seed sets.
// The centre of mass is mass-weighted over the robot's non-fixed bodies, each at its own centre
// of mass (body origin + rotate(center, angle)), with its velocity likewise (origin velocity +
// omega x r). Feet and head are likewise taken at their bodies' centres of mass. The feet and
// the head are the bodies with roles right_foot, left_foot and head.
//
// Mirrored features (compute_mirrored) are the features of the robot with left and right
// swapped: the angle slot of each joint with a mirror partner holds the partner's angle
// (joints without one keep their own), and the right and left foot triples trade places.
// Nothing is negated: a left/right swap leaves the sagittal plane (x forward, y up) unchanged.
class FeatureExtractor {
 public:
  // Throws ControllerError naming the robot and the missing role if it has no head, left_foot
  // or right_foot body, or if its movable bodies have no mass.
  // clock_period: s, 0 for no clock (see above).
  FeatureExtractor(const RobotDescription& robot, FeatureSet set = FeatureSet::kSeed26,
                   double clock_period = 0.0);

  int size() const { return size_; }
  FeatureSet set() const { return set_; }
  // One short name per feature, in order ("angle:knee_r", "com_vx", "right_foot_x", ...).
  const std::vector<std::string>& names() const { return names_; }
  const std::vector<JointMirror>& mirror() const { return mirror_; }

  // The ground the terrain samples read (kSeed26Terrain): the world's ground_height and
  // terrain. Call it after each reset of a world with another terrain; copying is cheap (the
  // terrain's heights are shared), and nothing is kept of `settings` itself.
  void set_ground(const WorldSettings& settings);

  // Fills out (size() values). No allocation. Throws ControllerError if the State does not
  // have one entry per body and joint or out has the wrong size.
  void compute(const State& state, std::span<double> out) const;
  // The same with left and right swapped (see above); the seed sets only.
  void compute_mirrored(const State& state, std::span<double> out) const;

 private:
  struct BodyMass {
    double mass = 0.0;
    Vec2 center;  // centre of mass in the body frame
  };
  struct Point {
    Vec2 position;
    Vec2 velocity;
    double angle = 0.0;
  };
  void check(const State& state, std::span<double> out) const;
  Point centre_of(const State& state, int body) const;
  // The moving bodies' centre of mass and its velocity.
  Point centre_of_mass(const State& state) const;
  void fill(const State& state, std::span<double> out, bool mirrored) const;
  // kBodies' values from out[0] on (the clock aside).
  std::size_t fill_bodies(const State& state, std::span<double> out) const;

  FeatureSet set_;
  double clock_period_ = 0.0;
  int size_ = 0;
  double ground_height_ = 0.0;
  Terrain terrain_;
  int head_ = -1;
  int left_foot_ = -1;
  int right_foot_ = -1;
  double total_mass_ = 0.0;
  std::vector<BodyMass> bodies_;  // fixed bodies have mass 0 here
  std::vector<JointMirror> mirror_;
  std::vector<bool> limited_;  // per joint (kBodies: an unlimited joint's angle as sin, cos)
  std::vector<std::string> names_;
};

}  // namespace gaitlab
