#include "control/mirror.h"

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>

#include "control/error.h"

namespace gaitlab {
namespace {

// Joints on the chain from `body` up to the root, following each body's parent joint.
std::vector<bool> chain_to_root(const RobotDescription& robot, int body) {
  const int joint_count = static_cast<int>(robot.joints.size());
  std::vector<bool> on_chain(robot.joints.size(), false);
  // Bounded by the joint count, so a malformed loop cannot hang us.
  for (int steps = 0; body >= 0 && steps < joint_count; ++steps) {
    int parent_joint = -1;
    for (int j = 0; j < joint_count; ++j) {
      if (robot.joints[j].child == body) {
        parent_joint = j;
        break;
      }
    }
    if (parent_joint < 0 || on_chain[parent_joint]) break;
    on_chain[parent_joint] = true;
    body = robot.joints[parent_joint].parent;
  }
  return on_chain;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool names_side(std::string_view name, std::string_view letter, std::string_view word) {
  const std::string n = lower(name);
  for (std::string_view token : {letter, word}) {
    const std::size_t t = token.size();
    const bool suffix =
        n.size() > t && n.compare(n.size() - t, t, token) == 0 && n[n.size() - t - 1] == '_';
    const bool prefix = n.size() > t && n.compare(0, t, token) == 0 && n[t] == '_';
    if (suffix || prefix) return true;
  }
  return false;
}

bool named_right(std::string_view name) {
  return names_side(name, "r", "right");
}
bool named_left(std::string_view name) {
  return names_side(name, "l", "left");
}

}  // namespace

std::vector<JointMirror> mirror_joints(const RobotDescription& robot) {
  const int n = static_cast<int>(robot.joints.size());
  std::vector<JointMirror> out(robot.joints.size());
  for (int j = 0; j < n; ++j) {
    const int m = robot.joints[j].mirror;
    if (m == -1) continue;
    if (m < -1 || m >= n) {
      throw ControllerError(robot_label(robot) + ": joint '" + robot.joints[j].name +
                            "' has mirror index " + std::to_string(m) + ", not a joint");
    }
    if (m == j) {
      throw ControllerError(robot_label(robot) + ": joint '" + robot.joints[j].name +
                            "' is its own mirror partner");
    }
    if (robot.joints[m].mirror != j) {
      throw ControllerError(robot_label(robot) + ": joint '" + robot.joints[j].name + "' names '" +
                            robot.joints[m].name +
                            "' as its mirror partner, but not the other way round");
    }
    out[j].partner = m;
  }

  const int right_foot = robot.body_with_role(BodyRole::kRightFoot);
  const int left_foot = robot.body_with_role(BodyRole::kLeftFoot);
  const std::vector<bool> right_chain =
      right_foot >= 0 ? chain_to_root(robot, right_foot) : std::vector<bool>(n, false);
  const std::vector<bool> left_chain =
      left_foot >= 0 ? chain_to_root(robot, left_foot) : std::vector<bool>(n, false);

  for (int a = 0; a < n; ++a) {
    const int b = out[a].partner;
    if (b < a) continue;  // unpaired, or decided with the partner already
    bool a_is_right;
    if (right_chain[a] != right_chain[b]) {
      a_is_right = right_chain[a];
    } else if (left_chain[a] != left_chain[b]) {
      a_is_right = left_chain[b];
    } else {
      const std::string& na = robot.joints[a].name;
      const std::string& nb = robot.joints[b].name;
      const bool a_says_right = named_right(na) || named_left(nb);
      const bool b_says_right = named_right(nb) || named_left(na);
      // Names that say nothing, or contradict each other, keep the listing order.
      a_is_right = !(b_says_right && !a_says_right);
    }
    out[a].side = a_is_right ? Side::kRight : Side::kLeft;
    out[b].side = a_is_right ? Side::kLeft : Side::kRight;
  }
  return out;
}

}  // namespace gaitlab
