#include "control/actuation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "control/error.h"

namespace gaitlab {
namespace {

// Clamps to [0, 1]; NaN gives 0 (a passive, limp joint rather than a NaN torque).
double unit(double o) {
  if (!(o > 0.0)) return 0.0;
  return o < 1.0 ? o : 1.0;
}

}  // namespace

void outputs_to_springs(std::span<const double> outputs, const RobotDescription& robot,
                        std::span<SpringCommand> springs) {
  outputs_to_springs(outputs, std::span<const JointDesc>(robot.joints), springs);
}

void outputs_to_springs(std::span<const double> outputs, std::span<const JointDesc> joints,
                        std::span<SpringCommand> springs) {
  std::size_t driven = 0;
  for (const JointDesc& joint : joints) driven += joint.driven() ? 1 : 0;
  if (outputs.size() != 2 * driven || springs.size() != joints.size()) {
    const bool all = driven == joints.size();
    throw ControllerError(
        "actuation: " + std::to_string(outputs.size()) + " outputs and " +
        std::to_string(springs.size()) + " springs for " + std::to_string(joints.size()) +
        " joints" +
        (all ? " (need 2 outputs per joint)"
             : ", " + std::to_string(driven) + " driven (need 2 outputs per driven joint)"));
  }
  std::size_t slot = 0;  // the next driven joint's outputs
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const JointDesc& joint = joints[j];
    if (!joint.driven()) continue;  // a passive prismatic joint: its spring is its own
    const std::size_t o = 2 * slot++;
    const double o0 = unit(outputs[o]);
    const double o1 = unit(outputs[o + 1]);
    const double lower = joint.limited ? joint.lower : -std::numbers::pi;
    const double upper = joint.limited ? joint.upper : std::numbers::pi;
    const double neutral = std::clamp(0.0, lower, upper);
    springs[j].stiffness = o0 * joint.max_stiffness;
    // The ends and the middle are exact; elsewhere clamped, since the products can round past
    // the limits.
    double rest;
    if (o1 == 0.0) {
      rest = lower;
    } else if (o1 == 1.0) {
      rest = upper;
    } else if (o1 == 0.5) {
      rest = neutral;
    } else if (o1 < 0.5) {
      rest = std::clamp(neutral - (1.0 - 2.0 * o1) * (neutral - lower), lower, neutral);
    } else {
      rest = std::clamp(neutral + (2.0 * o1 - 1.0) * (upper - neutral), neutral, upper);
    }
    springs[j].rest = rest;
  }
}

double rest_output(const JointDesc& joint, double rest) {
  const double lower = joint.limited ? joint.lower : -std::numbers::pi;
  const double upper = joint.limited ? joint.upper : std::numbers::pi;
  const double neutral = std::clamp(0.0, lower, upper);
  if (!joint.limited) rest = std::remainder(rest, 2.0 * std::numbers::pi);
  rest = std::clamp(rest, lower, upper);
  if (rest < neutral) return 0.5 - 0.5 * (neutral - rest) / (neutral - lower);
  if (rest > neutral) return 0.5 + 0.5 * (rest - neutral) / (upper - neutral);
  return 0.5;
}

}  // namespace gaitlab
