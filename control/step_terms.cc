#include "control/step_terms.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "physics/geometry.h"

namespace gaitlab {

Vec2 center_of_mass(const RobotDescription& robot, const State& state) {
  double mass = 0.0;
  Vec2 moment;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const BodyDesc& b = robot.bodies[i];
    if (b.fixed) continue;
    const BodyState& s = state.bodies[i];
    const Vec2 r = rotate(b.mass.center, s.angle);
    mass += b.mass.mass;
    moment.x += b.mass.mass * (s.x + r.x);
    moment.y += b.mass.mass * (s.y + r.y);
  }
  return mass > 0.0 ? Vec2{moment.x / mass, moment.y / mass} : Vec2{};
}

double center_of_mass_x(const RobotDescription& robot, const State& state) {
  return center_of_mass(robot, state).x;
}

const WorldSettings StepTermsTracker::kFlatGround{};

StepTermsTracker::StepTermsTracker(const RobotDescription& robot, const StepTermsConfig& config)
    : robot_(robot), config_(config) {
  head_ = robot.body_with_role(BodyRole::kHead);
  left_ = robot.body_with_role(BodyRole::kLeftFoot);
  right_ = robot.body_with_role(BodyRole::kRightFoot);
}

void StepTermsTracker::measure(const State& state) {
  double m = std::numeric_limits<double>::infinity();
  for (const BodyState& b : state.bodies) m = std::min(m, b.x);
  terms_.min_x = m;
  const Vec2 com = center_of_mass(robot_, state);  // once a control step, both coordinates
  terms_.com_dx = com.x - terms_.com_x;
  terms_.com_x = com.x;
  terms_.head_low = head_ >= 0 && state.bodies[head_].y < head_threshold_;
  terms_.airborne = state.contacts.empty();
  terms_.planted = has_feet() && (foot_planted(state, left_) || foot_planted(state, right_));
  if (config_.clearance) {
    terms_.clearance = clearance(state);
    terms_.com_y = com.y;
  }
}

double StepTermsTracker::clearance(const State& state) const {
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < robot_.bodies.size(); ++i) {
    if (robot_.bodies[i].fixed) continue;
    least = std::min(least, -ground_penetration(robot_.bodies[i], state.bodies[i], *world_));
  }
  return std::isfinite(least) ? least : 0.0;
}

// Whether the foot touches the ground and its lowest contact point stands still (within
// planted_speed): the velocity of the foot's material point there, v + omega x r.
bool StepTermsTracker::foot_planted(const State& state, int foot) const {
  const ContactPoint* lowest = nullptr;
  for (const ContactPoint& c : state.contacts) {
    if (c.body == foot && (lowest == nullptr || c.point.y < lowest->point.y)) lowest = &c;
  }
  if (lowest == nullptr) return false;
  const BodyState& b = state.bodies[foot];
  const double vx = b.vx - b.omega * (lowest->point.y - b.y);
  return std::abs(vx) < config_.planted_speed;
}

const StepTerms& StepTermsTracker::begin(const State& initial) {
  head_threshold_ = head_ >= 0 ? config_.head_height_fraction * initial.bodies[head_].y : 0.0;
  terms_ = StepTerms{};
  terms_.com_x = center_of_mass_x(robot_, initial);
  measure(initial);
  terms_.com_dx = 0.0;
  mark_x_ = 0.0;
  return terms_;
}

const StepTerms& StepTermsTracker::observe(const State& state, double energy) {
  measure(state);
  terms_.energy = energy;
  terms_.foot_changed = false;
  terms_.stepped = false;
  terms_.step_length = 0.0;
  if (!has_feet()) return terms_;
  const double d = state.bodies[left_].x - state.bodies[right_].x;
  const double h = config_.foot_hysteresis;
  const int order = d > h ? 1 : (d < -h ? -1 : terms_.front_foot);
  if (order != terms_.front_foot) {
    const double front_x = state.bodies[order > 0 ? left_ : right_].x;
    if (terms_.front_foot == 0) {
      mark_x_ = front_x;
    } else {
      terms_.foot_changed = true;
      if (front_x >= mark_x_ + config_.step_min_advance) {
        terms_.stepped = true;
        terms_.step_length = front_x - mark_x_;
        mark_x_ = front_x;
      }
    }
    terms_.front_foot = order;
  }
  return terms_;
}

}  // namespace gaitlab
