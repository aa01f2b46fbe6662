#include "search/action_set.h"

#include <gtest/gtest.h>

#include <numbers>

#include "control/actuation.h"
#include "physics/simulation.h"
#include "search/error.h"
#include "tests/search/shipped.h"

namespace gaitlab {
namespace {

std::vector<SpringCommand> springs_of(const RobotDescription& r, const ActionSet& set, int a) {
  std::vector<SpringCommand> springs(r.joints.size());
  outputs_to_springs(set.outputs(a), r, springs);
  return springs;
}

TEST(ActionSet, TheWheelsAxleTakesOrientationsAQuarterTurnApart) {
  const RobotDescription wheel = testing::model("wheel");
  ActionSetConfig c;
  c.levels = 4;
  c.stiffness = 0.1;
  const ActionSet set(wheel, c);
  ASSERT_EQ(set.size(), 4);
  const double pi = std::numbers::pi;
  const double rests[] = {-pi, -pi / 2, 0.0, pi / 2};
  for (int a = 0; a < 4; ++a) {
    const std::vector<SpringCommand> s = springs_of(wheel, set, a);
    EXPECT_DOUBLE_EQ(s[0].rest, rests[a]) << set.name(a);
    EXPECT_DOUBLE_EQ(s[0].stiffness, 0.1 * wheel.joints[0].max_stiffness);
    EXPECT_EQ(set.mirror(a), a);  // nothing to swap
  }
  EXPECT_EQ(set.name(1), "axle -90 deg");
}

TEST(ActionSet, EveryJointOfTheHumanoidIsTooManyActions) {
  ActionSetConfig c;  // mode joint, 3 levels
  try {
    ActionSet set(testing::model("humanoid"), c);
    FAIL() << "no error";
  } catch (const SearchError& e) {
    EXPECT_STREQ(e.what(),
                 "actions: mode joint: 3^13 actions, more than 4096; use fewer levels or mode = "
                 "\"pose\" (a pose per leg)");
  }
}

ActionSetConfig two_poses() {
  ActionSetConfig c;
  c.mode = ActionMode::kPose;
  c.poses = {{"stand", {{"hip_l", 0.0}}}, {"swing", {{"hip_l", 40.0}, {"knee_l", -60.0}}}};
  return c;
}

TEST(ActionSet, PosesPairUpOnePerLegAndMirrorBySwappingThem) {
  const RobotDescription h = testing::model("humanoid");
  const ActionSet set(h, two_poses());
  ASSERT_EQ(set.size(), 4);
  EXPECT_EQ(set.name(1), "left stand, right swing");
  EXPECT_EQ(set.mirror(1), 2);  // left swing, right stand
  EXPECT_EQ(set.mirror(0), 0);
  const std::vector<SpringCommand> s = springs_of(h, set, 1);
  const double degree = std::numbers::pi / 180.0;
  EXPECT_NEAR(s[static_cast<std::size_t>(h.find_joint("hip_r"))].rest, 40.0 * degree, 1e-12);
  EXPECT_NEAR(s[static_cast<std::size_t>(h.find_joint("knee_r"))].rest, -60.0 * degree, 1e-12);
  EXPECT_DOUBLE_EQ(s[static_cast<std::size_t>(h.find_joint("hip_l"))].rest, 0.0);
  EXPECT_DOUBLE_EQ(s[static_cast<std::size_t>(h.find_joint("waist"))].rest, 0.0);
}

TEST(ActionSet, APoseOfAJointTheRobotLacksOrOutsideItsLimitsIsRefused) {
  const RobotDescription h = testing::model("humanoid");
  ActionSetConfig c = two_poses();
  c.poses[1].rest_deg.push_back({"tail_l", 5.0});
  EXPECT_THROW(
      {
        try {
          ActionSet set(h, c);
        } catch (const SearchError& e) {
          EXPECT_STREQ(e.what(),
                       "actions: pose 'swing': joint 'tail_l': the robot has no such joint");
          throw;
        }
      },
      SearchError);
  c = two_poses();
  c.poses[1].rest_deg = {{"knee_l", 10.0}};
  try {
    ActionSet set(h, c);
    FAIL() << "no error";
  } catch (const SearchError& e) {
    EXPECT_STREQ(
        e.what(),
        "actions: pose 'swing': joint 'knee_l': 10 deg is outside its limits [-145, 0] deg");
  }
  c = two_poses();
  c.poses[1].rest_deg = {{"waist", 10.0}};
  try {
    ActionSet set(h, c);
    FAIL() << "no error";
  } catch (const SearchError& e) {
    EXPECT_STREQ(e.what(),
                 "actions: pose 'swing': joint 'waist': has no mirror partner (a pose sets the "
                 "joints of one leg)");
  }
}

double rest_of(const JointDesc& joint, double o1) {
  const std::vector<double> out = {0.5, o1};
  SpringCommand s;
  outputs_to_springs(out, std::span<const JointDesc>(&joint, 1), std::span<SpringCommand>(&s, 1));
  return s.rest;
}

// The map is one to one except where the neutral angle is a limit (the knee's upper: every
// o1 >= 0.5 gives 0), so the rest angle goes round trip, and o1 wherever the map is one to one.
TEST(ActionSet, RestOutputInvertsTheActuationsMap) {
  const RobotDescription h = testing::model("humanoid");
  for (const JointDesc& joint : h.joints) {
    for (double o1 : {0.0, 0.1, 0.37, 0.5, 0.8, 1.0}) {
      const double rest = rest_of(joint, o1);
      EXPECT_NEAR(rest_of(joint, rest_output(joint, rest)), rest, 1e-12) << joint.name;
      if (joint.lower < 0.0 && joint.upper > 0.0) {
        EXPECT_NEAR(rest_output(joint, rest), o1, 1e-12) << joint.name;
      }
    }
  }
  const JointDesc axle = testing::model("wheel").joints[0];
  EXPECT_NEAR(rest_output(axle, 3.0 * std::numbers::pi / 2.0), 0.25, 1e-12);  // = -pi/2
}

}  // namespace
}  // namespace gaitlab
