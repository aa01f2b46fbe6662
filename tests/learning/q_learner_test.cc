#include "learning/q_learner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tests/learning/point_mass.h"
#include "tests/support/allocation_counter.h"
#include "util/random.h"

namespace gaitlab {
namespace {

using testing::expect_solved;
using testing::greedy_returns;
using testing::mean;
using testing::train_point_mass;

QPolicySpec point_mass_network() {
  QPolicySpec n;
  n.hidden = {16};
  return n;
}

QLearnerParams point_mass_params() {
  QLearnerParams p;
  p.gamma = 0.95;
  p.step.learning_rate = 3e-3;
  p.replay_capacity = 5000;
  p.replay_start = 64;
  p.batch_size = 16;
  p.target_period = 50;
  p.exploration_sigma = 0.3;
  return p;
}

// The untrained network does not solve it (the test tells learning from luck).
TEST(QLearnerTest, AnUntrainedNetworkDoesNotSolveThePointMass) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    QLearner learner(point_mass_network(), point_mass_params(), 1, 1, seed);
    EXPECT_LT(mean(greedy_returns(learner)), -1.0) << "seed " << seed;
  }
}

// The fixed learner (replay and a target network) solves it after 300 episodes, on each of
// three seeds.
TEST(QLearnerTest, SolvesThePointMassWithReplayAndATargetNetwork) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    QLearner learner(point_mass_network(), point_mass_params(), 1, 1, seed);
    train_point_mass(learner, seed, 0, 300);
    expect_solved(learner, "seed " + std::to_string(seed));
  }
}

// The paper's plain online version (no replay, no target) on the same problem.
TEST(QLearnerTest, ThePapersOnlineVersionSolvesThePointMass) {
  QLearnerParams p = point_mass_params();
  p.replay = false;
  p.target_network = false;
  QLearner learner(point_mass_network(), p, 1, 1, 4);
  train_point_mass(learner, 4, 0, 600);
  expect_solved(learner, "online");
}

// Updates happen every train_every transitions once the replay holds replay_start; the target
// is copied when made and every target_period updates.
// Epsilon-greedy: a share epsilon of the actions uniformly random (every value replaced, within
// [0, 1]), the others the greedy action with its Gaussian noise; epsilon = 0 draws exactly the
// noise it drew before the option existed.
TEST(QLearnerTest, ExplorationActsAtRandomAShareEpsilonOfTheTime) {
  std::mt19937_64 rng(7);
  std::vector<double> action(3), noise(3), expected_noise(3);
  int random_actions = 0;
  const int draws = 20'000;
  for (int i = 0; i < draws; ++i) {
    std::fill(action.begin(), action.end(), 0.5);
    add_exploration(action, 0.0, 0.25, noise, rng);
    if (action[0] != 0.5) {
      ++random_actions;
      for (double a : action) {
        EXPECT_GE(a, 0.0);
        EXPECT_LE(a, 1.0);
        EXPECT_NE(a, 0.5);
      }
    }
  }
  // Binomial: 0.25 +- 0.0031 (one standard deviation at 20000 draws); 5 of them allowed.
  EXPECT_NEAR(static_cast<double>(random_actions) / draws, 0.25, 0.016);

  std::mt19937_64 reference(11), with_option(11);
  std::vector<double> a(3, 0.5), b(3, 0.5);
  add_exploration(a, 0.1, 0.0, noise, with_option);
  fill_gaussian(reference, 0.1, expected_noise);
  for (std::size_t i = 0; i < b.size(); ++i) b[i] = std::clamp(b[i] + expected_noise[i], 0.0, 1.0);
  EXPECT_EQ(a, b);
  EXPECT_EQ(reference(), with_option());
}

TEST(QLearnerTest, UpdatesAndTargetCopiesHappenWhenConfigured) {
  QLearnerParams p = point_mass_params();
  p.replay_start = 10;
  p.train_every = 3;
  p.target_period = 4;
  QLearner learner(point_mass_network(), p, 1, 1, 1);
  std::mt19937_64 rng(9);
  const std::vector<double> s = {0.0}, a = {0.5}, next = {0.1};
  EXPECT_EQ(learner.target_copies(), 1u);
  int expected_updates = 0;
  for (int k = 1; k <= 100; ++k) {
    const bool updated = learner.learn({s, a, -0.1, next, false}, rng);
    const bool due = k % 3 == 0 && k >= 10;
    EXPECT_EQ(updated, due) << "transition " << k;
    expected_updates += due ? 1 : 0;
    EXPECT_EQ(learner.updates(), static_cast<std::uint64_t>(expected_updates));
    EXPECT_EQ(learner.target_copies(), 1u + static_cast<std::uint64_t>(expected_updates / 4));
  }
  EXPECT_EQ(learner.transitions(), 100u);

  // Without replay every due transition is an update at once; without a target, no copies.
  p.replay = false;
  p.target_network = false;
  QLearner online(point_mass_network(), p, 1, 1, 1);
  for (int k = 1; k <= 9; ++k) online.learn({s, a, -0.1, next, false}, rng);
  EXPECT_EQ(online.updates(), 3u);
  EXPECT_EQ(online.target_copies(), 0u);
}

// The same seeds and transitions give the same bits; a learner saved half-way and loaded into a
// fresh one ends exactly where the uninterrupted one does.
TEST(QLearnerTest, RerunsAndResumesBitIdentically) {
  const QLearnerParams p = point_mass_params();
  const auto train = [](QLearner& learner, int from, int to) {
    train_point_mass(learner, 5, from, to);
  };
  QLearner a(point_mass_network(), p, 1, 1, 5), b(point_mass_network(), p, 1, 1, 5);
  train(a, 0, 30);
  train(b, 0, 15);
  ByteWriter saved;
  b.save(saved);
  QLearner c(point_mass_network(), p, 1, 1, 99);  // other initial weights: all replaced by the load
  ByteReader in(saved.bytes());
  c.load(in);
  EXPECT_TRUE(in.at_end());
  train(c, 15, 30);
  ByteWriter end_a, end_c;
  a.save(end_a);
  c.save(end_c);
  EXPECT_GT(a.updates(), 0u);
  EXPECT_EQ(end_a.bytes(), end_c.bytes());
}

TEST(QLearnerTest, ActingAndLearningDoNotAllocate) {
  QLearnerParams p;  // the defaults (replay and target) on the paper's 39-74-1 network
  p.replay_capacity = 100;
  p.replay_start = 4;
  p.batch_size = 4;
  QLearner learner(QPolicySpec{}, p, 26, 13, 1);
  std::vector<double> s(26, 0.1), next(26, 0.2), action(13);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 4; ++k) learner.learn({s, action, 0.0, next, false}, rng);
  testing::AllocationCounter counter;
  learner.act(s, action, true, rng);
  learner.learn({s, action, 0.01, next, false}, rng);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace gaitlab
