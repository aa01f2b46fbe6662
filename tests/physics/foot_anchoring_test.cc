// FootAnchoring's decisions on hand-made States: no engine involved.
#include "physics/foot_anchoring.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "physics/error.h"
#include "physics/geometry.h"
#include "tests/physics/scenes.h"
#include "tests/support/expect_error.h"

namespace gaitlab {
namespace {

using Kind = AnchorChange::Kind;
using Reason = AnchorChange::Reason;

constexpr double kLength = 0.25, kThick = 0.06;

// Two box feet side by side and a body that is not a foot.
RobotDescription two_feet() {
  RobotDescription r;
  r.name = "feet";
  const int l = scenes::add_body(r, "foot_l", scenes::box(kLength, kThick), 1.0, {0.0, 0.03});
  const int rf = scenes::add_body(r, "foot_r", scenes::box(kLength, kThick), 1.0, {1.0, 0.03});
  scenes::add_body(r, "shin", scenes::box(0.05, 0.4), 3.0, {0.0, 0.3});
  r.bodies[l].role = BodyRole::kLeftFoot;
  r.bodies[rf].role = BodyRole::kRightFoot;
  return r;
}

// A contact that presses `body` on the ground with `force` newtons, as an engine reports it.
void bear(State& s, int body, double force = 100.0) {
  s.contacts.push_back({body, {s.bodies[body].x, 0.0}, force});
}

// The feet level with their soles `gap_l` and `gap_r` above y = 0, at time 0; a foot within
// 5 mm of the ground bears on it (as a foot resting on a soft or skinned contact does).
State level(double gap_l, double gap_r = 1.0) {
  State s;
  s.bodies.resize(3);
  s.bodies[0] = BodyState{0.0, 0.5 * kThick + gap_l, 0.0};
  s.bodies[1] = BodyState{1.0, 0.5 * kThick + gap_r, 0.0};
  s.bodies[2] = BodyState{0.0, 0.3, 0.0};
  if (gap_l <= 0.005) bear(s, 0);
  if (gap_r <= 0.005) bear(s, 1);
  return s;
}

State at_time(State s, double t) {
  s.time = t;
  return s;
}

AnchoringSettings defaults() {
  return AnchoringSettings{.enabled = true};
}

TEST(FootAnchoring, FindsTheFeetByRole) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  ASSERT_EQ(a.feet().size(), 2u);
  EXPECT_EQ(a.feet()[0], 0);
  EXPECT_EQ(a.feet()[1], 1);
}

TEST(FootAnchoring, CapturesAFootWithinTheCaptureDistanceAtTheGroundBelowItsLowestPoint) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  EXPECT_TRUE(a.update(level(0.006)).empty()) << "6 mm up is beyond the 5 mm capture distance";
  // Tilted a little nose-down: the lowest point is the toe corner, 4 mm up.
  State s = level(0.0);
  const double tilt = -0.01;
  s.bodies[0].angle = tilt;
  const Vec2 toe = lowest_point(r.bodies[0], s.bodies[0]);
  s.bodies[0].y += 0.004 - toe.y;
  const auto changes = a.update(s);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].kind, Kind::kAdd);
  EXPECT_EQ(changes[0].reason, Reason::kCaptured);
  EXPECT_EQ(changes[0].body, 0);
  EXPECT_NEAR(changes[0].ground_point.x, toe.x, 1e-12);
  EXPECT_GT(changes[0].ground_point.x, 0.1) << "the toe, not the middle";
  EXPECT_EQ(changes[0].ground_point.y, 0.0);
  EXPECT_TRUE(a.anchored(0));
  EXPECT_FALSE(a.anchored(1));
  EXPECT_TRUE(a.update(s).empty()) << "an anchored foot that stays put is left alone";
}

TEST(FootAnchoring, ReleasesOnlyPastTheReleaseDistance) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  ASSERT_EQ(a.update(level(0.0)).size(), 1u);
  // Hysteresis: between capture (5 mm) and release (20 mm) nothing changes either way.
  for (double gap : {0.004, 0.01, 0.019, 0.0199}) {
    EXPECT_TRUE(a.update(level(gap)).empty()) << gap;
    EXPECT_TRUE(a.anchored(0)) << gap;
  }
  const auto changes = a.update(level(0.021));
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].kind, Kind::kRemove);
  EXPECT_EQ(changes[0].reason, Reason::kLifted);
  EXPECT_EQ(changes[0].body, 0);
  EXPECT_FALSE(a.anchored(0));
  // Coming down again: not anchored until within the capture distance.
  for (double gap : {0.019, 0.01, 0.0051}) EXPECT_TRUE(a.update(level(gap)).empty()) << gap;
  ASSERT_EQ(a.update(level(0.005)).size(), 1u);
  EXPECT_TRUE(a.anchored(0));
}

