// The step a network's parameters take down the gradient of its loss (a Q-network's TD loss,
// learning/; an imitated controller's regression loss, search/): plain SGD
// (p -= rate g, the paper's backpropagation "with some decay") or Adam (Kingma and Ba 2015:
// per-parameter step sizes from running moments of the gradient, the usual optimizer of DQN's
// successors). Its state (the moments and the step count) is saved bit-exactly for resume.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "util/bytes.h"

namespace gaitlab {

enum class StepRule { kSgd, kAdam };

struct GradientStepParams {
  StepRule rule = StepRule::kAdam;
  double learning_rate = 1e-3;
  double beta1 = 0.9;     // Adam: decay of the gradient's mean
  double beta2 = 0.999;   // Adam: decay of the gradient's mean square
  double epsilon = 1e-8;  // Adam: added to the root mean square
};

class GradientStep {
 public:
  GradientStep(const GradientStepParams& params, int dimension);

  // parameters -= the step for `gradient` (both `dimension` values). No allocation.
  void apply(std::span<double> parameters, std::span<const double> gradient);
  std::uint64_t steps() const { return steps_; }

  void save(ByteWriter& out) const;
  // Throws CheckpointError if the saved state is of another dimension.
  void load(ByteReader& in);

 private:
  GradientStepParams params_;
  std::vector<double> mean_;
  std::vector<double> mean_square_;
  std::uint64_t steps_ = 0;
};

}  // namespace gaitlab
