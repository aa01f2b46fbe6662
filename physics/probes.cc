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
  for (BodyRole role : {BodyRole::kLeftFoot, BodyRole::kRightFoot}) {
    const int body = robot.body_with_role(role);
    if (body >= 0) feet_.push_back(Foot{.body = body});
  }
}

double ArtefactProbes::energy(const State& state) const {
  double e = 0.0;
  for (std::size_t i = 0; i < robot_.bodies.size(); ++i) {
    const BodyDesc& b = robot_.bodies[i];
    if (b.fixed) continue;
    const BodyState& s = state.bodies[i];
    const Vec2 c = center_of_mass(b, s);
    const Vec2 v = center_of_mass_velocity(b, s);
    const double m = b.mass.mass;
    e += 0.5 * m * (v.x * v.x + v.y * v.y) + 0.5 * b.mass.inertia * s.omega * s.omega;
    e -= m * (settings_.gravity.x * c.x + settings_.gravity.y * (c.y - settings_.ground_height));
  }
  return e;
}

void ArtefactProbes::observe_foot(Foot& foot, const State& state) {
  const BodyDesc& desc = robot_.bodies[foot.body];
  const BodyState& s = state.bodies[foot.body];
  const bool touching = state.in_contact(foot.body);
  const bool loaded = state.normal_force(foot.body) > options_.load_fraction * weight_;
  const double x = center_of_mass(desc, s).x;
  if (!first_) {
    if (touching != foot.in_contact) ++foot.events;
    if (loaded && foot.loaded) foot.slip += std::abs(x - foot.last_x);
  }
  if (loaded) {
    foot.max_speed = std::max(foot.max_speed, std::abs(center_of_mass_velocity(desc, s).y));
  }
  if (touching) {
    foot.last_contact_time = state.time;
  } else if (state.time - foot.last_contact_time < options_.stance_break_s) {
    const double gap = lowest_point(desc, s).y - settings_.ground_height;
    foot.max_gap = std::max(foot.max_gap, gap);
  }
  foot.in_contact = touching;
  foot.loaded = loaded;
  foot.last_x = x;
}

void ArtefactProbes::observe(const State& state) {
  for (std::size_t i = 0; i < robot_.bodies.size(); ++i) {
    const BodyState& s = state.bodies[i];
    const double depth = settings_.ground_height - lowest_point(robot_.bodies[i], s).y;
    m_.max_penetration_m = std::max(m_.max_penetration_m, depth);
    m_.out_of_plane_m = std::max(m_.out_of_plane_m, std::abs(s.z));
    m_.out_of_plane_tilt = std::max(m_.out_of_plane_tilt, std::abs(s.tilt));
  }
  for (const JointDesc& j : robot_.joints) {
    const Vec2 d = parent_anchor(j, state) - child_anchor(j, state);
    m_.joint_separation_m = std::max(m_.joint_separation_m, std::hypot(d.x, d.y));
  }
  for (Foot& foot : feet_) observe_foot(foot, state);
  if (options_.passive) last_energy_ = energy(state);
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
  if (options_.passive && std::abs(start_energy_) > 0.0) {
    out.energy_drift = (last_energy_ - start_energy_) / std::abs(start_energy_);
  }
  return out;
}

}  // namespace gaitlab
