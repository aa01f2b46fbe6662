// A Q-learner's agent on the one episode loop (control/episode.h): it acts as the
// loop's Policy, with the learner's greedy action plus its exploration noise, and learns as an
// EpisodeObserver of the same loop, handing the learner each control step's transition. It
// writes no loop of its own.
//
// The reward of a control step (RewardSpec) is the seed paper's: the change in the least x of
// any body ("the change in the minimum x-value attained by any portion of the robot"), minus
// fall_penalty at each step with the robot fallen. Fallen is the head below its fraction of the
// start height (control/step_terms.h's head_low; a robot without a head never falls); with
// end_on_fall the first such step ends the episode, a terminal state. The end of the episode's
// time is not terminal: the robot would have gone on.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "control/episode.h"
#include "control/features.h"
#include "control/q_policy.h"
#include "learning/value_learner.h"
#include "robots/description.h"

namespace gaitlab {

struct RewardSpec {
  double fall_penalty = 1.0;  // subtracted at each step with the head low
  bool end_on_fall = true;    // a fall ends the episode (a terminal state)
};

// What one episode came to.
struct EpisodeReturn {
  double reward = 0.0;     // the sum of the rewards (undiscounted)
  double distance = 0.0;   // m: the least x at the end minus at the start
  double upright_s = 0.0;  // s until the first fall (the whole episode without one)
  double td_error = 0.0;   // the agent's: mean |TD error| of the episode's updates (0: none)
  int steps = 0;           // control steps
  int updates = 0;         // the agent's: updates made
  bool fell = false;
};

// The paper's reward of each control step and what the episode comes to, as an observer of the
// episode loop: the agent's, and on its own the greedy policy's evaluation (learning/run.h).
// Its observe() ends the episode at a fall when end_on_fall.
class RewardTracker final : public EpisodeObserver {
 public:
  RewardTracker(const RobotDescription& robot, const RewardSpec& reward, double control_dt);

  void begin(const State& initial, const StepTerms& terms) override;
  bool observe(const EpisodeStep& step) override;

  double last_reward() const { return last_reward_; }
  // The last step was a fall that ends the episode (a terminal state).
  bool terminal() const { return terminal_; }
  const EpisodeReturn& result() const { return result_; }

 private:
  RewardSpec reward_;
  double control_dt_;
  bool has_head_;
  double start_min_x_ = 0.0, last_min_x_ = 0.0, last_reward_ = 0.0;
  bool terminal_ = false;
  EpisodeReturn result_;
};

class QAgent final : public Policy, public EpisodeObserver {
 public:
  // `learner` must outlive the agent and have the robot's feature (of `features`) and joint
  // counts (else LearnError); `action` is what its actions drive.
  QAgent(const RobotDescription& robot, FeatureSet features, const ActionSpec& action,
         ValueLearner& learner, const RewardSpec& reward, double control_dt);

  // Seeds the episode's draws (the greedy search, the exploration, the replay's batches); call
  // before each Episode::run.
  void start_episode(std::uint64_t seed) { rng_.seed(seed); }
  // Tells the learner the episode has ended (after each Episode::run), with the episode's
  // generator; an update it makes then counts in result().updates.
  void finish_episode();
  const EpisodeReturn& result() const { return result_; }

  int feature_count() const override { return features_.size(); }
  void set_ground(const WorldSettings& settings) override { features_.set_ground(settings); }
  void act(const State& seen, std::span<SpringCommand> springs,
           std::span<const double> feature_noise) override;

  void begin(const State& initial, const StepTerms& terms) override;
  bool observe(const EpisodeStep& step) override;

 private:
  void count_update();

  FeatureExtractor features_;
  ValueLearner& learner_;
  ActionSpec action_;
  RewardTracker tracker_;
  std::mt19937_64 rng_;
  std::vector<JointDesc> joints_;
  std::vector<double> state_, next_state_, actions_, outputs_;
  double td_sum_ = 0.0;
  EpisodeReturn result_;
};

}  // namespace gaitlab
