// The network Q-learner of the seed paper, with the two fixes of Mnih et al. (2015) as options.
//
// The paper's version (replay = false, target_network = false): after every control step, the
// value of the transition's next state, the maximum of Q over the actions found by gradient
// ascent (control/action_ascent.h), times gamma, plus the reward, is the target Q(s, a) is
// moved towards ("the value plus the reward is backpropagated to the previous state with some
// decay"); one gradient step on that transition alone.
//
// Experience replay (replay = true): the transitions go into a ring of the last
// replay_capacity (learning/replay_buffer.h); once it holds replay_start, every update is one
// gradient step on a batch of batch_size drawn uniformly from it.
//
// A target network (target_network = true): the targets are computed with a copy of the network
// made every target_period updates (the first copy when the learner is made), so that the
// target does not move with every step it is chased by.
//
// The update is made every train_every control steps; its loss is the Huber loss of the TD
// error with threshold td_clip (Mnih et al.'s clipping of the error to [-1, 1]; td_clip = 0: the
// squared error). Exploration: with probability exploration_epsilon a uniformly random action,
// else N(0, exploration_sigma) on each component of the greedy action, clamped to [0, 1].
//
// Every random draw (the ascent's restarts, the exploration noise, the replay's batches) comes
// from the generator the caller passes, so a learner fed the same transitions with generators
// seeded alike ends with the same bits. save/load keep everything else (both networks, the
// optimizer's moments, the replay buffer, the counters) bit-exactly.
#pragma once

#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "control/action_ascent.h"
#include "control/q_network.h"
#include "control/q_policy.h"
#include "util/gradient_step.h"
#include "learning/replay_buffer.h"
#include "learning/value_learner.h"
#include "util/bytes.h"

namespace gaitlab {

// The learning's parameters; the network's shape and the greedy ascent are the policy's
// (control/q_policy.h, QPolicySpec).
struct QLearnerParams {
  double gamma = 0.99;  // discount per control step
  GradientStepParams step;
  double td_clip = 1.0;  // Huber threshold of the TD error; 0 = the squared error
  bool replay = true;
  int replay_capacity = 100'000;  // transitions kept
  int replay_start = 1'000;       // transitions stored before the first update
  int batch_size = 32;            // transitions per update
  int train_every = 1;            // control steps per update
  bool target_network = true;
  int target_period = 1'000;  // updates between copies of the network into the target
  double exploration_sigma = 0.1;
  double exploration_epsilon = 0.0;  // the share of uniformly random actions (add_exploration)
};

class QLearner final : public ValueLearner {
 public:
  // A network of `policy`'s hidden layers and activation on state_size + action_size inputs,
  // maximised by `policy`'s ascent (its features, action and ascent_seed are not the learner's
  // business). Throws LearnError on unusable parameters or sizes. `init_seed` seeds the
  // network's initial weights.
  QLearner(const QPolicySpec& policy, const QLearnerParams& params, int state_size, int action_size,
           std::uint64_t init_seed);

  const QLearnerParams& params() const { return params_; }
  int state_size() const override { return state_size_; }
  int action_size() const override { return action_size_; }

  double act(std::span<const double> state, std::span<double> action, bool explore,
             std::mt19937_64& rng) override;
  // Updates when one is due. No allocation.
  bool learn(const Transition& transition, std::mt19937_64& rng) override;

  const QNetwork& network() const { return network_; }
  // Over the last update's batch.
  double last_td_error() const override { return last_td_error_; }
  std::uint64_t transitions() const { return transitions_; }
  std::uint64_t updates() const override { return updates_; }
  std::uint64_t target_copies() const { return target_copies_; }

  // Kind "qnet", the policy's spec the learner was made with.
  ControllerFile policy_file(const RobotDescription& robot) const override;

  void save(ByteWriter& out) const override;
  void load(ByteReader& in) override;

 private:
  void update(std::span<const int> batch, const Transition* single, std::mt19937_64& rng);
  // r + gamma max_a' Q_target(s', a'), or r when terminal.
  double target(const Transition& t, std::mt19937_64& rng);

  QPolicySpec policy_;
  QLearnerParams params_;
  int state_size_, action_size_;
  QNetwork network_;
  std::optional<QNetwork> target_;
  GradientStep step_;
  std::optional<ReplayBuffer> replay_;
  ActionAscent ascent_;
  std::vector<double> gradient_;
  std::vector<double> next_action_;
  std::vector<double> noise_;
  std::vector<int> batch_;
  std::uint64_t transitions_ = 0;
  std::uint64_t updates_ = 0;
  std::uint64_t target_copies_ = 0;
  double last_td_error_ = 0.0;
};

}  // namespace gaitlab
