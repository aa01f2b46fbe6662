// The greedy action of a Q-network: the action a in [0, 1]^m that maximises Q(s, a) for the
// state's features s, found as the seed paper does, by gradient ascent on the action with random
// restarts ("the action vector that maximizes the q-value is chosen using gradient descent with
// random restarts"; the gradient is the network's input gradient, control/q_network.h).
//
// Each restart starts from a point (restart 0 from the middle of the box, a = 0.5; the others
// uniform in [0, 1]^m) and takes `steps` steps
//   a <- clamp(a + rate_k g / max|g|, 0, 1),   rate_k = rate (steps - k) / steps,
// g = dQ/da: a normalised step (the largest component moves by rate_k, whatever the scale of Q),
// shrinking to zero, so that the ascent settles instead of circling the maximum. The best Q over
// every restart's final point wins. The starting points come from the caller's generator, so the
// search is reproducible. No allocation.
#pragma once

#include <random>
#include <span>
#include <vector>

#include "control/q_network.h"

namespace gaitlab {

struct AscentParams {
  int restarts = 4;    // starting points (>= 1)
  int steps = 10;      // gradient steps from each (>= 0)
  double rate = 0.25;  // the first step's size, in units of the action's range
  friend bool operator==(const AscentParams&, const AscentParams&) = default;
};

class ActionAscent {
 public:
  // For states of `state_size` features and actions of `action_size` values.
  ActionAscent(const AscentParams& params, int state_size, int action_size);

  // Writes the best action found into `action` (action_size values) and returns its Q.
  double maximize(QNetwork& network, std::span<const double> state, std::span<double> action,
                  std::mt19937_64& rng);
  // Q(state, action) on `network`.
  double value(QNetwork& network, std::span<const double> state, std::span<const double> action);

  const AscentParams& params() const { return params_; }

 private:
  AscentParams params_;
  int state_size_, action_size_;
  std::vector<double> input_;     // [state, action]
  std::vector<double> gradient_;  // dQ/da
};

}  // namespace gaitlab
