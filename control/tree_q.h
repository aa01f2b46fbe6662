// The greedy policy of a Q function made of regression trees (learning/q_tree.h's two learners
// learn one): Q(s, a) = base + the sum over the trees of the value of the leaf that [s, a] falls
// in, where a leaf's value is linear in [s, a] (the seed paper's model tree: "a simple linear
// regression on the inputs" in each leaf) or a constant (an ensemble fitted by xgboost, as in
// Ernst, Geurts and Wehenkel's fitted Q-iteration). A controller file of kind "qtree"
// (control/controller_file.h) holds one, so every program that takes --controller runs it without
// linking the library that fitted it.
//
// The trees are not differentiable in a, so the greedy action is found as the paper did ("by
// sampling the space of actions repeatedly"): `action_samples` actions, the first every value
// 0.5 (the start pose's rest angles), the others uniform in [0, 1]^m, and the one of the highest
// Q wins. The draws come from a generator the caller seeds, so the search is reproducible.
#pragma once

#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include "control/episode.h"
#include "control/features.h"
#include "control/q_policy.h"
#include "robots/description.h"
#include "util/random.h"
#include "util/schema.h"

namespace gaitlab {

// Trees over `inputs` values, stored flat. Node i is a split when feature[i] >= 0: an input
// goes to left[i] when x[feature[i]] < threshold[i], else to right[i]; a leaf when feature[i] < 0,
// its leaf index in left[i]. Leaf l's parameters are leaf_values[l * leaf_size() ...]: with
// linear_leaves, a weight per input then an intercept; otherwise one constant.
struct TreeModel {
  int inputs = 0;
  double base = 0.0;           // added to the trees' sum (xgboost's base_score)
  bool linear_leaves = false;  // a linear regression in each leaf (the model tree)
  bool float_splits = false;   // compare float(x) < threshold, as xgboost does
  std::vector<int> roots;      // each tree's first node
  std::vector<int> feature;    // per node; -1 for a leaf
  std::vector<double> threshold;
  std::vector<int> left, right;
  std::vector<double> leaf_values;

  int leaf_size() const { return linear_leaves ? inputs + 1 : 1; }
  int leaf_count() const { return static_cast<int>(leaf_values.size()) / leaf_size(); }
  // The leaf `x` falls in, in the tree from `root`.
  int leaf_of(int root, std::span<const double> x) const;
  double leaf_value(int leaf, std::span<const double> x) const;
  // Q at x (inputs values). No allocation.
  double value(std::span<const double> x) const;
  // Throws ControllerError (prefixed by `where`) unless the arrays describe trees over `inputs`
  // values: sizes agree, every child index is a later node of the same array, every leaf index
  // is a leaf, every value finite.
  void check(std::string_view where) const;
  friend bool operator==(const TreeModel&, const TreeModel&) = default;
};

// The greedy action of a Q function by sampling actions (see the top of this file).
class ActionSampler {
 public:
  // For states of `state_size` features and actions of `action_size` values; `samples` >= 1.
  ActionSampler(int samples, int state_size, int action_size);

  // Writes the best of the sampled actions into `action` and returns its Q; `q` is called as
  // q(std::span<const double> input) on [state, action]. No allocation.
  template <class Q>
  double maximize(const Q& q, std::span<const double> state, std::span<double> action,
                  std::mt19937_64& rng) {
    std::copy(state.begin(), state.end(), input_.begin());
    const std::span<double> a = std::span<double>(input_).subspan(state.size());
    double best = -std::numeric_limits<double>::infinity();
    for (int k = 0; k < samples_; ++k) {
      for (double& x : a) x = k == 0 ? 0.5 : uniform01(rng);
      const double value = q(std::span<const double>(input_));
      // The first sample always counts, so a NaN model still gives an action in the box.
      if (k == 0 || value > best) {
        best = value;
        std::copy(a.begin(), a.end(), action.begin());
      }
    }
    return best;
  }
  // [state, action] in the sampler's buffer, for one evaluation. No allocation.
  std::span<const double> input(std::span<const double> state, std::span<const double> action);

  int samples() const { return samples_; }

 private:
  int samples_;
  std::vector<double> input_;
};

// Everything a tree policy is but its trees: the features it reads, what its actions drive
// (control/q_policy.h's ActionSpec, as the network policy's), and the greedy search.
struct QTreePolicySpec {
  FeatureSet features = FeatureSet::kSeed26;
  ActionSpec action;
  int action_samples = 64;
  std::uint64_t action_seed = 1;
  friend bool operator==(const QTreePolicySpec&, const QTreePolicySpec&) = default;
};

// The keys of a QTreePolicySpec (a controller file's [qtree], and a learn config's): features,
// stiffness, action_samples, action_seed.
const Schema<QTreePolicySpec>& q_tree_policy_spec_schema();

// The inputs of a tree policy's Q for a robot: features + joints. Throws ControllerError if the
// robot lacks what the features need or has no joint.
int q_tree_inputs(const RobotDescription& robot, const QTreePolicySpec& spec);

// The greedy policy. The sampled actions draw from a generator seeded with spec.action_seed at
// each episode's reset (set_ground), so every episode of the same policy acts alike. No
// allocation in act().
class QTreePolicy final : public Policy {
 public:
  // `model` must have q_tree_inputs(robot, spec) inputs (else ControllerError).
  QTreePolicy(const RobotDescription& robot, const QTreePolicySpec& spec, TreeModel model);

  int feature_count() const override { return features_.size(); }
  void set_ground(const WorldSettings& settings) override;
  void act(const State& seen, std::span<SpringCommand> springs,
           std::span<const double> feature_noise) override;

  const TreeModel& model() const { return model_; }

 private:
  QTreePolicySpec spec_;
  FeatureExtractor features_;
  TreeModel model_;
  ActionSampler sampler_;
  std::mt19937_64 rng_;
  std::vector<JointDesc> joints_;
  std::vector<double> state_, actions_, outputs_;
};

}  // namespace gaitlab
