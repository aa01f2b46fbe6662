// The search's discrete actions: each one a full set of springs, written as the network outputs
// that make them (control/actuation.h: two per driven joint, stiffness and rest), so that what a
// search finds is also what a network can be taught to output (search/imitation.h). An action
// is held for a fixed number of control steps.
//
//   mode = "joint"  every driven joint takes one of `levels` rest angles, evenly spread over its
//                   limits (both ends included; an unlimited joint: `levels` orientations a
//                   full turn apart, 0 included), every combination an action: levels^joints
//                   of them (the wheel robot's one axle: `levels` actions)
//   mode = "pose"   named poses of one leg (rest angles of the joints of one side, by name); an
//                   action is a pose for the left side and one for the right, each side's
//                   joints set through their mirror partners: poses^2 actions. Joints no pose
//                   names (the waist, the arms) hold the start pose's angles (rest output 0.5).
// Every spring's stiffness is `stiffness` times the joint's max_stiffness.
//
// mirror(a): the action with left and right swapped (the mirror partners' springs exchanged),
// what a mirrored cycle's second half does (search/step_cycle.h).
#pragma once

#include <span>
#include <string>
#include <utility>
#include <vector>

#include "robots/description.h"

namespace gaitlab {

enum class ActionMode { kJoint, kPose };

struct PoseSpec {
  std::string name;
  std::vector<std::pair<std::string, double>> rest_deg;  // joint name, rest angle in degrees
};

struct ActionSetConfig {
  ActionMode mode = ActionMode::kJoint;
  int levels = 3;          // mode joint: rest angles per joint
  double hold = 0.1;       // s each action is held (rounded to whole control steps, at least 1)
  double stiffness = 0.5;  // fraction of each joint's max_stiffness
  std::vector<PoseSpec> poses;  // mode pose
};

// The most actions a set may have: a wider branching makes any search of more than a few
// actions' depth hopeless.
inline constexpr int kMaxActions = 4096;

class ActionSet {
 public:
  // Throws SearchError naming the problem: too many actions, a pose naming a joint the robot
  // does not have, one without a mirror partner, an angle outside the joint's limits, a robot
  // without driven joints.
  ActionSet(const RobotDescription& robot, const ActionSetConfig& config);

  int size() const { return static_cast<int>(names_.size()); }
  // The network outputs of action a (2 per driven joint).
  std::span<const double> outputs(int a) const {
    return std::span<const double>(outputs_).subspan(static_cast<std::size_t>(a) * width_, width_);
  }
  const std::string& name(int a) const { return names_[static_cast<std::size_t>(a)]; }
  int mirror(int a) const { return mirror_[static_cast<std::size_t>(a)]; }
  int output_count() const { return static_cast<int>(width_); }

 private:
  // The actions of each mode, from `base` (every joint at the stiffness, rest output 0.5).
  void add_joint_levels(const RobotDescription& robot, const ActionSetConfig& config,
                        const std::vector<double>& base);
  void add_poses(const RobotDescription& robot, const ActionSetConfig& config,
                 const std::vector<double>& base);
  void add(std::vector<double> outputs, std::string name);
  void find_mirrors(const RobotDescription& robot);

  std::size_t width_ = 0;
  std::vector<double> outputs_;  // size() rows of width_
  std::vector<std::string> names_;
  std::vector<int> mirror_;
};

}  // namespace gaitlab
