#include "physics/engine_rules.h"

#include <cmath>
#include <map>
#include <numbers>
#include <numeric>

namespace gaitlab {

double unwrap_angle(double previous, double wrapped) {
  return previous + std::remainder(wrapped - previous, 2.0 * std::numbers::pi);
}

StopToEngage stop_reached_within_step(double angle, double rate, double dt, double lower,
                                      double upper) {
  const double next = angle + rate * dt;
  if (angle < upper && next > upper && angle >= lower) return StopToEngage::kUpper;
  if (angle > lower && next < lower && angle <= upper) return StopToEngage::kLower;
  return StopToEngage::kNone;
}

bool anchor_gave_way(double force, double max_force) {
  return std::isfinite(max_force) && std::abs(force) >= max_force * (1.0 - 1.0e-9);
}

std::optional<std::vector<Vec2>> inset_polygon(const std::vector<Vec2>& v, double inset,
                                               double min_edge) {
  const std::size_t n = v.size();
  if (n < 3) return std::nullopt;
  double area2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n];
    area2 += a.x * b.y - b.x * a.y;
  }
  if (area2 == 0.0) return std::nullopt;
  const double side = area2 > 0.0 ? 1.0 : -1.0;  // +1: counter-clockwise
  std::vector<Vec2> inward(n);                   // of edge i (v[i] -> v[i+1])
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e = v[(i + 1) % n] - v[i];
    const double len = std::hypot(e.x, e.y);
    if (!(len > 0.0)) return std::nullopt;
    inward[i] = {-side * e.y / len, side * e.x / len};
  }
  std::vector<Vec2> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 n1 = inward[(i + n - 1) % n], n2 = inward[i];
    const double d = 1.0 + n1.x * n2.x + n1.y * n2.y;
    if (!(d > 1e-6)) return std::nullopt;  // a hairpin corner
    out[i] = v[i] + (inset / d) * (n1 + n2);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 e_old = v[(i + 1) % n] - v[i];
    const Vec2 e_new = out[(i + 1) % n] - out[i];
    if (e_old.x * e_new.x + e_old.y * e_new.y <= 0.0) return std::nullopt;
    if (std::hypot(e_new.x, e_new.y) < min_edge) return std::nullopt;
  }
  return out;
}

std::optional<InsetPolygon> largest_valid_inset(const std::vector<Vec2>& vertices, double inset,
                                                double smallest, double min_edge) {
  for (double d = inset; d > smallest; d *= 0.5) {
    if (auto p = inset_polygon(vertices, d, min_edge)) return InsetPolygon{std::move(*p), d};
  }
  if (auto p = inset_polygon(vertices, 0.0, min_edge)) return InsetPolygon{std::move(*p), 0.0};
  return std::nullopt;
}

std::string mass_problem(const BodyDesc& body) {
  if (body.fixed || (body.mass.mass > 0.0 && body.mass.inertia > 0.0 &&
                     std::isfinite(body.mass.mass) && std::isfinite(body.mass.inertia))) {
    return "";
  }
  return "body '" + body.name + "' needs a positive, finite mass and moment of inertia";
}

ContactMix ground_contact(const BodyDesc& body, const WorldSettings& settings) {
  return {mix_friction(body.friction, settings.ground_friction),
          mix_restitution(body.restitution, settings.ground_restitution)};
}

ContactMix body_contact(const BodyDesc& a, const BodyDesc& b) {
  return {mix_friction(a.friction, b.friction), mix_restitution(a.restitution, b.restitution)};
}

namespace {

// The articulation of each body: the lowest body index it is joined to through joints.
std::vector<int> articulations(const RobotDescription& robot) {
  std::vector<int> root(robot.bodies.size());
  std::iota(root.begin(), root.end(), 0);
  const auto find = [&](int b) {
    while (root[static_cast<std::size_t>(b)] != b) b = root[static_cast<std::size_t>(b)];
    return b;
  };
  for (const JointDesc& j : robot.joints) {
    if (j.parent == kGround) continue;
    const int a = find(j.parent), c = find(j.child);
    root[static_cast<std::size_t>(std::max(a, c))] = std::min(a, c);
  }
  for (std::size_t b = 0; b < root.size(); ++b) root[b] = find(static_cast<int>(b));
  return root;
}

}  // namespace

BodyCollisions::BodyCollisions(const RobotDescription& robot)
    : bodies_(robot.bodies.size()), groups_(robot.bodies.size(), -1) {
  const std::vector<int> articulation = articulations(robot);
  std::vector<int> default_group(bodies_, -1);  // per articulation root
  for (std::size_t b = 0; b < bodies_; ++b) {
    if (!robot.bodies[b].collision_group.empty()) continue;
    int& g = default_group[static_cast<std::size_t>(articulation[b])];
    if (g < 0) g = group_count_++;
    groups_[b] = g;
  }
  std::map<std::string, int, std::less<>> named;
  for (std::size_t b = 0; b < bodies_; ++b) {
    const std::string& name = robot.bodies[b].collision_group;
    if (name.empty()) continue;
    const auto [it, added] = named.try_emplace(name, group_count_);
    if (added) ++group_count_;
    groups_[b] = it->second;
  }
  collide_.assign(bodies_ * bodies_, 0);
  for (std::size_t a = 0; a < bodies_; ++a) {
    for (std::size_t b = a + 1; b < bodies_; ++b) {
      if (groups_[a] == groups_[b]) continue;
      if (robot.bodies[a].fixed && robot.bodies[b].fixed) continue;
      collide_[a * bodies_ + b] = collide_[b * bodies_ + a] = 1;
    }
  }
  for (const JointDesc& j : robot.joints) {  // joined directly
    if (j.parent == kGround) continue;
    const auto p = static_cast<std::size_t>(j.parent), c = static_cast<std::size_t>(j.child);
    collide_[p * bodies_ + c] = collide_[c * bodies_ + p] = 0;
  }
  mix_.assign(bodies_ * bodies_, ContactMix{});
  for (std::size_t a = 0; a < bodies_; ++a) {
    for (std::size_t b = a + 1; b < bodies_; ++b) {
      if (collide_[a * bodies_ + b] == 0) continue;
      pairs_.emplace_back(static_cast<int>(a), static_cast<int>(b));
      mix_[a * bodies_ + b] = mix_[b * bodies_ + a] =
          body_contact(robot.bodies[a], robot.bodies[b]);
    }
  }
}

Vec2 prismatic_world_axis(const JointDesc& joint, const PlanarFrame& parent) {
  return rotate(joint.axis, parent.angle);
}

JointState prismatic_state(const JointDesc& joint, const PlanarFrame& parent, Vec2 parent_anchor,
                           const PlanarFrame& child, Vec2 child_anchor) {
  const Vec2 axis = prismatic_world_axis(joint, parent);
  const Vec2 rp = rotate(parent_anchor, parent.angle);
  const Vec2 rc = rotate(child_anchor, child.angle);
  const Vec2 d = (child.position + rc) - (parent.position + rp);
  const auto cross = [](double w, Vec2 r) { return Vec2{-w * r.y, w * r.x}; };
  const Vec2 dv =
      (child.velocity + cross(child.omega, rc)) - (parent.velocity + cross(parent.omega, rp));
  const Vec2 axis_rate = cross(parent.omega, axis);
  JointState out;
  out.angle = axis.x * d.x + axis.y * d.y;
  out.rate = axis_rate.x * d.x + axis_rate.y * d.y + axis.x * dv.x + axis.y * dv.y;
  return out;
}

}  // namespace gaitlab
