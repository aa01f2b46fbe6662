// The regression-tree Q-learners: the seed paper's model tree and fitted Q-iteration with
// xgboost's ensembles solve the point mass; their updates and refits happen when configured;
// they act without allocating and resume bit-exactly; xgboost's fits do not depend on its
// thread count (the learner uses one all the same: learning/q_tree.h says why).
#include "learning/q_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "robots/loader.h"
#include "tests/learning/point_mass.h"
#include "tests/support/allocation_counter.h"
#include "util/random.h"

namespace gaitlab {
namespace {

using testing::expect_solved;
using testing::greedy_returns;
using testing::mean;
using testing::train_point_mass;

QTreePolicySpec point_mass_policy() {
  QTreePolicySpec p;
  p.action_samples = 16;
  return p;
}

QTreeParams model_tree_params() {
  QTreeParams p;
  p.gamma = 0.95;
  p.exploration_sigma = 0.5;
  p.tree.split_error = 0.1;
  p.tree.max_leaves = 32;
  p.tree.leaf_capacity = 256;
  p.tree.min_split_samples = 64;
  p.refit_every = 100;
  return p;
}

QTreeParams fitted_q_params() {
  QTreeParams p;
  p.learner = TreeLearnerKind::kFittedQ;
  p.gamma = 0.95;
  p.exploration_sigma = 0.3;
  p.capacity = 5000;
  p.fit_every = 20;
  p.iterations = 10;
  p.boost.trees = 20;
  p.boost.max_depth = 4;
  return p;
}

// Q = 0 everywhere before any learning: the greedy action is the first sample, a = 0.5, which
// stays put and reaches the goal from no test start.
TEST(QTreeTest, AnUntrainedTreeDoesNotSolveThePointMass) {
  for (const QTreeParams& p : {model_tree_params(), fitted_q_params()}) {
    auto learner = make_tree_learner(point_mass_policy(), p, 1, 1);
    EXPECT_LT(mean(greedy_returns(*learner)), -1.0);
  }
}

// With splits that wait for a settled error (split_error 0.1, 64 samples) and targets recomputed
// every 100 transitions; a tree that splits on the first, noisy targets (split_error 0.02, 32
// samples, no early refits) spends its 32 leaves in 50 episodes and stays wrong: the paper's
// two failures, measured.
TEST(QTreeTest, TheModelTreeSolvesThePointMass) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ModelTreeLearner learner(point_mass_policy(), model_tree_params(), 1, 1);
    train_point_mass(learner, seed, 0, 300);
    expect_solved(learner, "seed " + std::to_string(seed));
    EXPECT_LE(learner.tree().leaves(), 32);
  }
}

TEST(QTreeTest, FittedQIterationSolvesThePointMass) {
  for (std::uint64_t seed : {1u, 2u}) {
    FittedQLearner learner(point_mass_policy(), fitted_q_params(), 1, 1);
    train_point_mass(learner, seed, 0, 200);
    expect_solved(learner, "seed " + std::to_string(seed));
  }
}

// The model tree refits every refit_every transitions, exactly; every transition updates it.
TEST(QTreeTest, ModelTreeRefitsExactlyWhenConfigured) {
  QTreeParams p = model_tree_params();
  p.refit_every = 7;
  ModelTreeLearner learner(point_mass_policy(), p, 1, 1);
  std::mt19937_64 rng(9);
  const std::vector<double> s = {0.0}, a = {0.5}, next = {0.1};
  for (int k = 1; k <= 50; ++k) {
    EXPECT_TRUE(learner.learn({s, a, -0.1, next, false}, rng));
    EXPECT_EQ(learner.refits(), static_cast<std::uint64_t>(k / 7)) << "transition " << k;
  }
  EXPECT_EQ(learner.updates(), 50u);
  p.refit_every = 0;
  ModelTreeLearner never(point_mass_policy(), p, 1, 1);
  for (int k = 1; k <= 50; ++k) never.learn({s, a, -0.1, next, false}, rng);
  EXPECT_EQ(never.refits(), 0u);
}

// Fitted Q-iteration fits at the end of every fit_every-th episode and at no other time.
TEST(QTreeTest, FittedQFitsExactlyWhenConfigured) {
  QTreeParams p = fitted_q_params();
  p.fit_every = 3;
  p.iterations = 2;
  p.boost.trees = 2;
  FittedQLearner learner(point_mass_policy(), p, 1, 1);
  std::mt19937_64 rng(9);
  const std::vector<double> s = {0.0}, a = {0.5}, next = {0.1};
  for (int episode = 1; episode <= 10; ++episode) {
    for (int k = 0; k < 5; ++k) EXPECT_FALSE(learner.learn({s, a, -0.1, next, false}, rng));
    EXPECT_EQ(learner.end_episode(rng), episode % 3 == 0) << "episode " << episode;
    EXPECT_EQ(learner.updates(), static_cast<std::uint64_t>(episode / 3));
  }
  EXPECT_EQ(learner.model().roots.size(), 2u);  // the last fit's trees
}

