// Actuation: from network outputs to one Hooke's-law spring per joint (the seed paper's
// scheme). The spring torque k (r - a), clamped to the joint's strength, is applied in physics/.
#pragma once

#include <span>

#include "physics/simulation.h"
#include "robots/description.h"

namespace gaitlab {

// Two outputs per joint, in the description's joint order: outputs[2j] gives the stiffness and
// outputs[2j + 1] the rest angle of joint j. Each output is clamped to [0, 1] (a NaN counts as
// 0), then
//   k = o0 * max_stiffness                     (so k is in [0, max_stiffness])
//   r = lower + o1 * (upper - lower)           (limited joint: r within its limits)
//   r = -pi + o1 * 2 pi                        (unlimited joint: r in [-pi, pi])
// Throws ControllerError unless outputs.size() == 2 * joints and springs.size() == joints.
void outputs_to_springs(std::span<const double> outputs, const RobotDescription& robot,
                        std::span<SpringCommand> springs);
// The same over a joint list.
void outputs_to_springs(std::span<const double> outputs, std::span<const JointDesc> joints,
                        std::span<SpringCommand> springs);

}  // namespace gaitlab
