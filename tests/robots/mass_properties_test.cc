// Mass properties of the four shapes against their closed forms.
#include "robots/mass_properties.h"

#include <gtest/gtest.h>

#include <numbers>

namespace gaitlab {
namespace {

constexpr double kPi = std::numbers::pi;

Shape box(double w, double h) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.half_extents = {0.5 * w, 0.5 * h};
  return s;
}

Shape polygon(std::vector<Vec2> vertices) {
  Shape s;
  s.kind = ShapeKind::kPolygon;
  s.vertices = std::move(vertices);
  return s;
}

TEST(MassProperties, Box) {
  const MassProperties m = compute_mass_properties(box(0.3, 0.1), 2.0);
  EXPECT_DOUBLE_EQ(m.mass, 2.0);
  EXPECT_EQ(m.center, (Vec2{0.0, 0.0}));
  EXPECT_NEAR(m.inertia, 2.0 * (0.09 + 0.01) / 12.0, 1e-15);
  EXPECT_NEAR(shape_area(box(0.3, 0.1)), 0.03, 1e-15);
}

TEST(MassProperties, SquarePolygonEqualsTheBox) {
  const Shape square = polygon({{-0.15, -0.05}, {0.15, -0.05}, {0.15, 0.05}, {-0.15, 0.05}});
  const MassProperties p = compute_mass_properties(square, 2.0);
  const MassProperties b = compute_mass_properties(box(0.3, 0.1), 2.0);
  EXPECT_NEAR(p.center.x, 0.0, 1e-15);
  EXPECT_NEAR(p.center.y, 0.0, 1e-15);
  EXPECT_NEAR(p.inertia, b.inertia, 1e-15);
  EXPECT_NEAR(shape_area(square), 0.03, 1e-15);
}

TEST(MassProperties, ShiftedPolygonHasAShiftedCentroidAndTheSameInertia) {
  const Shape shifted = polygon({{1.0, 2.0}, {1.3, 2.0}, {1.3, 2.1}, {1.0, 2.1}});
  const MassProperties p = compute_mass_properties(shifted, 2.0);
  EXPECT_NEAR(p.center.x, 1.15, 1e-12);
  EXPECT_NEAR(p.center.y, 2.05, 1e-12);
  EXPECT_NEAR(p.inertia, 2.0 * (0.09 + 0.01) / 12.0, 1e-12);  // about the centroid
}

TEST(MassProperties, ClockwisePolygonGivesTheSameResult) {
  const Shape ccw = polygon({{0.0, 0.0}, {2.0, 0.0}, {0.0, 1.0}});
  const Shape cw = polygon({{0.0, 0.0}, {0.0, 1.0}, {2.0, 0.0}});
  const MassProperties a = compute_mass_properties(ccw, 3.0);
  const MassProperties b = compute_mass_properties(cw, 3.0);
  EXPECT_NEAR(a.center.x, b.center.x, 1e-15);
  EXPECT_NEAR(a.center.y, b.center.y, 1e-15);
  EXPECT_NEAR(a.inertia, b.inertia, 1e-15);
  EXPECT_NEAR(shape_area(cw), 1.0, 1e-15);
}

TEST(MassProperties, RightTriangle) {
  // Legs a (along x) and b (along y): centroid (a/3, b/3); inertia about the centroid
  // m (a^2 + b^2) / 18.
  const MassProperties m =
      compute_mass_properties(polygon({{0.0, 0.0}, {2.0, 0.0}, {0.0, 1.0}}), 3.0);
  EXPECT_NEAR(m.center.x, 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(m.center.y, 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(m.inertia, 3.0 * (4.0 + 1.0) / 18.0, 1e-14);
}

TEST(MassProperties, Circle) {
  Shape s;
  s.kind = ShapeKind::kCircle;
  s.radius = 0.2;
  const MassProperties m = compute_mass_properties(s, 5.0);
  EXPECT_NEAR(m.inertia, 0.5 * 5.0 * 0.04, 1e-15);
  EXPECT_NEAR(shape_area(s), kPi * 0.04, 1e-15);
}

TEST(MassProperties, CapsuleIsRectanglePlusTwoHalfDiscs) {
  Shape s;
  s.kind = ShapeKind::kCapsule;
  s.radius = 0.1;
  s.half_length = 0.2;
  const double r = 0.1, a = 0.2;
  const double area = 4.0 * a * r + kPi * r * r;
  EXPECT_NEAR(shape_area(s), area, 1e-15);
  const double mass = 3.0;
  const double density = mass / area;
  // Rectangle 2a x 2r about its centre, plus a full disc's r^2/2 and the half discs' parallel
  // axis terms: each half disc (mass m_h) has its centroid at d = 4r/(3 pi) beyond the
  // segment's end, so I = m_h (r^2/2 - d^2) + m_h (a + d)^2 for each.
  const double m_rect = density * 4.0 * a * r;
  const double m_half = density * 0.5 * kPi * r * r;
  const double d = 4.0 * r / (3.0 * kPi);
  const double expected = m_rect * (4.0 * a * a + 4.0 * r * r) / 12.0 +
                          2.0 * (m_half * (0.5 * r * r - d * d) + m_half * (a + d) * (a + d));
  const MassProperties m = compute_mass_properties(s, mass);
  EXPECT_NEAR(m.inertia, expected, 1e-15);
  EXPECT_EQ(m.center, (Vec2{0.0, 0.0}));
  // A capsule of zero length is a circle.
  s.half_length = 0.0;
  EXPECT_NEAR(compute_mass_properties(s, mass).inertia, 0.5 * mass * r * r, 1e-15);
}

}  // namespace
}  // namespace gaitlab