// xgboost's exact fits are the same at 1 and 2 threads, bit for bit, and the TreeModel made from
// its JSON reproduces the targets it was fitted to (a step and a ramp, fitted closely).
TEST(QTreeTest, XgboostFitsDoNotDependOnThreadsAndConvertFaithfully) {
  std::mt19937_64 rng(3);
  std::vector<float> inputs, targets;
  for (int i = 0; i < 1000; ++i) {
    const double x0 = uniform01(rng), x1 = uniform01(rng);
    inputs.push_back(static_cast<float>(x0));
    inputs.push_back(static_cast<float>(x1));
    targets.push_back(static_cast<float>((x0 < 0.4 ? 1.0 : -1.0) + 0.5 * x1));
  }
  XgboostParams p;
  p.trees = 10;
  p.eta = 0.5;
  const TreeModel one = fit_xgboost(p, inputs, 2, targets, 1);
  const TreeModel two = fit_xgboost(p, inputs, 2, targets, 2);
  EXPECT_EQ(one, two);
  double sse = 0.0;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const std::vector<double> x = {inputs[2 * i], inputs[2 * i + 1]};
    const double e = one.value(x) - targets[i];
    sse += e * e;
  }
  EXPECT_LT(std::sqrt(sse / static_cast<double>(targets.size())), 0.05);
}

TEST(QTreeTest, ActingDoesNotAllocate) {
  QTreePolicySpec policy;  // 64 samples
  std::vector<double> s(26, 0.1), next(26, 0.2), action(13);
  std::mt19937_64 rng(3);
  ModelTreeLearner tree(policy, QTreeParams{}, 26, 13);
  QTreeParams fq = fitted_q_params();
  fq.fit_every = 1;
  fq.boost.trees = 3;
  fq.iterations = 1;
  FittedQLearner fitted(policy, fq, 26, 13);
  for (ValueLearner* learner : std::initializer_list<ValueLearner*>{&tree, &fitted}) {
    for (int k = 0; k < 40; ++k) {
      s[0] = 0.01 * k;
      learner->learn({s, action, 0.01 * (k % 5), next, false}, rng);
    }
    learner->end_episode(rng);
    testing::AllocationCounter counter;
    learner->act(s, action, true, rng);
    EXPECT_EQ(counter.count(), 0u);
  }
}

// The policy a learner's file makes (what simulate runs) acts without allocating too.
TEST(QTreeTest, TheTreePolicyActsWithoutAllocating) {
  const RobotDescription robot =
      load_robot(std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml");
  QTreeParams p = fitted_q_params();
  p.fit_every = 1;
  p.iterations = 1;
  p.boost.trees = 3;
  FittedQLearner learner(QTreePolicySpec{}, p, 26, 13);
  std::vector<double> s(26, 0.1), next(26, 0.2), action(13, 0.5);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 40; ++k) {
    s[1] = 0.02 * k;
    learner.learn({s, action, 0.01 * (k % 5), next, false}, rng);
  }
  learner.end_episode(rng);
  const std::unique_ptr<Policy> policy = make_policy(learner.policy_file(robot), robot);
  policy->set_ground(WorldSettings{});
  State state;
  for (const BodyDesc& b : robot.bodies) state.bodies.push_back({b.position.x, b.position.y});
  state.joints.resize(robot.joints.size());
  std::vector<SpringCommand> springs(robot.joints.size());
  testing::AllocationCounter counter;
  policy->act(state, springs, {});
  EXPECT_EQ(counter.count(), 0u);
}

// Saved half-way and loaded into a fresh learner, each ends where the uninterrupted one does.
TEST(QTreeTest, RerunsAndResumesBitIdentically) {
  for (const QTreeParams& p : {model_tree_params(), fitted_q_params()}) {
    auto a = make_tree_learner(point_mass_policy(), p, 1, 1);
    auto b = make_tree_learner(point_mass_policy(), p, 1, 1);
    auto c = make_tree_learner(point_mass_policy(), p, 1, 1);
    train_point_mass(*a, 5, 0, 60);
    train_point_mass(*b, 5, 0, 30);
    ByteWriter saved;
    b->save(saved);
    ByteReader in(saved.bytes());
    c->load(in);
    EXPECT_TRUE(in.at_end());
    train_point_mass(*c, 5, 30, 60);
    ByteWriter end_a, end_c;
    a->save(end_a);
    c->save(end_c);
    EXPECT_GT(a->updates(), 0u);
    EXPECT_EQ(end_a.bytes(), end_c.bytes());
  }
}

}  // namespace
}  // namespace gaitlab
