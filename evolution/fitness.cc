#include "evolution/fitness.h"

#include <algorithm>
#include <stdexcept>

namespace gaitlab {

std::string_view stage_name(Stage stage) {
  return stage == Stage::kStand ? "stand" : "walk";
}

Stage stage_for_generation(const FitnessConfig& config, int generation) {
  return generation < config.stand_generations ? Stage::kStand : Stage::kWalk;
}

StepTermsConfig step_terms_config(const FitnessConfig& config) {
  StepTermsConfig t;
  t.head_height_fraction = config.head_height_fraction;
  t.foot_hysteresis = config.foot_switch_hysteresis;
  t.step_min_advance = config.foot_switch_min_advance;
  t.planted_speed = config.planted_speed;
  return t;
}

FitnessTracker::FitnessTracker(const RobotDescription& robot, const FitnessConfig& config,
                               Stage stage, double control_dt, int episode_steps)
    : config_(config), stage_(stage), control_dt_(control_dt), episode_steps_(episode_steps) {
  if (robot.body_with_role(BodyRole::kHead) < 0) {
    throw std::invalid_argument("robot '" + robot.name +
                                "' has no body with role \"head\"; the fitness needs one");
  }
  if (stage == Stage::kWalk && (robot.body_with_role(BodyRole::kLeftFoot) < 0 ||
                                robot.body_with_role(BodyRole::kRightFoot) < 0)) {
    throw std::invalid_argument("robot '" + robot.name +
                                "' needs bodies with roles \"left_foot\" and \"right_foot\" for "
                                "the walk fitness");
  }
}

void FitnessTracker::begin(const State&, const StepTerms& terms) {
  start_min_x_ = last_min_x_ = terms.min_x;
  steps_ = upright_steps_ = low_steps_ = switches_ = changes_ = airborne_steps_ = 0;
  planted_progress_ = step_length_ = energy_ = 0.0;
  dropped_ = false;
}

bool FitnessTracker::observe(const EpisodeStep& step) {
  ++steps_;
  const StepTerms& t = step.terms;
  if (stage_ == Stage::kStand) {
    if (dropped_) return false;
    if (t.head_low) {
      dropped_ = true;
      return false;
    }
    ++upright_steps_;
    return true;
  }
  if (t.head_low && config_.end_on_fall) {
    low_steps_ += std::max(1, episode_steps_ - steps_ + 1);
    return false;
  }
  if (t.head_low) ++low_steps_;
  last_min_x_ = t.min_x;
  changes_ += t.foot_changed ? 1 : 0;
  switches_ += t.stepped ? 1 : 0;
  airborne_steps_ += t.airborne ? 1 : 0;
  if (t.planted) planted_progress_ += t.com_dx;
  step_length_ += t.step_length;
  energy_ += t.energy;
  return true;
}

double FitnessTracker::fitness() const {
  if (stage_ == Stage::kStand) return upright_steps_ * control_dt_;
  const double progress =
      config_.progress == Progress::kPlanted ? planted_progress_ : last_min_x_ - start_min_x_;
  double f = progress - config_.fall_penalty * low_steps_ + config_.foot_switch_bonus * switches_;
  // The terms that reward walking, added only when set, so that the paper's fitness keeps its
  // bits.
  if (config_.airborne_penalty != 0.0) f -= config_.airborne_penalty * airborne_steps_;
  if (config_.step_length_bonus != 0.0) f += config_.step_length_bonus * step_length_;
  if (config_.energy_cost != 0.0) f -= config_.energy_cost * energy_;
  return f;
}

}  // namespace gaitlab
