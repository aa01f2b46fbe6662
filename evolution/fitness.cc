#include "evolution/fitness.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace gaitlab {

std::string_view stage_name(Stage stage) {
  return stage == Stage::kStand ? "stand" : "walk";
}

Stage stage_for_generation(const FitnessConfig& config, int generation) {
  return generation < config.stand_generations ? Stage::kStand : Stage::kWalk;
}

FitnessTracker::FitnessTracker(const RobotDescription& robot, const FitnessConfig& config,
                               Stage stage, double control_dt)
    : config_(config), stage_(stage), control_dt_(control_dt) {
  head_ = robot.body_with_role(BodyRole::kHead);
  left_foot_ = robot.body_with_role(BodyRole::kLeftFoot);
  right_foot_ = robot.body_with_role(BodyRole::kRightFoot);
  if (head_ < 0) {
    throw std::invalid_argument("robot '" + robot.name +
                                "' has no body with role \"head\"; the fitness needs one");
  }
  if (stage == Stage::kWalk && (left_foot_ < 0 || right_foot_ < 0)) {
    throw std::invalid_argument("robot '" + robot.name +
                                "' needs bodies with roles \"left_foot\" and \"right_foot\" for "
                                "the walk fitness");
  }
}

double FitnessTracker::min_x(const State& state) {
  double m = std::numeric_limits<double>::infinity();
  for (const BodyState& b : state.bodies) m = std::min(m, b.x);
  return m;
}

void FitnessTracker::begin(const State& initial) {
  head_threshold_ = config_.head_height_fraction * initial.bodies.at(head_).y;
  start_min_x_ = last_min_x_ = min_x(initial);
  steps_ = upright_steps_ = low_steps_ = switches_ = changes_ = 0;
  mark_x_ = 0.0;
  dropped_ = false;
  foot_order_ = 0;
}

bool FitnessTracker::observe(const State& state) {
  ++steps_;
  const bool low = state.bodies[head_].y < head_threshold_;
  if (stage_ == Stage::kStand) {
    if (dropped_) return false;
    if (low) {
      dropped_ = true;
      return false;
    }
    ++upright_steps_;
    return true;
  }
  if (low) ++low_steps_;
  last_min_x_ = min_x(state);
  const double d = state.bodies[left_foot_].x - state.bodies[right_foot_].x;
  const double h = config_.foot_switch_hysteresis;
  const int order = d > h ? 1 : (d < -h ? -1 : foot_order_);
  if (order != foot_order_) {
    const double front_x = state.bodies[order > 0 ? left_foot_ : right_foot_].x;
    if (foot_order_ == 0) {
      mark_x_ = front_x;
    } else {
      ++changes_;
      if (front_x >= mark_x_ + config_.foot_switch_min_advance) {
        ++switches_;
        mark_x_ = front_x;
      }
    }
    foot_order_ = order;
  }
  return true;
}

double FitnessTracker::fitness() const {
  if (stage_ == Stage::kStand) return upright_steps_ * control_dt_;
  return (last_min_x_ - start_min_x_) - config_.fall_penalty * low_steps_ +
         config_.foot_switch_bonus * switches_;
}

}  // namespace gaitlab
