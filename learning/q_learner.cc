#include "learning/q_learner.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "learning/error.h"
#include "util/random.h"

namespace gaitlab {
namespace {

std::vector<int> shape(const QPolicySpec& p, int state_size, int action_size) {
  std::vector<int> layers = {state_size + action_size};
  layers.insert(layers.end(), p.hidden.begin(), p.hidden.end());
  layers.push_back(1);
  return layers;
}

void check(const QLearnerParams& p) {
  const bool ok = p.gamma >= 0.0 && p.gamma <= 1.0 && p.td_clip >= 0.0 && p.replay_capacity >= 1 &&
                  p.replay_start >= 1 && p.batch_size >= 1 && p.train_every >= 1 &&
                  p.target_period >= 1 && p.exploration_sigma >= 0.0 &&
                  p.exploration_epsilon >= 0.0 && p.exploration_epsilon <= 1.0 &&
                  p.step.learning_rate > 0.0;
  if (!ok) throw LearnError("Q-learner: a parameter out of range");
  if (p.replay && p.replay_start > p.replay_capacity) {
    throw LearnError("Q-learner: replay_start " + std::to_string(p.replay_start) +
                     " > replay_capacity " + std::to_string(p.replay_capacity));
  }
}

}  // namespace

QLearner::QLearner(const QPolicySpec& policy, const QLearnerParams& params, int state_size,
                   int action_size, std::uint64_t init_seed)
    : policy_(policy),
      params_(params),
      state_size_(state_size),
      action_size_(action_size),
      network_(shape(policy, state_size, action_size), policy.activation),
      step_(params.step, network_.parameter_count()),
      ascent_(policy.ascent, state_size, action_size),
      gradient_(static_cast<std::size_t>(network_.parameter_count()), 0.0),
      next_action_(static_cast<std::size_t>(action_size), 0.0),
      noise_(static_cast<std::size_t>(action_size), 0.0),
      batch_(static_cast<std::size_t>(params.replay ? params.batch_size : 0), 0) {
  check(params);
  network_.initialize(init_seed);
  if (params.target_network) {
    target_.emplace(network_);
    ++target_copies_;
  }
  if (params.replay) replay_.emplace(params.replay_capacity, state_size, action_size);
}

double QLearner::act(std::span<const double> state, std::span<double> action, bool explore,
                     std::mt19937_64& rng) {
  const double q = ascent_.maximize(network_, state, action, rng);
  if (explore)
    add_exploration(action, params_.exploration_sigma, params_.exploration_epsilon, noise_, rng);
  return q;
}

ControllerFile QLearner::policy_file(const RobotDescription& robot) const {
  return make_controller_file(policy_, network_.parameters(), robot);
}

double QLearner::target(const Transition& t, std::mt19937_64& rng) {
  if (t.terminal) return t.reward;
  QNetwork& net = target_ ? *target_ : network_;
  return t.reward + params_.gamma * ascent_.maximize(net, t.next_state, next_action_, rng);
}

bool QLearner::learn(const Transition& transition, std::mt19937_64& rng) {
  ++transitions_;
  if (replay_) replay_->add(transition);
  if (transitions_ % static_cast<std::uint64_t>(params_.train_every) != 0) return false;
  if (replay_) {
    if (replay_->size() < params_.replay_start) return false;
    for (int& i : batch_) i = replay_->sample(rng);
    update(batch_, nullptr, rng);
  } else {
    update({}, &transition, rng);
  }
  return true;
}

void QLearner::update(std::span<const int> batch, const Transition* single, std::mt19937_64& rng) {
  std::fill(gradient_.begin(), gradient_.end(), 0.0);
  const std::size_t n = single != nullptr ? 1 : batch.size();
  double td_sum = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const Transition t = single != nullptr ? *single : replay_->at(batch[k]);
    const double y = target(t, rng);
    const double error = ascent_.value(network_, t.state, t.action) - y;
    td_sum += std::abs(error);
    const double clipped =
        params_.td_clip > 0.0 ? std::clamp(error, -params_.td_clip, params_.td_clip) : error;
    network_.add_parameter_gradient(clipped / static_cast<double>(n), gradient_);
  }
  step_.apply(network_.parameters(), gradient_);
  last_td_error_ = td_sum / static_cast<double>(n);
  ++updates_;
  if (target_ && updates_ % static_cast<std::uint64_t>(params_.target_period) == 0) {
    target_->set_parameters(network_.parameters());
    ++target_copies_;
  }
}

void QLearner::save(ByteWriter& out) const {
  out.u64(transitions_);
  out.u64(updates_);
  out.u64(target_copies_);
  out.f64(last_td_error_);
  out.f64s(network_.parameters());
  if (target_) out.f64s(target_->parameters());
  step_.save(out);
  if (replay_) replay_->save(out);
}

void QLearner::load(ByteReader& in) {
  transitions_ = in.u64();
  updates_ = in.u64();
  target_copies_ = in.u64();
  last_td_error_ = in.f64();
  try {
    network_.set_parameters(in.f64s());
    if (target_) target_->set_parameters(in.f64s());
  } catch (const LearnError& e) {
    throw CheckpointError(e.what());
  }
  step_.load(in);
  if (replay_) replay_->load(in);
}

}  // namespace gaitlab
