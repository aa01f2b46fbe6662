#include "control/actuation.h"

#include <algorithm>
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
  if (outputs.size() != 2 * joints.size() || springs.size() != joints.size()) {
    throw ControllerError("actuation: " + std::to_string(outputs.size()) + " outputs and " +
                          std::to_string(springs.size()) + " springs for " +
                          std::to_string(joints.size()) + " joints (need 2 outputs per joint)");
  }
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const JointDesc& joint = joints[j];
    const double o0 = unit(outputs[2 * j]);
    const double o1 = unit(outputs[2 * j + 1]);
    const double lower = joint.limited ? joint.lower : -std::numbers::pi;
    const double upper = joint.limited ? joint.upper : std::numbers::pi;
    springs[j].stiffness = o0 * joint.max_stiffness;
    // o1 = 1 is exactly upper; otherwise clamped, since lower + o1 (upper - lower) can round
    // past upper.
    springs[j].rest = o1 == 1.0 ? upper : std::clamp(lower + o1 * (upper - lower), lower, upper);
  }
}

}  // namespace gaitlab
