#include "search/action_set.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "control/actuation.h"
#include "control/mirror.h"
#include "physics/simulation.h"
#include "search/error.h"
#include "util/format.h"

namespace gaitlab {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// The rest angle, in whole degrees for a name, that output o1 gives joint j.
std::string rest_text(const JointDesc& joint, double o1) {
  const std::vector<double> outputs = {0.0, o1};
  SpringCommand spring;
  outputs_to_springs(outputs, std::span<const JointDesc>(&joint, 1),
                     std::span<SpringCommand>(&spring, 1));
  return joint.name + " " + format_double(std::round(spring.rest / kDegree)) + " deg";
}

// Per joint: its place among the driven joints (its outputs are 2 slot and 2 slot + 1), or -1.
std::vector<int> driven_slots(const RobotDescription& robot) {
  std::vector<int> slot;
  int next = 0;
  for (const JointDesc& j : robot.joints) slot.push_back(j.driven() ? next++ : -1);
  return slot;
}

}  // namespace

ActionSet::ActionSet(const RobotDescription& robot, const ActionSetConfig& config) {
  const std::vector<int> driven = robot.driven_joints();
  if (driven.empty()) throw SearchError("robot '" + robot.name + "' has no driven joint");
  width_ = 2 * driven.size();
  std::vector<double> base(width_, 0.5);
  for (std::size_t s = 0; s < driven.size(); ++s) base[2 * s] = config.stiffness;
  if (config.mode == ActionMode::kJoint) {
    add_joint_levels(robot, config, base);
  } else {
    add_poses(robot, config, base);
  }
  find_mirrors(robot);
}

void ActionSet::add_joint_levels(const RobotDescription& robot, const ActionSetConfig& config,
                                 const std::vector<double>& base) {
  const std::vector<int> driven = robot.driven_joints();
  const double count =
      std::pow(static_cast<double>(config.levels), static_cast<double>(driven.size()));
  if (count > kMaxActions) {
    throw SearchError("actions: mode joint: " + std::to_string(config.levels) + "^" +
                      std::to_string(driven.size()) + " actions, more than " +
                      std::to_string(kMaxActions) +
                      "; use fewer levels or mode = \"pose\" (a pose per leg)");
  }
  // Levels per joint: the ends of a limited range included; an unlimited joint's evenly
  // spaced orientations (o1 = 0 and 1 are the same one).
  std::vector<std::vector<double>> level(driven.size());
  for (std::size_t s = 0; s < driven.size(); ++s) {
    const JointDesc& joint = robot.joints[static_cast<std::size_t>(driven[s])];
    const int steps = joint.limited ? config.levels - 1 : config.levels;
    for (int i = 0; i < config.levels; ++i) level[s].push_back(static_cast<double>(i) / steps);
  }
  std::vector<int> digit(driven.size(), 0);
  for (int a = 0; a < static_cast<int>(count); ++a) {
    std::vector<double> out = base;
    std::string name;
    for (std::size_t s = 0; s < driven.size(); ++s) {
      out[2 * s + 1] = level[s][static_cast<std::size_t>(digit[s])];
      if (!name.empty()) name += ", ";
      name += rest_text(robot.joints[static_cast<std::size_t>(driven[s])], out[2 * s + 1]);
    }
    add(std::move(out), std::move(name));
    for (std::size_t s = driven.size(); s-- > 0;) {  // the last joint's level changes fastest
      if (++digit[s] < config.levels) break;
      digit[s] = 0;
    }
  }
}

void ActionSet::add_poses(const RobotDescription& robot, const ActionSetConfig& config,
                          const std::vector<double>& base) {
  if (config.poses.empty()) {
    throw SearchError("actions: mode pose needs at least one [[actions.pose]]");
  }
  const std::vector<JointMirror> mirror = mirror_joints(robot);
  const std::vector<int> slot = driven_slots(robot);
  // Per pose: the rest output of each left joint (by joint index), the right side's through
  // the partners.
  std::vector<std::map<std::size_t, double>> left(config.poses.size());
  for (std::size_t p = 0; p < config.poses.size(); ++p) {
    const PoseSpec& pose = config.poses[p];
    for (const auto& [joint_name, degrees] : pose.rest_deg) {
      const std::string where = "actions: pose '" + pose.name + "': joint '" + joint_name + "'";
      const int found = robot.find_joint(joint_name);
      if (found < 0) throw SearchError(where + ": the robot has no such joint");
      auto j = static_cast<std::size_t>(found);
      if (mirror[j].side == Side::kCentre) {
        throw SearchError(where + ": has no mirror partner (a pose sets the joints of one leg)");
      }
      if (slot[j] < 0) throw SearchError(where + ": is not driven");
      const JointDesc& joint = robot.joints[j];
      const double rest = degrees * kDegree;
      if (joint.limited && (rest < joint.lower - 1e-12 || rest > joint.upper + 1e-12)) {
        throw SearchError(where + ": " + format_double(degrees) + " deg is outside its limits [" +
                          format_double(joint.lower / kDegree) + ", " +
                          format_double(joint.upper / kDegree) + "] deg");
      }
      if (mirror[j].side == Side::kRight) j = static_cast<std::size_t>(mirror[j].partner);
      left[p][j] = rest_output(robot.joints[j], rest);
    }
  }
  const auto rest_slot = [&](std::size_t j) { return 2 * static_cast<std::size_t>(slot[j]) + 1; };
  for (std::size_t l = 0; l < config.poses.size(); ++l) {
    for (std::size_t r = 0; r < config.poses.size(); ++r) {
      std::vector<double> out = base;
      for (const auto& [j, o1] : left[l]) out[rest_slot(j)] = o1;
      for (const auto& [j, o1] : left[r])
        out[rest_slot(static_cast<std::size_t>(mirror[j].partner))] = o1;
      add(std::move(out), "left " + config.poses[l].name + ", right " + config.poses[r].name);
    }
  }
}

void ActionSet::add(std::vector<double> outputs, std::string name) {
  outputs_.insert(outputs_.end(), outputs.begin(), outputs.end());
  names_.push_back(std::move(name));
}

void ActionSet::find_mirrors(const RobotDescription& robot) {
  const std::vector<int> driven = robot.driven_joints();
  const std::vector<JointMirror> mirror = mirror_joints(robot);
  const std::vector<int> slot = driven_slots(robot);
  std::map<std::vector<double>, int> index;
  for (int a = 0; a < size(); ++a)
    index.emplace(std::vector<double>(outputs(a).begin(), outputs(a).end()), a);
  mirror_.assign(static_cast<std::size_t>(size()), -1);
  for (int a = 0; a < size(); ++a) {
    std::vector<double> swapped(outputs(a).begin(), outputs(a).end());
    for (std::size_t s = 0; s < driven.size(); ++s) {
      const int partner = mirror[static_cast<std::size_t>(driven[s])].partner;
      if (partner < 0 || slot[static_cast<std::size_t>(partner)] < 0) continue;
      const std::size_t t = static_cast<std::size_t>(slot[static_cast<std::size_t>(partner)]);
      swapped[2 * s] = outputs(a)[2 * t];
      swapped[2 * s + 1] = outputs(a)[2 * t + 1];
    }
    const auto it = index.find(swapped);
    mirror_[static_cast<std::size_t>(a)] = it == index.end() ? -1 : it->second;
  }
}

}  // namespace gaitlab
