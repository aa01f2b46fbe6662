// The regression-tree Q-learners (`learn --method qtree`), one chosen by [qtree] learner:
//
// "model-tree" (ModelTreeLearner), the seed paper's: Q(s, a) one model tree (learning/
// model_tree.h), grown online. Each control step's transition gives the sample x = [s, a],
// y = r + gamma max_a' Q(s', a') (or r at a terminal state), the max over sampled actions
// (control/tree_q.h's ActionSampler, "sampling the space of actions repeatedly"); the sample
// keeps (r, terminal, s') so that every `refit_every` transitions all the stored samples get
// their targets again from the current tree and every leaf is refitted: the paper's stale values
// ("networks had to be thrown away as old values didn't correctly take into account new
// information") are recomputed instead. The tree's memory is bounded (ModelTreeParams), which
// the paper's was not ("unable to reach an acceptable error level without using up all
// available memory quickly").
//
// "fitted-q" (FittedQLearner): fitted Q-iteration with tree ensembles (Ernst, Geurts and
// Wehenkel 2005, "Tree-based batch mode reinforcement learning"), the known way to make trees
// learn Q. The transitions go into a replay of the last `capacity` (learning/replay_buffer.h);
// every `fit_every` episodes, `iterations` times: targets y = r + gamma max_a' Q(s', a') from the
// current ensemble (the max over sampled actions), and a new ensemble fitted to them from
// scratch by gradient-boosted trees (xgboost, learning/xgboost_fit.h). Q before the first fit
// is 0. xgboost runs on one thread: its exact fits are the same bits at 1 and 2 threads
// (tests/learning/q_tree_test.cc), but on the two shared cores this project runs on, libgomp's
// spinning workers made a fit 20 times slower at 2 threads (benchmarks/learning_bench
// BM_XgboostFit, 5000 rows of 39 inputs, 50 trees of depth 6, load average 8.5: 1.2 s at 1
// thread, 23.6 s at 2; with OMP_WAIT_POLICY=passive 1.2 s at 2, no gain either).
//
// Both explore as the network learner does (add_exploration): with probability
// exploration_epsilon a uniformly random action, else N(0, exploration_sigma) on each greedy
// action value, clamped to [0, 1].
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "control/tree_q.h"
#include "learning/model_tree.h"
#include "learning/replay_buffer.h"
#include "learning/value_learner.h"
#include "learning/xgboost_fit.h"

namespace gaitlab {

enum class TreeLearnerKind { kModelTree, kFittedQ };

struct QTreeParams {
  TreeLearnerKind learner = TreeLearnerKind::kModelTree;
  double gamma = 0.99;  // discount per control step
  double exploration_sigma = 0.1;
  double exploration_epsilon = 0.0;  // the share of uniformly random actions (add_exploration)
  // model-tree
  ModelTreeParams tree;
  int refit_every = 3000;  // transitions between recomputing every stored target; 0 = never
  // fitted-q
  int capacity = 30'000;  // transitions kept (the oldest replaced)
  int fit_every = 10;     // episodes between fits
  int iterations = 5;     // fitted Q-iterations per fit
  XgboostParams boost;
};

// The learner `params` choose, for states of `state_size` features and `action_size` actions,
// acting as `policy` says (its action_samples also take the targets' max). Throws LearnError on
// unusable parameters.
std::unique_ptr<ValueLearner> make_tree_learner(const QTreePolicySpec& policy,
                                                const QTreeParams& params, int state_size,
                                                int action_size);

class ModelTreeLearner final : public ValueLearner {
 public:
  ModelTreeLearner(const QTreePolicySpec& policy, const QTreeParams& params, int state_size,
                   int action_size);

  int state_size() const override { return state_size_; }
  int action_size() const override { return action_size_; }
  // No allocation.
  double act(std::span<const double> state, std::span<double> action, bool explore,
             std::mt19937_64& rng) override;
  // Every transition is an update: its sample goes into the tree.
  bool learn(const Transition& transition, std::mt19937_64& rng) override;
  // |y - Q(s, a)| of the last transition, before it was added.
  double last_td_error() const override { return last_td_error_; }
  std::uint64_t updates() const override { return transitions_; }
  std::uint64_t refits() const { return refits_; }
  const ModelTree& tree() const { return tree_; }

  ControllerFile policy_file(const RobotDescription& robot) const override;
  void save(ByteWriter& out) const override;
  void load(ByteReader& in) override;

 private:
  double target(std::span<const double> next_state, double reward, bool terminal,
                std::mt19937_64& rng);

  QTreePolicySpec policy_;
  QTreeParams params_;
  int state_size_, action_size_;
  ModelTree tree_;
  ActionSampler sampler_;
  std::vector<double> input_, payload_, next_action_, noise_;
  std::uint64_t transitions_ = 0, refits_ = 0;
  double last_td_error_ = 0.0;
};

class FittedQLearner final : public ValueLearner {
 public:
  FittedQLearner(const QTreePolicySpec& policy, const QTreeParams& params, int state_size,
                 int action_size);

  int state_size() const override { return state_size_; }
  int action_size() const override { return action_size_; }
  // No allocation.
  double act(std::span<const double> state, std::span<double> action, bool explore,
             std::mt19937_64& rng) override;
  // Stores the transition; Q changes only at the fits.
  bool learn(const Transition& transition, std::mt19937_64& rng) override;
  // Fits when fit_every episodes have ended since the last fit.
  bool end_episode(std::mt19937_64& rng) override;
  // Mean |y - Q(s, a)| over the replay after the last fit's last iteration.
  double last_td_error() const override { return last_td_error_; }
  std::uint64_t updates() const override { return fits_; }
  std::uint64_t episodes() const { return episodes_; }
  const TreeModel& model() const { return model_; }

  ControllerFile policy_file(const RobotDescription& robot) const override;
  void save(ByteWriter& out) const override;
  void load(ByteReader& in) override;

 private:
  void fit(std::mt19937_64& rng);

  QTreePolicySpec policy_;
  QTreeParams params_;
  int state_size_, action_size_;
  ReplayBuffer replay_;
  TreeModel model_;
  ActionSampler sampler_;
  std::vector<double> next_action_, noise_;
  std::uint64_t episodes_ = 0, fits_ = 0;
  double last_td_error_ = 0.0;
};

}  // namespace gaitlab
