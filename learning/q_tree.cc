#include "learning/q_tree.h"

#include <cmath>
#include <string>

#include "learning/error.h"

namespace gaitlab {
namespace {

void check(const QTreeParams& p) {
  const bool ok = p.gamma >= 0.0 && p.gamma <= 1.0 && p.exploration_sigma >= 0.0 &&
                  p.exploration_epsilon >= 0.0 && p.exploration_epsilon <= 1.0 &&
                  p.refit_every >= 0 && p.capacity >= 1 && p.fit_every >= 1 && p.iterations >= 1 &&
                  p.boost.trees >= 1 && p.boost.max_depth >= 1 && p.boost.eta > 0.0 &&
                  p.boost.lambda >= 0.0 && p.boost.min_child_weight >= 0.0;
  if (!ok) throw LearnError("Q-tree learner: a parameter out of range");
}

// A sample's payload in the model tree: what its target is computed from again.
constexpr int kReward = 0, kTerminal = 1, kNextState = 2;

}  // namespace

std::unique_ptr<ValueLearner> make_tree_learner(const QTreePolicySpec& policy,
                                                const QTreeParams& params, int state_size,
                                                int action_size) {
  if (params.learner == TreeLearnerKind::kFittedQ) {
    return std::make_unique<FittedQLearner>(policy, params, state_size, action_size);
  }
  return std::make_unique<ModelTreeLearner>(policy, params, state_size, action_size);
}

ModelTreeLearner::ModelTreeLearner(const QTreePolicySpec& policy, const QTreeParams& params,
                                   int state_size, int action_size)
    : policy_(policy),
      params_((check(params), params)),
      state_size_(state_size),
      action_size_(action_size),
      tree_(params.tree, state_size + action_size, state_size + kNextState),
      sampler_(policy.action_samples, state_size, action_size),
      input_(static_cast<std::size_t>(state_size + action_size), 0.0),
      payload_(static_cast<std::size_t>(state_size + kNextState), 0.0),
      next_action_(static_cast<std::size_t>(action_size), 0.0),
      noise_(static_cast<std::size_t>(action_size), 0.0) {}

double ModelTreeLearner::act(std::span<const double> state, std::span<double> action, bool explore,
                             std::mt19937_64& rng) {
  const double q = sampler_.maximize([this](std::span<const double> x) { return tree_.value(x); },
                                     state, action, rng);
  if (explore)
    add_exploration(action, params_.exploration_sigma, params_.exploration_epsilon, noise_, rng);
  return q;
}

double ModelTreeLearner::target(std::span<const double> next_state, double reward, bool terminal,
                                std::mt19937_64& rng) {
  if (terminal) return reward;
  return reward + params_.gamma * sampler_.maximize(
                                      [this](std::span<const double> x) { return tree_.value(x); },
                                      next_state, next_action_, rng);
}

bool ModelTreeLearner::learn(const Transition& t, std::mt19937_64& rng) {
  ++transitions_;
  const double y = target(t.next_state, t.reward, t.terminal, rng);
  std::copy(t.state.begin(), t.state.end(), input_.begin());
  std::copy(t.action.begin(), t.action.end(), input_.begin() + state_size_);
  last_td_error_ = std::abs(y - tree_.value(input_));
  payload_[kReward] = t.reward;
  payload_[kTerminal] = t.terminal ? 1.0 : 0.0;
  std::copy(t.next_state.begin(), t.next_state.end(), payload_.begin() + kNextState);
  tree_.add(input_, y, payload_);
  if (params_.refit_every > 0 &&
      transitions_ % static_cast<std::uint64_t>(params_.refit_every) == 0) {
    tree_.retarget([&](std::span<const double>, std::span<const double> p) {
      return target(p.subspan(kNextState), p[kReward], p[kTerminal] != 0.0, rng);
    });
    ++refits_;
  }
  return true;
}

ControllerFile ModelTreeLearner::policy_file(const RobotDescription& robot) const {
  return make_controller_file(policy_, tree_.model(), robot);
}

void ModelTreeLearner::save(ByteWriter& out) const {
  out.u64(transitions_);
  out.u64(refits_);
  out.f64(last_td_error_);
  tree_.save(out);
}

void ModelTreeLearner::load(ByteReader& in) {
  transitions_ = in.u64();
  refits_ = in.u64();
  last_td_error_ = in.f64();
  tree_.load(in);
}

FittedQLearner::FittedQLearner(const QTreePolicySpec& policy, const QTreeParams& params,
                               int state_size, int action_size)
    : policy_(policy),
      params_((check(params), params)),
      state_size_(state_size),
      action_size_(action_size),
      replay_(params.capacity, state_size, action_size),
      sampler_(policy.action_samples, state_size, action_size),
      next_action_(static_cast<std::size_t>(action_size), 0.0),
      noise_(static_cast<std::size_t>(action_size), 0.0) {
  model_.inputs = state_size + action_size;
  model_.float_splits = true;
}

double FittedQLearner::act(std::span<const double> state, std::span<double> action, bool explore,
                           std::mt19937_64& rng) {
  const double q = sampler_.maximize([this](std::span<const double> x) { return model_.value(x); },
                                     state, action, rng);
  if (explore)
    add_exploration(action, params_.exploration_sigma, params_.exploration_epsilon, noise_, rng);
  return q;
}

bool FittedQLearner::learn(const Transition& t, std::mt19937_64& /*rng*/) {
  replay_.add(t);
  return false;
}

bool FittedQLearner::end_episode(std::mt19937_64& rng) {
  ++episodes_;
  if (episodes_ % static_cast<std::uint64_t>(params_.fit_every) != 0 || replay_.size() == 0) {
    return false;
  }
  fit(rng);
  return true;
}

void FittedQLearner::fit(std::mt19937_64& rng) {
  const int n = replay_.size();
  const int columns = state_size_ + action_size_;
  std::vector<float> inputs(static_cast<std::size_t>(n) * columns), targets(n);
  for (int i = 0; i < n; ++i) {
    const Transition t = replay_.at(i);
    float* row = inputs.data() + static_cast<std::ptrdiff_t>(i) * columns;
    std::copy(t.state.begin(), t.state.end(), row);
    std::copy(t.action.begin(), t.action.end(), row + state_size_);
  }
  const auto q = [this](std::span<const double> x) { return model_.value(x); };
  for (int k = 0; k < params_.iterations; ++k) {
    for (int i = 0; i < n; ++i) {
      const Transition t = replay_.at(i);
      const double next = t.terminal ? 0.0 : sampler_.maximize(q, t.next_state, next_action_, rng);
      targets[i] = static_cast<float>(t.reward + params_.gamma * next);
    }
    model_ = fit_xgboost(params_.boost, inputs, columns, targets, 1);
  }
  double error = 0.0;
  for (int i = 0; i < n; ++i) {
    const Transition t = replay_.at(i);
    error += std::abs(targets[i] - model_.value(sampler_.input(t.state, t.action)));
  }
  last_td_error_ = error / n;
  ++fits_;
}

ControllerFile FittedQLearner::policy_file(const RobotDescription& robot) const {
  return make_controller_file(policy_, model_, robot);
}

void FittedQLearner::save(ByteWriter& out) const {
  out.u64(episodes_);
  out.u64(fits_);
  out.f64(last_td_error_);
  save_tree_model(out, model_);
  replay_.save(out);
}

void FittedQLearner::load(ByteReader& in) {
  episodes_ = in.u64();
  fits_ = in.u64();
  last_td_error_ = in.f64();
  TreeModel m = load_tree_model(in);
  if (m.inputs != model_.inputs || m.linear_leaves || !m.float_splits) {
    throw CheckpointError("fitted Q: a saved ensemble of another shape");
  }
  model_ = std::move(m);
  replay_.load(in);
}

}  // namespace gaitlab
