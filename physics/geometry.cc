#include "physics/geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace gaitlab {

namespace {
Vec2 position(const BodyState& s) {
  return {s.x, s.y};
}

// Lowest of a set of local points, averaging points within 1e-9 m of the minimum so that a
// level side reports its middle, not whichever corner comes first.
template <typename Points>
Vec2 lowest_of(const Points& local, const BodyState& pose) {
  double min_y = std::numeric_limits<double>::infinity();
  for (Vec2 p : local) min_y = std::min(min_y, to_world(p, position(pose), pose.angle).y);
  Vec2 sum;
  int n = 0;
  for (Vec2 p : local) {
    const Vec2 w = to_world(p, position(pose), pose.angle);
    if (w.y <= min_y + 1e-9) {
      sum = sum + w;
      ++n;
    }
  }
  return (1.0 / n) * sum;
}
}  // namespace

Vec2 lowest_point(const BodyDesc& body, const BodyState& pose) {
  const Shape& s = body.shape;
  switch (s.kind) {
    case ShapeKind::kBox: {
      const Vec2 h = s.half_extents;
      const Vec2 corners[] = {{-h.x, -h.y}, {h.x, -h.y}, {h.x, h.y}, {-h.x, h.y}};
      return lowest_of(corners, pose);
    }
    case ShapeKind::kPolygon:
      return lowest_of(s.vertices, pose);
    case ShapeKind::kCircle:
      return Vec2{pose.x, pose.y - s.radius};
    case ShapeKind::kCapsule: {
      const Vec2 ends[] = {{-s.half_length, 0.0}, {s.half_length, 0.0}};
      const Vec2 centre = lowest_of(ends, pose);
      return Vec2{centre.x, centre.y - s.radius};
    }
  }
  return position(pose);
}

double ground_penetration(const BodyDesc& body, const BodyState& pose,
                          const WorldSettings& settings) {
  if (settings.terrain.flat()) return settings.ground_height - lowest_point(body, pose).y;
  const Vec2 origin = position(pose);
  double depth = -std::numeric_limits<double>::infinity();
  const auto vertex = [&](Vec2 local) {
    const Vec2 w = to_world(local, origin, pose.angle);
    depth = std::max(depth, settings.ground_at(w.x) - w.y);
  };
  const Terrain& t = settings.terrain;
  const auto circle = [&](Vec2 local, double radius) {
    const Vec2 c = to_world(local, origin, pose.angle);
    // The distance from c to the ground's polyline: its segments within radius of c.x, and the
    // flat ground on either side of the profile.
    const auto segment = [&](Vec2 a, Vec2 b) {
      const Vec2 ab = b - a, ac = c - a;
      const double len2 = ab.x * ab.x + ab.y * ab.y;
      const double u = len2 > 0.0 ? std::clamp((ac.x * ab.x + ac.y * ab.y) / len2, 0.0, 1.0) : 0.0;
      const Vec2 d = ac - u * ab;
      return std::hypot(d.x, d.y);
    };
    const double base = settings.ground_height;
    double dist = std::numeric_limits<double>::infinity();
    if (c.x - radius < t.x0())
      dist = std::min(dist, segment({c.x - radius - 1.0, base}, {t.x0(), base}));
    if (c.x + radius > t.x_end())
      dist = std::min(dist, segment({t.x_end(), base}, {c.x + radius + 1.0, base}));
    const double lo = std::max(0.0, std::floor((c.x - radius - t.x0()) / t.dx()));
    const double hi =
        std::min(static_cast<double>(t.size() - 1), std::ceil((c.x + radius - t.x0()) / t.dx()));
    for (double i = lo; i < hi; i += 1.0) {
      const auto k = static_cast<std::size_t>(i);
      dist = std::min(dist, segment({t.x_at(k), base + t.heights()[k]},
                                    {t.x_at(k + 1), base + t.heights()[k + 1]}));
    }
    const bool below = c.y < settings.ground_at(c.x);
    depth = std::max(depth, below ? radius + dist : radius - dist);
  };
  // A terrain sample inside a convex polygon (a peak poking into its face): as deep as its
  // distance to the polygon's outline. No allocation: at most kMaxCorners corners are checked.
  constexpr std::size_t kMaxCorners = 16;
  const auto samples_inside = [&](const Vec2* local, std::size_t n) {
    if (n < 3 || n > kMaxCorners) return;
    std::array<Vec2, kMaxCorners> w{};
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, area2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      w[i] = to_world(local[i], origin, pose.angle);
      lo = std::min(lo, w[i].x);
      hi = std::max(hi, w[i].x);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 a = w[i], b = w[(i + 1) % n];
      area2 += a.x * b.y - a.y * b.x;
    }
    const double sign = area2 >= 0.0 ? 1.0 : -1.0;
    const double first = std::max(0.0, std::ceil((lo - t.x0()) / t.dx()));
    const double last =
        std::min(static_cast<double>(t.size() - 1), std::floor((hi - t.x0()) / t.dx()));
    for (double i = first; i <= last; i += 1.0) {
      const auto k = static_cast<std::size_t>(i);
      const Vec2 q{t.x_at(k), settings.ground_height + t.heights()[k]};
      double inside = std::numeric_limits<double>::infinity();  // distance to the nearest edge
      for (std::size_t e = 0; e < n && inside > 0.0; ++e) {
        const Vec2 a = w[e], b = w[(e + 1) % n];
        const Vec2 ab = b - a;
        const double len = std::hypot(ab.x, ab.y);
        if (!(len > 0.0)) continue;
        // Signed distance of q inside edge ab (positive inside for the polygon's winding).
        inside = std::min(inside, sign * (ab.x * (q.y - a.y) - ab.y * (q.x - a.x)) / len);
      }
      if (inside > 0.0 && std::isfinite(inside)) depth = std::max(depth, inside);
    }
  };
  const Shape& s = body.shape;
  switch (s.kind) {
    case ShapeKind::kBox: {
      const Vec2 h = s.half_extents;
      const Vec2 corners[] = {{-h.x, -h.y}, {h.x, -h.y}, {h.x, h.y}, {-h.x, h.y}};
      for (Vec2 p : corners) vertex(p);
      samples_inside(corners, 4);
      break;
    }
    case ShapeKind::kPolygon:
      for (Vec2 p : s.vertices) vertex(p);
      samples_inside(s.vertices.data(), s.vertices.size());
      break;
    case ShapeKind::kCircle:
      circle({0.0, 0.0}, s.radius);
      break;
    case ShapeKind::kCapsule:
      circle({-s.half_length, 0.0}, s.radius);
      circle({s.half_length, 0.0}, s.radius);
      break;
  }
  return depth;
}

