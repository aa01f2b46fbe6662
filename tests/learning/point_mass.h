// The point mass on a line, a tiny known problem with no physics engine, for every Q-learner's
// tests (the network's in q_learner_test.cc, the trees' in q_tree_test.cc).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "learning/value_learner.h"
#include "util/random.h"

namespace gaitlab::testing {

// A point mass on a line, a tiny known problem with no physics engine. It starts at x0, the
// action a in [0, 1] moves it by 0.25 (2a - 1), every step costs 0.1, and reaching the goal,
// |x - 1| <= 0.125, ends the episode (terminal); an episode that has not got there ends after 30
// steps (a return of -3). The learner sees x alone. From x0 the best policy (full speed towards
// the goal) needs ceil((|x0 - 1| - 0.125) / 0.25) steps; from the test starts -1, -0.5, ..., 3
// that is 8, 6, 4, 2, 2, 4, 6, 8 steps, a mean return of -0.5. Any policy that does not look at
// x (an untrained network's often does not) goes one way from every start and misses half.
struct PointMass {
  static constexpr int kMaxSteps = 30;
  static constexpr double kStepCost = 0.1;
  static constexpr double kGoal = 1.0;
  static constexpr double kGoalRadius = 0.125;
};

inline constexpr double kTestStarts[] = {-1.0, -0.5, 0.0, 0.5, 1.5, 2.0, 2.5, 3.0};

// One episode of `learner` from x0; returns its return. Learns (and explores) when `learn`.
inline double run_point_mass(ValueLearner& learner, double x0, bool learn, std::mt19937_64& rng) {
  std::vector<double> state = {x0};
  std::vector<double> next(1), action(1);
  double total = 0.0;
  for (int step = 0; step < PointMass::kMaxSteps; ++step) {
    learner.act(state, action, learn, rng);
    next[0] = state[0] + 0.25 * (2.0 * action[0] - 1.0);
    const bool done = std::abs(next[0] - PointMass::kGoal) <= PointMass::kGoalRadius;
    total -= PointMass::kStepCost;
    if (learn) learner.learn({state, action, -PointMass::kStepCost, next, done}, rng);
    state = next;
    if (done) break;
  }
  if (learn) learner.end_episode(rng);
  return total;
}

// Episodes `from` to `to` of learning from starts uniform in [-1, 3].
inline void train_point_mass(ValueLearner& learner, std::uint64_t seed, int from, int to) {
  for (int episode = from; episode < to; ++episode) {
    std::mt19937_64 rng(derive_seed(seed, SeedStream::kEpisode, 0, episode));
    run_point_mass(learner, -1.0 + 4.0 * uniform01(rng), true, rng);
  }
}

// The greedy policy's returns from the test starts.
inline std::vector<double> greedy_returns(ValueLearner& learner) {
  std::vector<double> out;
  for (double x0 : kTestStarts) {
    std::mt19937_64 rng(1);
    out.push_back(run_point_mass(learner, x0, false, rng));
  }
  return out;
}

inline double mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// Solved: the goal reached from every test start, and a mean return of at least -0.6 (at most
// one step more than the best on average).
inline void expect_solved(ValueLearner& learner, const std::string& what) {
  const std::vector<double> returns = greedy_returns(learner);
  for (std::size_t i = 0; i < returns.size(); ++i) {
    EXPECT_GT(returns[i], -3.0 + 1e-9) << what << ": start " << kTestStarts[i];
  }
  EXPECT_GE(mean(returns), -0.6 - 1e-9) << what;
}

}  // namespace gaitlab::testing
