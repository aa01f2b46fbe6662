#include "physics/probes.h"

#include <algorithm>
#include <cmath>

#include "physics/geometry.h"

namespace gaitlab {

ArtefactProbes::ArtefactProbes(const RobotDescription& robot, const WorldSettings& settings,
                               ProbeOptions options)
    : robot_(robot), settings_(settings), options_(options) {
  const double g = std::hypot(settings.gravity.x, settings.gravity.y);
  weight_ = robot.total_mass() * g;
  for (const int body : foot_bodies(robot)) {
    feet_.push_back(Foot{LoadedFootPoint(body, weight_, options_.load_fraction)});
  }
}

std::vector<int> foot_bodies(const RobotDescription& robot) {
  std::vector<int> out;
  for (BodyRole role : {BodyRole::kLeftFoot, BodyRole::kRightFoot}) {
    const int body = robot.body_with_role(role);
    if (body >= 0) out.push_back(body);
  }
  return out;
}

double ArtefactProbes::energy(const State& state) const {
  return mechanical_energy(robot_, settings_, state);
}

namespace {
// The centroid of one body's contact points; false when it touches nothing.
bool contact_centroid(const State& state, int body, Vec2& out) {
  Vec2 sum;
  int n = 0;
  for (const ContactPoint& c : state.contacts) {
    if (c.body != body) continue;
    sum = sum + c.point;
    ++n;
  }
  if (n == 0) return false;
  out = (1.0 / n) * sum;
  return true;
}
}  // namespace

LoadedFootPoint::Step LoadedFootPoint::observe(const State& state) {
  const BodyState& s = state.bodies[static_cast<std::size_t>(body_)];
  const Vec2 origin{s.x, s.y};
  Step step;
  Vec2 centroid;
  step.touching = contact_centroid(state, body_, centroid);
  const double force = step.touching ? state.normal_force(body_) : 0.0;
  step.load = force / weight_;
  step.loaded = step.touching && force > load_fraction_ * weight_;
  if (step.loaded && loaded_) step.moved = to_world(point_local_, origin, s.angle) - point_world_;
  if (step.loaded) {
    point_local_ = to_local(centroid, origin, s.angle);
    point_world_ = centroid;
  }
  loaded_ = step.loaded;
  return step;
}

void ArtefactProbes::observe_foot(Foot& foot, const State& state) {
  const int body = foot.point.body();
  const BodyDesc& desc = robot_.bodies[static_cast<std::size_t>(body)];
  const BodyState& s = state.bodies[static_cast<std::size_t>(body)];
  const LoadedFootPoint::Step step = foot.point.observe(state);
  if (!first_) {
    if (step.touching != foot.in_contact) ++foot.events;
    const double dt = state.time - last_time_;
    if (step.moved && dt > 0.0) {
      foot.slip += std::abs(step.moved->x);
      foot.max_speed = std::max(foot.max_speed, std::abs(step.moved->y) / dt);
    }
  }
  if (step.touching) {
    foot.last_contact_time = state.time;
  } else if (state.time - foot.last_contact_time < options_.stance_break_s) {
    const Vec2 low = lowest_point(desc, s);
    const double gap = low.y - settings_.ground_at(low.x);
    foot.max_gap = std::max(foot.max_gap, gap);
  }
  foot.in_contact = step.touching;
}

void ArtefactProbes::observe(const State& state) {
  for (std::size_t i = 0; i < robot_.bodies.size(); ++i) {
    const BodyState& s = state.bodies[i];
    const double depth = ground_penetration(robot_.bodies[i], s, settings_);
    m_.max_penetration_m = std::max(m_.max_penetration_m, depth);
    m_.out_of_plane_m = std::max(m_.out_of_plane_m, std::abs(s.z));
    m_.out_of_plane_tilt = std::max(m_.out_of_plane_tilt, std::abs(s.tilt));
  }
  for (const JointDesc& j : robot_.joints) {
    Vec2 d = parent_anchor(j, state) - child_anchor(j, state);
    if (j.prismatic()) {
      // A slide's anchors part along its axis by design: only the distance across it counts.
      const double parent_angle = j.parent == kGround ? 0.0 : state.bodies[j.parent].angle;
      const Vec2 axis = rotate(j.axis, parent_angle);
      const double along = axis.x * d.x + axis.y * d.y;
      d = d - along * axis;
    }
    m_.joint_separation_m = std::max(m_.joint_separation_m, std::hypot(d.x, d.y));
  }
  for (Foot& foot : feet_) observe_foot(foot, state);
  if (options_.rest_energy) last_energy_ = energy(state);
  if (first_) {
    start_time_ = state.time;
    start_energy_ = last_energy_;
    first_ = false;
  }
  last_time_ = state.time;
}

ArtefactMetrics ArtefactProbes::metrics() const {
  ArtefactMetrics out = m_;
  if (!feet_.empty()) {
    double bounce = 0.0, slip = 0.0, gap = 0.0;
    int events = 0;
    for (const Foot& f : feet_) {
      bounce = std::max(bounce, f.max_speed);
      slip += f.slip;
      gap = std::max(gap, f.max_gap);
      events += f.events;
    }
    const double duration = last_time_ - start_time_;
    out.foot_bounce_mps = bounce;
    out.foot_slip_m = slip;
    out.max_stance_gap_m = gap;
    out.contact_events_per_s = duration > 0.0 ? events / duration : 0.0;
  }
  if (options_.rest_energy && start_energy_ > *options_.rest_energy) {
    out.energy_drift = (last_energy_ - start_energy_) / (start_energy_ - *options_.rest_energy);
  }
  return out;
}

}  // namespace gaitlab
