// The artefact probes on hand-made State streams whose answers are known exactly.
#include "physics/probes.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/physics/scenes.h"

namespace gaitlab {
namespace {

constexpr double kDt = 1.0 / 60.0;
constexpr double kG = 9.81;

// One 0.2 x 0.05 m, 1 kg foot resting on the ground at x = 0.
RobotDescription foot_scene() {
  RobotDescription r;
  const int foot = scenes::add_body(r, "foot", scenes::box(0.2, 0.05), 1.0, {0.0, 0.025});
  r.bodies[foot].role = BodyRole::kLeftFoot;
  return r;
}

State pose(double t, double x, double y, double angle) {
  State s;
  s.time = t;
  s.bodies.push_back(BodyState{.x = x, .y = y, .angle = angle});
  return s;
}

void touch(State& s, Vec2 point, double force) {
  s.contacts.push_back(ContactPoint{.body = 0, .point = point, .normal_force = force});
}

// A loaded foot whose sole slides 1 mm per control step for 10 steps travels 10 mm.
TEST(ArtefactProbes, SlidingFootCountsItsTravel) {
  const RobotDescription r = foot_scene();
  ArtefactProbes probes(r, WorldSettings{});
  for (int k = 0; k <= 10; ++k) {
    const double x = 0.001 * k;
    State s = pose(k * kDt, x, 0.025, 0.0);
    touch(s, {x - 0.1, 0.0}, 0.5 * kG);
    touch(s, {x + 0.1, 0.0}, 0.5 * kG);
    probes.observe(s);
  }
  const ArtefactMetrics m = probes.metrics();
  EXPECT_NEAR(*m.foot_slip_m, 0.010, 1e-12);
  EXPECT_NEAR(*m.foot_bounce_mps, 0.0, 1e-12);
  EXPECT_EQ(*m.contact_events_per_s, 0.0);
}

// A foot tipping forward over its toe, which stays on the ground, is not sliding, although its
// centre of mass moves forward by centimetres.
TEST(ArtefactProbes, FootTippingOverItsToeIsNotSlip) {
  const RobotDescription r = foot_scene();
  ArtefactProbes probes(r, WorldSettings{});
  const Vec2 toe{0.1, 0.0};
  double com_travel = 0.0;
  for (int k = 0; k <= 20; ++k) {
    const double angle = -0.02 * k;  // clockwise: the heel rises
    const Vec2 origin = toe + rotate(Vec2{-0.1, 0.025}, angle);
    State s = pose(k * kDt, origin.x, origin.y, angle);
    touch(s, toe, kG);
    probes.observe(s);
    com_travel = origin.x;
  }
  EXPECT_GT(std::abs(com_travel), 0.002);
  EXPECT_NEAR(*probes.metrics().foot_slip_m, 0.0, 1e-12);
}

// A loaded foot rising 1 mm per control step bounces at 0.06 m/s.
TEST(ArtefactProbes, BounceIsTheVerticalSpeedOfTheLoadedSole) {
  const RobotDescription r = foot_scene();
  ArtefactProbes probes(r, WorldSettings{});
  for (int k = 0; k <= 5; ++k) {
    const double y = 0.025 + 0.001 * k;
    State s = pose(k * kDt, 0.0, y, 0.0);
    touch(s, {0.0, y - 0.025}, kG);
    probes.observe(s);
  }
  EXPECT_NEAR(*probes.metrics().foot_bounce_mps, 0.06, 1e-9);
}

// Contact made and broken every other step over 1 s: 60 events in 1 s; the largest lift
// during those brief breaks is the gap.
TEST(ArtefactProbes, ContactEventsAndStanceGap) {
  const RobotDescription r = foot_scene();
  ArtefactProbes probes(r, WorldSettings{});
  for (int k = 0; k <= 60; ++k) {
    const bool down = k % 2 == 0;
    State s = pose(k * kDt, 0.0, down ? 0.025 : 0.028, 0.0);
    if (down) touch(s, {0.0, 0.0}, kG);
    probes.observe(s);
  }
  const ArtefactMetrics m = probes.metrics();
  EXPECT_NEAR(*m.contact_events_per_s, 60.0, 1e-9);
  EXPECT_NEAR(*m.max_stance_gap_m, 0.003, 1e-12);
}

TEST(ArtefactProbes, PenetrationIsTheDeepestPointBelowTheGround) {
  const RobotDescription r = foot_scene();
  WorldSettings settings;
  settings.ground_height = 0.1;
  ArtefactProbes probes(r, settings);
  probes.observe(pose(0.0, 0.0, 0.125, 0.0));
  probes.observe(pose(kDt, 0.0, 0.122, 0.0));  // 3 mm deep
  probes.observe(pose(2 * kDt, 0.0, 0.124, 0.0));
  EXPECT_NEAR(probes.metrics().max_penetration_m, 0.003, 1e-12);
}

TEST(ArtefactProbes, JointSeparationIsTheGapBetweenTheAnchorCopies) {
  RobotDescription r;
  const int a = scenes::add_body(r, "a", scenes::box(0.1, 0.1), 1.0, {0.0, 1.0});
  const int b = scenes::add_body(r, "b", scenes::box(0.1, 0.1), 1.0, {0.1, 1.0});
  scenes::add_joint(r, "j", a, b, {0.05, 1.0});
  ArtefactProbes probes(r, WorldSettings{});
  State s;
  s.bodies = {BodyState{.x = 0.0, .y = 1.0}, BodyState{.x = 0.1 + 0.003, .y = 1.0 - 0.004}};
  probes.observe(s);
  EXPECT_NEAR(probes.metrics().joint_separation_m, 0.005, 1e-12);
}

// Exact free fall conserves energy; the drift is only reported for passive scenes.
TEST(ArtefactProbes, EnergyDriftOfAPassiveScene) {
  const RobotDescription r = foot_scene();
  ArtefactProbes passive(r, WorldSettings{}, ProbeOptions{.rest_energy = 0.0});
  ArtefactProbes driven(r, WorldSettings{});
  for (int k = 0; k <= 30; ++k) {
    const double t = k * kDt;
    State s = pose(t, 0.0, 2.0 - 0.5 * kG * t * t, 0.0);
    s.bodies[0].vy = -kG * t;
    passive.observe(s);
    driven.observe(s);
  }
  ASSERT_TRUE(passive.metrics().energy_drift.has_value());
  EXPECT_NEAR(*passive.metrics().energy_drift, 0.0, 1e-12);
  EXPECT_FALSE(driven.metrics().energy_drift.has_value());
}

// The drift is over the energy that can move: the 1 kg box (its centre of mass at its origin)
// lowered, at rest, from 2 m to 1.5 m where the lowest it can get is 1 m (rest energy 1 kg g
// 1 m) has lost half of it: (1.5 - 2) / (2 - 1) = -0.5.
TEST(ArtefactProbes, EnergyDriftIsOverTheEnergyThatCanMove) {
  const RobotDescription r = foot_scene();  // the probes keep a reference to it
  ArtefactProbes probes(r, WorldSettings{}, ProbeOptions{.rest_energy = kG * 1.0});
  probes.observe(pose(0.0, 0.0, 2.0, 0.0));
  probes.observe(pose(kDt, 0.0, 1.5, 0.0));
  ASSERT_TRUE(probes.metrics().energy_drift.has_value());
  EXPECT_NEAR(*probes.metrics().energy_drift, -0.5, 1e-12);
}

TEST(ArtefactProbes, SceneWithoutFeetHasNoFootMetrics) {
  RobotDescription r;
  scenes::add_body(r, "box", scenes::box(0.2, 0.2), 1.0, {0.0, 0.1});
  ArtefactProbes probes(r, WorldSettings{});
  probes.observe(pose(0.0, 0.0, 0.1, 0.0));
  const ArtefactMetrics m = probes.metrics();
  EXPECT_FALSE(m.foot_slip_m.has_value());
  EXPECT_FALSE(m.foot_bounce_mps.has_value());
  EXPECT_FALSE(m.contact_events_per_s.has_value());
}

}  // namespace
}  // namespace gaitlab
