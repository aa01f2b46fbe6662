#include "learning/q_agent.h"

#include <cmath>
#include <string>

#include "learning/error.h"

namespace gaitlab {

RewardTracker::RewardTracker(const RobotDescription& robot, const RewardSpec& reward,
                             double control_dt)
    : reward_(reward),
      control_dt_(control_dt),
      has_head_(robot.body_with_role(BodyRole::kHead) >= 0) {}

void RewardTracker::begin(const State& /*initial*/, const StepTerms& terms) {
  start_min_x_ = last_min_x_ = terms.min_x;
  last_reward_ = 0.0;
  terminal_ = false;
  result_ = {};
}

bool RewardTracker::observe(const EpisodeStep& step) {
  const StepTerms& terms = step.terms;
  const bool fell = has_head_ && terms.head_low;
  last_reward_ = terms.min_x - last_min_x_ - (fell ? reward_.fall_penalty : 0.0);
  last_min_x_ = terms.min_x;
  terminal_ = fell && reward_.end_on_fall;
  result_.reward += last_reward_;
  result_.distance = terms.min_x - start_min_x_;
  result_.steps = step.index + 1;
  if (!result_.fell && !fell) result_.upright_s = result_.steps * control_dt_;
  result_.fell = result_.fell || fell;
  return !terminal_;
}

QAgent::QAgent(const RobotDescription& robot, FeatureSet features, const ActionSpec& action,
               ValueLearner& learner, const RewardSpec& reward, double control_dt)
    : features_(robot, features),
      learner_(learner),
      action_(action),
      tracker_(robot, reward, control_dt),
      joints_(robot.joints),
      state_(static_cast<std::size_t>(features_.size()), 0.0),
      next_state_(static_cast<std::size_t>(features_.size()), 0.0),
      actions_(robot.driven_joints().size(), 0.0),
      outputs_(2 * robot.driven_joints().size(), 0.0) {
  if (learner.state_size() != features_.size() ||
      learner.action_size() != static_cast<int>(robot.driven_joints().size())) {
    throw LearnError("a Q-learner for " + std::to_string(learner.state_size()) + " features and " +
                     std::to_string(learner.action_size()) + " actions on robot '" + robot.name +
                     "', which has " + std::to_string(features_.size()) + " and " +
                     std::to_string(robot.driven_joints().size()));
  }
}

void QAgent::act(const State& seen, std::span<SpringCommand> springs,
                 std::span<const double> feature_noise) {
  features_.compute(seen, state_);
  for (std::size_t i = 0; i < feature_noise.size(); ++i) state_[i] += feature_noise[i];
  learner_.act(state_, actions_, true, rng_);
  actions_to_springs(actions_, action_, joints_, outputs_, springs);
}

void QAgent::begin(const State& initial, const StepTerms& terms) {
  tracker_.begin(initial, terms);
  td_sum_ = 0.0;
  result_ = {};
}

bool QAgent::observe(const EpisodeStep& step) {
  const bool going_on = tracker_.observe(step);
  const int updates = result_.updates;
  result_ = tracker_.result();
  result_.updates = updates;
  result_.td_error = updates > 0 ? td_sum_ / updates : 0.0;
  // The next state without the episode's noise (the transition's state is as the policy saw it,
  // noise and all; without noise the two agree with what the next act() computes).
  features_.compute(step.state, next_state_);
  // A state the physics made non-finite would poison the network for good: not learnt from,
  // and the episode ends (the loop reports the blow-up itself when it sees it).
  bool finite = std::isfinite(tracker_.last_reward());
  for (double v : next_state_) finite = finite && std::isfinite(v);
  if (!finite) return false;
  if (learner_.learn({state_, actions_, tracker_.last_reward(), next_state_, tracker_.terminal()},
                     rng_)) {
    count_update();
  }
  return going_on;
}

void QAgent::finish_episode() {
  if (learner_.end_episode(rng_)) count_update();
}

void QAgent::count_update() {
  ++result_.updates;
  td_sum_ += learner_.last_td_error();
  result_.td_error = td_sum_ / result_.updates;
}

}  // namespace gaitlab
