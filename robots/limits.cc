#include "robots/limits.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "util/format.h"

namespace gaitlab {
namespace {

std::string fmt(double v) {
  return format_double(v);
}
std::string fmt(Vec2 v) {
  // Appended piece by piece: `"[" + fmt(v.x) + ...` trips GCC 12's false -Wrestrict.
  std::string out = "[";
  out += fmt(v.x);
  out += ", ";
  out += fmt(v.y);
  out += "]";
  return out;
}
double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}

}  // namespace

std::string out_of_bounds(double v, const Bounds& b) {
  if (v >= b.lo && v <= b.hi) return "";
  return "expected " + std::string(b.what) + " from " + fmt(b.lo) + " to " + fmt(b.hi) + " " +
         b.unit + ", got " + fmt(v);
}

std::string friction_problem(double f) {
  if (f >= 0.0 && (f <= kMaxFriction || std::isinf(f))) return "";
  return "expected a friction coefficient from 0 to " + fmt(kMaxFriction) + " or inf, got " +
         fmt(f);
}

std::string distance_problem(Vec2 p) {
  const double d = std::hypot(p.x, p.y);
  if (d <= kMaxDistance) return "";
  return "expected a point within " + fmt(kMaxDistance) + " m of the origin, got " + fmt(p) + " (" +
         fmt(d) + " m away)";
}

std::string polygon_problem(std::span<const Vec2> vertices) {
  const std::size_t count = vertices.size();
  if (count < 3 || count > 8) return "expected 3 to 8 points, got " + std::to_string(count);
  for (const Vec2 v : vertices) {
    if (!(std::hypot(v.x, v.y) <= kLengthBounds.hi)) {
      return "point " + fmt(v) + " is " + fmt(std::hypot(v.x, v.y)) +
             " m from the body origin; expected at most " + fmt(kLengthBounds.hi) + " m";
    }
  }
  double twice_area = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    twice_area += cross(vertices[i], vertices[(i + 1) % count]);
  }
  const double area = 0.5 * std::abs(twice_area);
  if (!(area >= kMinPolygonArea)) {
    return "the polygon has an area of " + fmt(area) + " m^2, less than " + fmt(kMinPolygonArea) +
           " m^2; expected a convex polygon";
  }
  std::vector<Vec2> ccw(vertices.begin(), vertices.end());
  if (twice_area < 0.0) std::reverse(ccw.begin(), ccw.end());
  // Strictly convex: every other vertex lies strictly left of every (counter-clockwise) edge.
  // This also rejects repeated points, straight angles and self-crossing stars.
  for (std::size_t i = 0; i < count; ++i) {
    const Vec2 a0 = ccw[i];
    const Vec2 a1 = ccw[(i + 1) % count];
    const double edge = std::hypot(a1.x - a0.x, a1.y - a0.y);
    if (edge < 1e-9) {
      return "two consecutive points coincide at " + fmt(a0) + "; expected a convex polygon";
    }
    for (std::size_t j = 0; j < count; ++j) {
      if (j == i || j == (i + 1) % count) continue;
      if (cross(a1 - a0, ccw[j] - a0) / edge <= 1e-9) {
        return "the polygon is not convex (point " + fmt(ccw[j]) +
               " lies on or outside the line of the edge from " + fmt(a0) + " to " + fmt(a1) +
               "); expected a convex polygon";
      }
    }
    if (edge < kMinPolygonEdge) {
      return "the edge from " + fmt(a0) + " to " + fmt(a1) + " is " + fmt(edge) +
             " m long; expected edges of at least " + fmt(kMinPolygonEdge) + " m";
    }
  }
  return "";
}

std::string shape_problem(const Shape& s) {
  const auto length = [](const char* what, double v) {
    const std::string why = out_of_bounds(v, kLengthBounds);
    return why.empty() ? why : std::string(what) + ": " + why;
  };
  switch (s.kind) {
    case ShapeKind::kBox:
      if (std::string w = length("width", 2.0 * s.half_extents.x); !w.empty()) return w;
      return length("height", 2.0 * s.half_extents.y);
    case ShapeKind::kCircle:
      return length("radius", s.radius);
    case ShapeKind::kCapsule:
      if (std::string r = length("radius", s.radius); !r.empty()) return r;
      return length("length", 2.0 * s.half_length);
    case ShapeKind::kPolygon:
      return polygon_problem(s.vertices);
  }
  return "";
}

std::string mass_properties_problem(const MassProperties& m) {
  if (std::string why = out_of_bounds(m.mass, kMassBounds); !why.empty()) return "mass: " + why;
  if (std::string why = out_of_bounds(m.inertia, kInertiaBounds); !why.empty()) {
    return "moment of inertia: " + why;
  }
  // |c| <= kMaxCenterOffset radii of gyration sqrt(I / m).
  const double offset2 = m.center.x * m.center.x + m.center.y * m.center.y;
  if (!(m.mass * offset2 <= kMaxCenterOffset * kMaxCenterOffset * m.inertia)) {
    return "centre of mass: " + fmt(m.center) + " is " + fmt(std::sqrt(offset2)) +
           " m from the body origin, more than " + fmt(kMaxCenterOffset) +
           " times the radius of gyration " + fmt(std::sqrt(m.inertia / m.mass)) +
           " m; expected the shape nearer its body origin";
  }
  return "";
}

}  // namespace gaitlab