TEST(FootAnchoring, OnlyAFootThatBearsOnTheGroundIsCaptured) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  State skimming = level(1.0);
  skimming.bodies[0].y = 0.5 * kThick + 0.002;  // a swing foot 2 mm above the ground
  EXPECT_TRUE(a.update(skimming).empty()) << "no load: friction would not hold it either";
  State touching = skimming;
  bear(touching, 0, 0.0);
  EXPECT_TRUE(a.update(touching).empty()) << "a contact with no normal force bears nothing";
  State pressed = skimming;
  bear(pressed, 0, 1.0);
  const auto c = a.update(pressed);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].reason, Reason::kCaptured);
}

TEST(FootAnchoring, AFootUnloadedForLongerThanTheReleaseTimeIsReleased) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  // Times exact in binary, so that the 50 ms of release_time are compared exactly.
  ASSERT_EQ(a.update(at_time(level(0.0), 0.5)).size(), 1u);
  // Unloaded but still within the release distance (a bounce, or weight shifted off).
  EXPECT_TRUE(a.update(at_time(level(0.01), 0.53125)).empty());
  EXPECT_TRUE(a.update(at_time(level(0.0), 0.5625)).empty()) << "loaded again: the clock restarts";
  EXPECT_TRUE(a.update(at_time(level(0.01), 0.609375)).empty()) << "47 ms unloaded: still held";
  const auto c = a.update(at_time(level(0.01), 0.625));
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].kind, Kind::kRemove);
  EXPECT_EQ(c[0].reason, Reason::kUnloaded);
  EXPECT_FALSE(a.anchored(0));
  State unloaded = at_time(level(0.004), 0.75);
  unloaded.contacts.clear();
  EXPECT_TRUE(a.update(unloaded).empty()) << "not captured again unloaded";
}

TEST(FootAnchoring, AnInfiniteReleaseTimeReleasesOnlyByHeight) {
  const RobotDescription r = two_feet();
  AnchoringSettings s = defaults();
  s.release_time = std::numeric_limits<double>::infinity();
  FootAnchoring a(r, s, FootAnchoring::flat_ground(0.0));
  ASSERT_EQ(a.update(at_time(level(0.0), 0.0)).size(), 1u);
  EXPECT_TRUE(a.update(at_time(level(0.019), 100.0)).empty());
  EXPECT_EQ(a.update(at_time(level(0.021), 100.0)).size(), 1u);
}

TEST(FootAnchoring, OscillatingAroundTheCaptureDistanceDoesNotFlicker) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  int changes = 0;
  for (int i = 0; i < 100; ++i) {
    changes += static_cast<int>(a.update(level(i % 2 == 0 ? 0.004 : 0.012)).size());
  }
  EXPECT_EQ(changes, 1);
}

TEST(FootAnchoring, BothFeetAreDecidedIndependently) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  auto c = a.update(level(0.0, 0.0));
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].body, 0);
  EXPECT_EQ(c[1].body, 1);
  EXPECT_NEAR(c[1].ground_point.x, 1.0, 1e-12);
  c = a.update(level(0.0, 0.05));  // right foot lifted
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].body, 1);
  EXPECT_EQ(c[0].kind, Kind::kRemove);
  EXPECT_TRUE(a.anchored(0));
  EXPECT_FALSE(a.anchored(1));
  c = a.update(level(0.05, 0.0));  // and the other way round
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].body, 0);
  EXPECT_EQ(c[0].kind, Kind::kRemove);
  EXPECT_EQ(c[1].body, 1);
  EXPECT_EQ(c[1].kind, Kind::kAdd);
}

// The foot turned by `angle` about its sole's corner at local x = `corner_x`, that corner on
// the ground at world x = `corner_x`.
BodyState turned_about(double corner_x, double angle) {
  const Vec2 corner_local{corner_x, -0.5 * kThick};
  const Vec2 corner_world{corner_x, 0.0};
  const Vec2 origin = corner_world - rotate(corner_local, angle);
  return BodyState{origin.x, origin.y, angle};
}

TEST(FootAnchoring, AFootRollingOntoItsToeIsReanchoredAtTheToe) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  State s = level(0.0);
  const auto first = a.update(s);
  ASSERT_EQ(first.size(), 1u);
  EXPECT_NEAR(first[0].ground_point.x, 0.0, 1e-12) << "a level sole is pinned at its middle";
  // Heel rising about the toe: the pinned middle rises 0.125 sin(angle).
  s.bodies[0] = turned_about(0.5 * kLength, -0.1);  // middle 12.5 mm up: still held
  EXPECT_TRUE(a.update(s).empty());
  s.bodies[0] = turned_about(0.5 * kLength, -0.2);  // middle 25 mm up: moves to the toe
  const auto moved = a.update(s);
  ASSERT_EQ(moved.size(), 2u);
  EXPECT_EQ(moved[0].kind, Kind::kRemove);
  EXPECT_EQ(moved[0].reason, Reason::kRolled);
  EXPECT_EQ(moved[1].kind, Kind::kAdd);
  EXPECT_EQ(moved[1].reason, Reason::kRolled);
  EXPECT_NEAR(moved[1].ground_point.x, 0.5 * kLength, 1e-9);
  EXPECT_TRUE(a.anchored(0));
  EXPECT_TRUE(a.update(s).empty()) << "the new pin is on the ground";
}

