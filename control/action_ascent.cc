#include "control/action_ascent.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "control/error.h"
#include "util/random.h"

namespace gaitlab {

ActionAscent::ActionAscent(const AscentParams& params, int state_size, int action_size)
    : params_(params),
      state_size_(state_size),
      action_size_(action_size),
      input_(static_cast<std::size_t>(state_size + action_size), 0.0),
      gradient_(static_cast<std::size_t>(action_size), 0.0) {
  if (params.restarts < 1 || params.steps < 0 || !(params.rate >= 0.0)) {
    throw ControllerError("action ascent: restarts " + std::to_string(params.restarts) +
                          ", steps " + std::to_string(params.steps) +
                          " (need restarts >= 1, steps >= 0, rate >= 0)");
  }
}

double ActionAscent::value(QNetwork& network, std::span<const double> state,
                           std::span<const double> action) {
  std::copy(state.begin(), state.end(), input_.begin());
  std::copy(action.begin(), action.end(), input_.begin() + state_size_);
  return network.forward(input_);
}

double ActionAscent::maximize(QNetwork& network, std::span<const double> state,
                              std::span<double> action, std::mt19937_64& rng) {
  if (static_cast<int>(state.size()) != state_size_ ||
      static_cast<int>(action.size()) != action_size_) {
    throw ControllerError("action ascent: " + std::to_string(state.size()) + " features and " +
                          std::to_string(action.size()) + " actions for " +
                          std::to_string(state_size_) + " and " + std::to_string(action_size_));
  }
  std::copy(state.begin(), state.end(), input_.begin());
  const std::span<double> a = std::span<double>(input_).subspan(state_size_);
  double best = -std::numeric_limits<double>::infinity();
  for (int r = 0; r < params_.restarts; ++r) {
    for (double& x : a) x = r == 0 ? 0.5 : uniform01(rng);
    for (int k = 0; k < params_.steps; ++k) {
      network.forward(input_);
      network.input_gradient(state_size_, gradient_);
      double largest = 0.0;
      for (double g : gradient_) largest = std::max(largest, std::abs(g));
      if (!(largest > 0.0)) break;  // flat (or not finite): nowhere to go
      const double rate = params_.rate * (params_.steps - k) / params_.steps / largest;
      for (int i = 0; i < action_size_; ++i) {
        a[i] = std::clamp(a[i] + rate * gradient_[i], 0.0, 1.0);
      }
    }
    const double q = network.forward(input_);
    // The first restart always counts, so a NaN network still gives an action in the box.
    if (r == 0 || q > best) {
      best = q;
      std::copy(a.begin(), a.end(), action.begin());
    }
  }
  return best;
}

}  // namespace gaitlab
