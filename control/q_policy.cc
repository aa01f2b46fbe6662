#include "control/q_policy.h"

#include <string>

#include "control/actuation.h"
#include "control/error.h"

namespace gaitlab {

void actions_to_springs(std::span<const double> action, const ActionSpec& spec,
                        std::span<const JointDesc> joints, std::span<double> outputs,
                        std::span<SpringCommand> springs) {
  for (std::size_t j = 0; j < action.size(); ++j) {
    outputs[2 * j] = spec.stiffness;
    outputs[2 * j + 1] = action[j];
  }
  outputs_to_springs(outputs, joints, springs);
}

QPolicy::QPolicy(const RobotDescription& robot, FeatureSet features, QNetwork network,
                 const ActionSpec& action, const AscentParams& ascent, std::uint64_t seed)
    : features_(robot, features),
      network_(std::move(network)),
      action_(action),
      ascent_(ascent, features_.size(), static_cast<int>(robot.joints.size())),
      seed_(seed),
      rng_(seed),
      joints_(robot.joints),
      state_(static_cast<std::size_t>(features_.size()), 0.0),
      actions_(robot.joints.size(), 0.0),
      outputs_(2 * robot.joints.size(), 0.0) {
  const int inputs = features_.size() + static_cast<int>(robot.joints.size());
  if (network_.input_size() != inputs) {
    throw ControllerError(
        "a Q-network of " + std::to_string(network_.input_size()) + " inputs for robot '" +
        robot.name + "', which needs " + std::to_string(features_.size()) + " features + " +
        std::to_string(robot.joints.size()) + " actions = " + std::to_string(inputs));
  }
}

void QPolicy::set_ground(const WorldSettings& settings) {
  features_.set_ground(settings);
  rng_.seed(seed_);
}

void QPolicy::act(const State& seen, std::span<SpringCommand> springs,
                  std::span<const double> feature_noise) {
  features_.compute(seen, state_);
  for (std::size_t i = 0; i < feature_noise.size(); ++i) state_[i] += feature_noise[i];
  ascent_.maximize(network_, state_, actions_, rng_);
  actions_to_springs(actions_, action_, joints_, outputs_, springs);
}

}  // namespace gaitlab
