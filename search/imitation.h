// Imitation: a controller's network taught, by supervised regression, to output the actions a
// search found, from the features of the states along the found path (the seed paper: "a
// neural network could then be trained with the actions of the found states, leading to a
// controller with the desired speed and accuracy (or at least a great place for the evolution
// algorithm to start)"). The result is a controller file like any evolved one: simulate,
// evaluate and render take it, and an evolution starts from it with [algorithm] start_from.
//
// The loss is the mean squared error between the network's outputs (in (0, 1), as the
// actuation reads them) and the actions' outputs (search/action_set.h), over every control
// step of the path; full-batch gradient descent with Adam (util/gradient_step.h) from
// Glorot-uniform weights. A mirrored network is not taught (the imitation fits one network
// run per step).
#pragma once

#include <cstdint>
#include <vector>

#include "control/controller.h"
#include "control/controller_file.h"
#include "util/gradient_step.h"

namespace gaitlab {

struct ImitationConfig {
  ControllerSpec network;  // the controller taught (mirrored must be false)
  int epochs = 3000;       // full-batch steps
  GradientStepParams step = {StepRule::kAdam, 0.01};
  std::uint64_t seed = 1;  // of the initial weights
  // The network gets a clock (control/features.h) whose period is the found cycle's duration
  // (network.clock_period is then that): a found cycle is open loop, a rhythm in time, and with
  // its phase as an input the network can follow it where the states alone drift off the path.
  bool cycle_clock = true;
};

// The examples: one row per control step, its features and its target outputs.
struct ImitationData {
  int feature_count = 0;
  int output_count = 0;
  std::vector<double> features;  // rows x feature_count
  std::vector<double> targets;   // rows x output_count, in [0, 1]
  int rows() const {
    return output_count == 0 ? 0 : static_cast<int>(targets.size()) / output_count;
  }
  void add(std::span<const double> f, std::span<const double> t);
};

struct ImitationResult {
  std::vector<double> weights;  // control/network.h's layout
  double rms_error = 0.0;       // over every output of every row, at the end
  double max_error = 0.0;       // the largest |output - target|
  int epochs = 0;
};

// Throws SearchError (or ControllerError, for a network the robot cannot have) when the config
// cannot be taught: a mirrored network, features the robot lacks.
void check_imitation(const RobotDescription& robot, const ImitationConfig& config);

// Throws SearchError for a mirrored network, no data, or data whose sizes do not fit the
// network the spec gives the robot.
ImitationResult imitate(const RobotDescription& robot, const ImitationData& data,
                        const ImitationConfig& config);

}  // namespace gaitlab
