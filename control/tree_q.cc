#include "control/tree_q.h"

#include <cmath>
#include <string>

#include "control/error.h"

namespace gaitlab {

int TreeModel::leaf_of(int root, std::span<const double> x) const {
  int node = root;
  while (feature[node] >= 0) {
    const double v = x[feature[node]];
    // xgboost compares in float: the same rounding keeps its trees' answers here.
    const bool go_left = float_splits ? static_cast<float>(v) < static_cast<float>(threshold[node])
                                      : v < threshold[node];
    node = go_left ? left[node] : right[node];
  }
  return left[node];
}

double TreeModel::leaf_value(int leaf, std::span<const double> x) const {
  const double* p = leaf_values.data() + static_cast<std::ptrdiff_t>(leaf) * leaf_size();
  if (!linear_leaves) return p[0];
  double q = p[inputs];
  for (int i = 0; i < inputs; ++i) q += p[i] * x[i];
  return q;
}

double TreeModel::value(std::span<const double> x) const {
  double q = base;
  for (int root : roots) q += leaf_value(leaf_of(root, x), x);
  return q;
}

void TreeModel::check(std::string_view where) const {
  const auto fail = [&](const std::string& why) {
    throw ControllerError(std::string(where) + ": trees: " + why);
  };
  const std::size_t n = feature.size();
  if (inputs < 1) fail("inputs must be at least 1");
  if (threshold.size() != n || left.size() != n || right.size() != n) {
    fail("feature, threshold, left and right must have one value per node");
  }
  if (leaf_values.size() % static_cast<std::size_t>(leaf_size()) != 0) {
    fail("leaf_values holds " + std::to_string(leaf_values.size()) +
         " values, not a whole number of leaves of " + std::to_string(leaf_size()));
  }
  for (int r : roots) {
    if (r < 0 || static_cast<std::size_t>(r) >= n)
      fail("root " + std::to_string(r) + " is no node");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string node = "node " + std::to_string(i);
    if (feature[i] >= inputs) fail(node + ": feature " + std::to_string(feature[i]) + " >= inputs");
    if (!std::isfinite(threshold[i])) fail(node + ": threshold is not finite");
    if (feature[i] < 0) {
      if (left[i] < 0 || left[i] >= leaf_count()) fail(node + ": leaf index out of range");
      continue;
    }
    // Children after their parent: every walk from a root ends.
    for (int child : {left[i], right[i]}) {
      if (child <= static_cast<int>(i) || static_cast<std::size_t>(child) >= n) {
        fail(node + ": child " + std::to_string(child) + " is not a later node");
      }
    }
  }
  for (double v : leaf_values) {
    if (!std::isfinite(v)) fail("a leaf value is not finite");
  }
  if (!std::isfinite(base)) fail("base is not finite");
}

ActionSampler::ActionSampler(int samples, int state_size, int action_size)
    : samples_(samples), input_(static_cast<std::size_t>(state_size + action_size), 0.0) {
  if (samples < 1) throw ControllerError("action sampler: needs at least one sample");
}

std::span<const double> ActionSampler::input(std::span<const double> state,
                                             std::span<const double> action) {
  std::copy(state.begin(), state.end(), input_.begin());
  std::copy(action.begin(), action.end(),
            input_.begin() + static_cast<std::ptrdiff_t>(state.size()));
  return input_;
}

namespace {

Schema<QTreePolicySpec> make_q_tree_policy_spec_schema() {
  using Q = QTreePolicySpec;
  Schema<Q> s("qtree");
  add_q_policy_common_keys(
      s, [](Q& q) -> FeatureSet& { return q.features; },
      [](Q& q) -> ActionSpec& { return q.action; });
  s.integer("action_samples", &Q::action_samples, 1, 100'000,
            "actions sampled for the greedy one (the first: every action 0.5; the others "
            "uniform), the seed paper's \"sampling the space of actions repeatedly\"");
  s.integer("action_seed", &Q::action_seed, 0, std::numeric_limits<std::int64_t>::max(),
            "seeds the greedy policy's samples at each episode's start");
  return s;
}

}  // namespace

const Schema<QTreePolicySpec>& q_tree_policy_spec_schema() {
  static const Schema<QTreePolicySpec> s = make_q_tree_policy_spec_schema();
  return s;
}

int q_tree_inputs(const RobotDescription& robot, const QTreePolicySpec& spec) {
  if (robot.joints.empty()) {
    throw ControllerError("robot '" + robot.name + "': a Q-tree policy needs a joint");
  }
  return FeatureExtractor(robot, spec.features).size() +
         static_cast<int>(robot.driven_joints().size());
}

QTreePolicy::QTreePolicy(const RobotDescription& robot, const QTreePolicySpec& spec,
                         TreeModel model)
    : spec_(spec),
      features_(robot, spec.features),
      model_(std::move(model)),
      sampler_(spec.action_samples, features_.size(),
               static_cast<int>(robot.driven_joints().size())),
      rng_(spec.action_seed),
      joints_(robot.joints),
      state_(static_cast<std::size_t>(features_.size()), 0.0),
      actions_(robot.driven_joints().size(), 0.0),
      outputs_(2 * robot.driven_joints().size(), 0.0) {
  const int inputs = q_tree_inputs(robot, spec);
  if (model_.inputs != inputs) {
    throw ControllerError("a Q-tree of " + std::to_string(model_.inputs) + " inputs for robot '" +
                          robot.name + "', which needs " + std::to_string(inputs));
  }
}

void QTreePolicy::set_ground(const WorldSettings& settings) {
  features_.set_ground(settings);
  rng_.seed(spec_.action_seed);
}

void QTreePolicy::act(const State& seen, std::span<SpringCommand> springs,
                      std::span<const double> feature_noise) {
  features_.compute(seen, state_);
  for (std::size_t i = 0; i < feature_noise.size(); ++i) state_[i] += feature_noise[i];
  sampler_.maximize([this](std::span<const double> x) { return model_.value(x); }, state_, actions_,
                    rng_);
  actions_to_springs(actions_, spec_.action, joints_, outputs_, springs);
}

}  // namespace gaitlab
