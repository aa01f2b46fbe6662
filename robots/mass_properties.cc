#include "robots/mass_properties.h"

#include <cmath>
#include <numbers>

namespace gaitlab {
namespace {

double cross(Vec2 a, Vec2 b) {
  return a.x * b.y - a.y * b.x;
}
double dot(Vec2 a, Vec2 b) {
  return a.x * b.x + a.y * b.y;
}

// Area, centroid and polar moment of area about the centroid (m^4) of a simple polygon, by a
// fan of triangles from the first vertex (as Box2D's b2ComputePolygonMass does: the reference
// point inside the hull keeps the sums well conditioned). Either winding gives the same result.
struct PolygonIntegrals {
  double area = 0.0;
  Vec2 centroid;
  double second_moment = 0.0;  // integral of |p - centroid|^2 over the area
};

PolygonIntegrals polygon_integrals(const std::vector<Vec2>& vertices) {
  PolygonIntegrals out;
  if (vertices.size() < 3) return out;
  const Vec2 origin = vertices[0];
  double signed_area = 0.0;
  Vec2 first_moment;  // integral of (p - origin), times 2
  double second_about_origin = 0.0;
  for (std::size_t i = 1; i + 1 < vertices.size(); ++i) {
    const Vec2 e1 = vertices[i] - origin;
    const Vec2 e2 = vertices[i + 1] - origin;
    const double d = cross(e1, e2);  // twice the signed triangle area
    signed_area += 0.5 * d;
    first_moment = first_moment + (d / 6.0) * (e1 + e2);
    // Integral over the triangle (origin, e1, e2) of |p|^2 = d/12 * (e1.e1 + e1.e2 + e2.e2).
    second_about_origin += d / 12.0 * (dot(e1, e1) + dot(e1, e2) + dot(e2, e2));
  }
  if (signed_area == 0.0) return out;
  const Vec2 c = (1.0 / signed_area) * first_moment;  // centroid relative to origin
  // Signs cancel for clockwise input: both the integral and the area change sign.
  const double about_origin = second_about_origin;
  out.area = std::abs(signed_area);
  out.centroid = origin + c;
  out.second_moment = std::abs(about_origin - signed_area * dot(c, c));
  return out;
}

}  // namespace

double shape_area(const Shape& shape) {
  switch (shape.kind) {
    case ShapeKind::kBox:
      return 4.0 * shape.half_extents.x * shape.half_extents.y;
    case ShapeKind::kPolygon:
      return polygon_integrals(shape.vertices).area;
    case ShapeKind::kCircle:
      return std::numbers::pi * shape.radius * shape.radius;
    case ShapeKind::kCapsule:
      return 4.0 * shape.half_length * shape.radius +
             std::numbers::pi * shape.radius * shape.radius;
  }
  return 0.0;
}

MassProperties compute_mass_properties(const Shape& shape, double mass) {
  MassProperties out;
  out.mass = mass;
  switch (shape.kind) {
    case ShapeKind::kBox: {
      const double w = 2.0 * shape.half_extents.x;
      const double h = 2.0 * shape.half_extents.y;
      out.inertia = mass * (w * w + h * h) / 12.0;
      break;
    }
    case ShapeKind::kPolygon: {
      const PolygonIntegrals p = polygon_integrals(shape.vertices);
      out.center = p.centroid;
      out.inertia = p.area > 0.0 ? mass * p.second_moment / p.area : 0.0;
      break;
    }
    case ShapeKind::kCircle:
      out.inertia = 0.5 * mass * shape.radius * shape.radius;
      break;
    case ShapeKind::kCapsule: {
      // A rectangle 2a x 2r plus two half discs that together make one disc (Box2D v3's
      // b2ComputeCapsuleMass). A half disc's centroid lies 4r/(3 pi) from its flat side; the
      // parallel axis theorem moves each half disc's inertia to the capsule centre:
      // I_discs = m_disc (r^2/2 + a^2 + 8 a r / (3 pi)).
      const double a = shape.half_length;
      const double r = shape.radius;
      const double rect_area = 4.0 * a * r;
      const double disc_area = std::numbers::pi * r * r;
      const double area = rect_area + disc_area;
      if (area <= 0.0) break;
      const double m_rect = mass * rect_area / area;
      const double m_disc = mass * disc_area / area;
      const double i_rect = m_rect * (4.0 * a * a + 4.0 * r * r) / 12.0;
      const double i_discs =
          m_disc * (0.5 * r * r + a * a + 8.0 * a * r / (3.0 * std::numbers::pi));
      out.inertia = i_rect + i_discs;
      break;
    }
  }
  return out;
}

}  // namespace gaitlab
