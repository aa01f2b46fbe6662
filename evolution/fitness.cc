#include "evolution/fitness.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace gaitlab {

std::string_view stage_name(Stage stage) {
  switch (stage) {
    case Stage::kStand:
      return "stand";
    case Stage::kWalk:
      return "walk";
    case Stage::kJump:
      return "jump";
  }
  return "?";
}

Stage objective_stage(const FitnessConfig& config) {
  return config.objective == Objective::kJump ? Stage::kJump : Stage::kWalk;
}

Stage stage_for_generation(const FitnessConfig& config, int generation) {
  return generation < config.stand_generations ? Stage::kStand : objective_stage(config);
}

bool needs_head(const FitnessConfig& config, Stage stage) {
  return stage != Stage::kWalk || config.fall_penalty > 0.0 || config.end_on_fall;
}

bool needs_feet(const FitnessConfig& config) {
  return config.foot_switch_bonus > 0.0 || config.step_length_bonus > 0.0 ||
         config.progress == Progress::kPlanted || config.slip_cost > 0.0;
}

StepTermsConfig step_terms_config(const FitnessConfig& config) {
  StepTermsConfig t;
  t.head_height_fraction = config.head_height_fraction;
  t.foot_hysteresis = config.foot_switch_hysteresis;
  t.step_min_advance = config.foot_switch_min_advance;
  t.planted_speed = config.planted_speed;
  t.clearance = config.objective == Objective::kJump;
  return t;
}

FitnessTracker::FitnessTracker(const RobotDescription& robot, const FitnessConfig& config,
                               Stage stage, double control_dt, int episode_steps)
    : config_(config), stage_(stage), control_dt_(control_dt), episode_steps_(episode_steps) {
  if (robot.body_with_role(BodyRole::kHead) < 0 && needs_head(config, stage)) {
    throw std::invalid_argument("robot '" + robot.name +
                                "' has no body with role \"head\"; the fitness needs one");
  }
  if (stage == Stage::kWalk && needs_feet(config) &&
      (robot.body_with_role(BodyRole::kLeftFoot) < 0 ||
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
  start_com_y_ = terms.com_y;
  apex_ = std::max(0.0, jump_height(terms));
  steps_since_apex_ = low_since_apex_ = 0;
}

double FitnessTracker::jump_height(const StepTerms& t) const {
  return config_.jump_height == JumpHeight::kClearance ? t.clearance : t.com_y - start_com_y_;
}

void FitnessTracker::observe_jump(const StepTerms& t) {
  if (const double h = jump_height(t); h > apex_) {
    apex_ = h;
    steps_since_apex_ = low_since_apex_ = 0;
    return;
  }
  ++steps_since_apex_;
  if (t.head_low) ++low_since_apex_;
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
  if (stage_ == Stage::kJump) {
    observe_jump(t);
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
  if (stage_ == Stage::kJump) {
    const int landing = static_cast<int>(std::lround(config_.landing_seconds / control_dt_));
    const int unseen = std::max(0, landing - steps_since_apex_);
    return apex_ - config_.fall_penalty * (low_since_apex_ + unseen);
  }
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