Vec2 center_of_mass(const BodyDesc& body, const BodyState& pose) {
  return to_world(body.mass.center, position(pose), pose.angle);
}

Vec2 center_of_mass_velocity(const BodyDesc& body, const BodyState& pose) {
  const Vec2 r = rotate(body.mass.center, pose.angle);
  return Vec2{pose.vx - pose.omega * r.y, pose.vy + pose.omega * r.x};
}

Vec2 parent_anchor(const JointDesc& joint, const State& state) {
  if (joint.parent == kGround) return joint.local_anchor_parent;
  const BodyState& p = state.bodies[joint.parent];
  return to_world(joint.local_anchor_parent, position(p), p.angle);
}

Vec2 child_anchor(const JointDesc& joint, const State& state) {
  const BodyState& c = state.bodies[joint.child];
  return to_world(joint.local_anchor_child, position(c), c.angle);
}

double mechanical_energy(const RobotDescription& robot, const WorldSettings& settings,
                         const State& state) {
  double e = 0.0;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const BodyDesc& b = robot.bodies[i];
    if (b.fixed) continue;
    const BodyState& s = state.bodies[i];
    const Vec2 c = center_of_mass(b, s);
    const Vec2 v = center_of_mass_velocity(b, s);
    const double m = b.mass.mass;
    e += 0.5 * m * (v.x * v.x + v.y * v.y) + 0.5 * b.mass.inertia * s.omega * s.omega;
    e -= m * (settings.gravity.x * c.x + settings.gravity.y * (c.y - settings.ground_height));
  }
  // The passive prismatic springs are part of the scene: their energy is the scene's.
  for (std::size_t j = 0; j < robot.joints.size() && j < state.joints.size(); ++j) {
    const JointDesc& d = robot.joints[j];
    if (d.driven()) continue;
    const double stretch = state.joints[j].angle - d.rest;
    e += 0.5 * d.stiffness * stretch * stretch;
  }
  return e;
}

}  // namespace gaitlab
