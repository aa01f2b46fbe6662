#include "util/gradient_step.h"

#include <cmath>
#include <string>

namespace gaitlab {

GradientStep::GradientStep(const GradientStepParams& params, int dimension)
    : params_(params),
      mean_(params.rule == StepRule::kAdam ? dimension : 0, 0.0),
      mean_square_(params.rule == StepRule::kAdam ? dimension : 0, 0.0) {}

void GradientStep::apply(std::span<double> parameters, std::span<const double> gradient) {
  ++steps_;
  const double rate = params_.learning_rate;
  if (params_.rule == StepRule::kSgd) {
    for (std::size_t i = 0; i < parameters.size(); ++i) parameters[i] -= rate * gradient[i];
    return;
  }
  const double b1 = params_.beta1;
  const double b2 = params_.beta2;
  const double t = static_cast<double>(steps_);
  const double correction1 = 1.0 - std::pow(b1, t);
  const double correction2 = 1.0 - std::pow(b2, t);
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    mean_[i] = b1 * mean_[i] + (1.0 - b1) * gradient[i];
    mean_square_[i] = b2 * mean_square_[i] + (1.0 - b2) * gradient[i] * gradient[i];
    const double m = mean_[i] / correction1;
    const double v = mean_square_[i] / correction2;
    parameters[i] -= rate * m / (std::sqrt(v) + params_.epsilon);
  }
}

void GradientStep::save(ByteWriter& out) const {
  out.u64(steps_);
  out.f64s(mean_);
  out.f64s(mean_square_);
}

void GradientStep::load(ByteReader& in) {
  const std::uint64_t steps = in.u64();
  std::vector<double> mean = in.f64s();
  std::vector<double> mean_square = in.f64s();
  if (mean.size() != mean_.size() || mean_square.size() != mean_square_.size()) {
    throw CheckpointError("optimizer state of " + std::to_string(mean.size()) +
                          " parameters, the network has " + std::to_string(mean_.size()));
  }
  steps_ = steps;
  mean_ = std::move(mean);
  mean_square_ = std::move(mean_square);
}

}  // namespace gaitlab