TEST(FootAnchoring, AFlatFootRockingByRoundingErrorsIsNotMoved) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  ASSERT_EQ(a.update(level(0.0)).size(), 1u);
  // The lowest point flips between heel and toe with the sign of a tiny tilt.
  for (int i = 0; i < 50; ++i) {
    State s = level(0.0);
    s.bodies[0].angle = (i % 2 == 0 ? 1e-6 : -1e-6);
    EXPECT_TRUE(a.update(s).empty());
  }
}

TEST(FootAnchoring, AFootThatSlidAwayIsReanchoredWhereItIs) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  ASSERT_EQ(a.update(level(0.0)).size(), 1u);
  State s = level(0.0);
  s.bodies[0].x = 0.015;  // 15 mm: within the release distance, held
  EXPECT_TRUE(a.update(s).empty());
  s.bodies[0].x = 0.03;
  const auto c = a.update(s);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].reason, Reason::kSlid);
  EXPECT_EQ(c[1].kind, Kind::kAdd);
  EXPECT_NEAR(c[1].ground_point.x, 0.03, 1e-12);
}

TEST(FootAnchoring, GroundHeightComesFromTheGroundFunction) {
  const RobotDescription r = two_feet();
  // A slope: 10 cm per metre.
  FootAnchoring a(r, defaults(), [](double x) { return 0.1 * x; });
  State s = level(1.0, 1.0);
  // The right foot (x = 1) with its sole 3 mm above the slope there, bearing on it.
  s.bodies[1].y = 0.1 + 0.003 + 0.5 * kThick;
  bear(s, 1);
  const auto c = a.update(s);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].body, 1);
  EXPECT_NEAR(c[0].ground_point.y, 0.1 * c[0].ground_point.x, 1e-12);
  s.bodies[1].y = 0.1 + 0.025 + 0.5 * kThick;  // 25 mm above the slope
  ASSERT_EQ(a.update(s).size(), 1u);
  EXPECT_FALSE(a.anchored(1));
}

TEST(FootAnchoring, ResetForgetsTheAnchors) {
  const RobotDescription r = two_feet();
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  ASSERT_EQ(a.update(level(0.0, 0.0)).size(), 2u);
  a.reset();
  EXPECT_FALSE(a.anchored(0));
  EXPECT_FALSE(a.anchored(1));
  EXPECT_EQ(a.update(level(0.0, 0.0)).size(), 2u);
}

TEST(FootAnchoring, ARobotWithoutFeetIsNeverAnchored) {
  RobotDescription r = scenes::box_scene(0.3, 0.1, 1.0, 0.8);
  FootAnchoring a(r, defaults(), FootAnchoring::flat_ground(0.0));
  State s;
  s.bodies = {BodyState{0.0, 0.05, 0.0}};
  EXPECT_TRUE(a.feet().empty());
  EXPECT_TRUE(a.update(s).empty());
}

TEST(FootAnchoring, NonsenseSettingsAreAnError) {
  const RobotDescription r = two_feet();
  AnchoringSettings s = defaults();
  s.release_distance = s.capture_distance;
  EXPECT_THROW_MESSAGE(FootAnchoring(r, s, FootAnchoring::flat_ground(0.0)), SimulationError,
                       "foot anchoring: release_distance (0.005) must be finite and larger than "
                       "capture_distance (0.005)");
  s = defaults();
  s.capture_distance = -0.001;
  EXPECT_THROW_MESSAGE(
      FootAnchoring(r, s, FootAnchoring::flat_ground(0.0)), SimulationError,
      "foot anchoring: capture_distance must be a finite distance >= 0, not -0.001");
  s = defaults();
  s.release_time = -1.0;
  EXPECT_THROW_MESSAGE(FootAnchoring(r, s, FootAnchoring::flat_ground(0.0)), SimulationError,
                       "foot anchoring: release_time must be >= 0 (infinite: never), not -1");
  s = defaults();
  s.max_force = 0.0;
  EXPECT_THROW_MESSAGE(FootAnchoring(r, s, FootAnchoring::flat_ground(0.0)), SimulationError,
                       "foot anchoring: max_force must be > 0 (infinite: no limit), not 0");
}

}  // namespace
}  // namespace gaitlab
