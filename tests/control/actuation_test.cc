#include "control/actuation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "control/error.h"
#include "tests/control/test_robot.h"

namespace gaitlab {
namespace {

std::vector<JointDesc> two_joints() {
  std::vector<JointDesc> joints(2);
  joints[0].limited = true;
  joints[0].lower = -0.5;
  joints[0].upper = 1.5;
  joints[0].max_stiffness = 800.0;
  joints[1].limited = false;  // r in [-pi, pi]
  joints[1].max_stiffness = 100.0;
  return joints;
}

TEST(ActuationTest, MapsOutputsLinearly) {
  const std::vector<JointDesc> joints = two_joints();
  const double outputs[] = {0.25, 0.75, 0.5, 0.5};
  SpringCommand springs[2];
  outputs_to_springs(outputs, joints, springs);
  EXPECT_DOUBLE_EQ(springs[0].stiffness, 200.0);
  EXPECT_DOUBLE_EQ(springs[0].rest, -0.5 + 0.75 * 2.0);
  EXPECT_DOUBLE_EQ(springs[1].stiffness, 50.0);
  EXPECT_DOUBLE_EQ(springs[1].rest, 0.0);
}

TEST(ActuationTest, EndsOfTheRangeGiveTheLimits) {
  const std::vector<JointDesc> joints = two_joints();
  const double low[] = {0.0, 0.0, 0.0, 0.0};
  const double high[] = {1.0, 1.0, 1.0, 1.0};
  SpringCommand springs[2];
  outputs_to_springs(low, joints, springs);
  EXPECT_EQ(springs[0].stiffness, 0.0);
  EXPECT_EQ(springs[0].rest, -0.5);
  EXPECT_EQ(springs[1].rest, -std::numbers::pi);
  outputs_to_springs(high, joints, springs);
  EXPECT_EQ(springs[0].stiffness, 800.0);
  EXPECT_EQ(springs[0].rest, 1.5);
  EXPECT_EQ(springs[1].stiffness, 100.0);
  EXPECT_EQ(springs[1].rest, std::numbers::pi);
}

TEST(ActuationTest, OutputsOutsideTheUnitIntervalClamp) {
  const std::vector<JointDesc> joints = two_joints();
  const double inf = std::numeric_limits<double>::infinity();
  const double outputs[] = {-3.0, 7.0, inf, -inf};
  SpringCommand springs[2];
  outputs_to_springs(outputs, joints, springs);
  EXPECT_EQ(springs[0].stiffness, 0.0);
  EXPECT_EQ(springs[0].rest, 1.5);
  EXPECT_EQ(springs[1].stiffness, 100.0);
  EXPECT_EQ(springs[1].rest, -std::numbers::pi);
}

TEST(ActuationTest, NaNGivesALimpSpringNotANaN) {
  const std::vector<JointDesc> joints = two_joints();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double outputs[] = {nan, nan, nan, nan};
  SpringCommand springs[2];
  outputs_to_springs(outputs, joints, springs);
  EXPECT_EQ(springs[0].stiffness, 0.0);
  EXPECT_EQ(springs[0].rest, -0.5);
  EXPECT_EQ(springs[1].stiffness, 0.0);
  EXPECT_EQ(springs[1].rest, -std::numbers::pi);
}

TEST(ActuationTest, RestAngleNeverLeavesTheLimits) {
  // lower + o (upper - lower) can round past upper for o just below 1; it must not.
  for (const auto& [lower, upper] :
       {std::pair{-0.7853981633974483, 0.5235987755982988}, std::pair{-2.6179938779914944, 0.0},
        std::pair{0.1, 0.30000000000000004}}) {
    JointDesc joint;
    joint.limited = true;
    joint.lower = lower;
    joint.upper = upper;
    const std::vector<JointDesc> joints = {joint};
    double o = 1.0;
    for (int i = 0; i < 20000; ++i, o = std::nextafter(o, 0.0)) {
      const double outputs[] = {1.0, o};
      SpringCommand spring[1];
      outputs_to_springs(outputs, joints, spring);
      ASSERT_LE(spring[0].rest, upper) << o;
      ASSERT_GE(spring[0].rest, lower) << o;
    }
  }
}

TEST(ActuationTest, UsesTheRobotsJoints) {
  const RobotDescription robot = testing::test_humanoid();
  std::vector<double> outputs(2 * robot.joints.size(), 1.0);
  std::vector<SpringCommand> springs(robot.joints.size());
  outputs_to_springs(outputs, robot, springs);
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    EXPECT_EQ(springs[j].stiffness, robot.joints[j].max_stiffness);
    EXPECT_EQ(springs[j].rest, robot.joints[j].limited ? robot.joints[j].upper : std::numbers::pi);
  }
}

TEST(ActuationTest, WrongSizesAreErrors) {
  const std::vector<JointDesc> joints = two_joints();
  const double outputs[] = {0.5, 0.5, 0.5};
  SpringCommand springs[2];
  try {
    outputs_to_springs(outputs, joints, springs);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(),
                 "actuation: 3 outputs and 2 springs for 2 joints (need 2 outputs per joint)");
  }
}

}  // namespace
}  // namespace gaitlab
