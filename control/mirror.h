// Left/right structure of a robot's joints, for mirrored features and mirrored control.
#pragma once

#include <vector>

#include "robots/description.h"

namespace gaitlab {

enum class Side { kCentre, kRight, kLeft };

struct JointMirror {
  int partner = -1;           // the mirror partner joint, or -1 (waist, neck)
  Side side = Side::kCentre;  // kCentre exactly when partner == -1
};

// One entry per joint. Which member of a mirror pair is the "right" one is decided, in order:
//   1. the joint on the chain from the right_foot body up to the root (or, failing that, the
//      partner of the joint on the left_foot chain);
//   2. a name that says so: ending in "_r" / "_right" or starting with "right_" / "r_" (or the
//      partner's name saying "left" the same way), case-insensitive;
//   3. the one listed first in the description.
// The choice only labels the pairs; mirrored control is symmetric under either label.
// Throws ControllerError if a mirror link is out of range, points at the joint itself, or is
// not returned by the partner.
std::vector<JointMirror> mirror_joints(const RobotDescription& robot);

}  // namespace gaitlab
