// The reference answers of benchmarks/reference.h against hand calculations.
#include "benchmarks/reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace gaitlab::bench {
namespace {

// The scene's rods: 1 x 0.04 m, 1 kg, inertia m (w^2 + h^2) / 12 about the centre.
DoublePendulum two_rods() {
  DoublePendulum p;
  p.pivot = {0.0, 3.0};
  p.i1 = p.i2 = (1.0 + 0.04 * 0.04) / 12.0;
  return p;
}

// With a second link of next to no mass the first is a compound pendulum: released horizontal
// (amplitude pi/2) its period is 2 pi sqrt(I / (m g c)) 2/pi K(sin(pi/4)), I = i1 + m c^2:
// 1.93372 s for the rod (the pendulum scenario's analytic period).
TEST(Reference, OneHeavyLinkSwingsWithTheCompoundPendulumPeriod) {
  DoublePendulum p = two_rods();
  p.m2 = 1e-9;
  p.i2 = 1e-10;
  const double inertia = p.i1 + p.m1 * p.c1 * p.c1;
  const double expected = 2.0 * std::numbers::pi * std::sqrt(inertia / (p.m1 * 9.81 * p.c1)) * 2.0 /
                          std::numbers::pi * std::comp_ellint_1(std::sin(0.25 * std::numbers::pi));
  EXPECT_NEAR(expected, 1.93372, 1e-5);
  const double dt = 1e-4;
  const auto path = integrate_double_pendulum(p, {}, 4.5, dt, 1e-5);
  // Times the link passes hanging (a1 = -pi/2) going the way it first goes (a1 decreasing).
  std::vector<double> crossings;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const double before = path[k - 1].a1 + 0.5 * std::numbers::pi;
    const double after = path[k].a1 + 0.5 * std::numbers::pi;
    if (before > 0.0 && after <= 0.0) {
      crossings.push_back(dt * (static_cast<double>(k - 1) + before / (before - after)));
    }
  }
  ASSERT_EQ(crossings.size(), 3u);  // at T/4, 5T/4 and 9T/4
  EXPECT_NEAR(0.5 * (crossings[2] - crossings[0]), expected, 1e-6);
}

// The equations conserve energy, and the integration at 1e-5 s has converged: halving the step
// moves the far end of the second rod by less than a micrometre after 5 s of chaotic swinging.
TEST(Reference, TwoRodsKeepTheirEnergyAndTheStepHasConverged) {
  const DoublePendulum p = two_rods();
  const auto coarse = integrate_double_pendulum(p, {}, 5.0, 1.0 / 60.0, 1e-5);
  const auto fine = integrate_double_pendulum(p, {}, 5.0, 1.0 / 60.0, 5e-6);
  ASSERT_EQ(coarse.size(), 301u);
  ASSERT_EQ(fine.size(), coarse.size());
  // The energy that can move: from both rods horizontal at the pivot's height to both hanging,
  // g (m1 c1 + m2 (joint + c2)) = 9.81 (0.5 + 1.5).
  const double movable = 9.81 * 2.0;
  const double e0 = double_pendulum_energy(p, coarse.front());
  EXPECT_NEAR(e0, 2.0 * 9.81 * 3.0, 1e-12);  // both centres at the pivot's height, at rest
  for (const auto& s : coarse) EXPECT_NEAR(double_pendulum_energy(p, s), e0, 1e-9 * movable);
  const Vec2 a = double_pendulum_tip(p, coarse.back(), 1.0);
  const Vec2 b = double_pendulum_tip(p, fine.back(), 1.0);
  EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y), 1e-6);
}

}  // namespace
}  // namespace gaitlab::bench
