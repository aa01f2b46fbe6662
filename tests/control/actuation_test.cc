#include "control/actuation.h"

#include <gtest/gtest.h>

#include <algorithm>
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

TEST(ActuationTest, MapsOutputsPiecewiseLinearlyAroundTheNeutralAngle) {
  // Joint 0 has limits [-0.5, 1.5]: [0, 0.5] -> [-0.5, 0], [0.5, 1] -> [0, 1.5].
  const std::vector<JointDesc> joints = two_joints();
  const double outputs[] = {0.25, 0.75, 0.5, 0.5};
  SpringCommand springs[2];
  outputs_to_springs(outputs, joints, springs);
  EXPECT_DOUBLE_EQ(springs[0].stiffness, 200.0);
  EXPECT_DOUBLE_EQ(springs[0].rest, 0.5 * 1.5);
  EXPECT_DOUBLE_EQ(springs[1].stiffness, 50.0);
  EXPECT_EQ(springs[1].rest, 0.0);
  const double lower_half[] = {0.5, 0.25, 0.1, 0.25};
  outputs_to_springs(lower_half, joints, springs);
  EXPECT_DOUBLE_EQ(springs[0].stiffness, 400.0);
  EXPECT_DOUBLE_EQ(springs[0].rest, -0.5 * 0.5);
  EXPECT_DOUBLE_EQ(springs[1].stiffness, 10.0);
  EXPECT_DOUBLE_EQ(springs[1].rest, -0.5 * std::numbers::pi);  // unlimited: still linear
}

TEST(ActuationTest, HalfIsExactlyTheNeutralAngle) {
  // 0.5 is the start pose's angle 0 when the limits contain it, else the nearer limit.
  std::vector<JointDesc> joints(3);
  for (JointDesc& j : joints) j.limited = true;
  joints[0].lower = -2.5307274153917776;  // the humanoid's knee: [-145 deg, 0]
  joints[0].upper = 0.0;
  joints[1].lower = 0.1;  // limits above 0: neutral 0.1
  joints[1].upper = 0.3;
  joints[2].lower = -0.4;  // limits below 0: neutral -0.2
  joints[2].upper = -0.2;
  const double outputs[] = {1.0, 0.5, 1.0, 0.5, 1.0, 0.5};
  SpringCommand springs[3];
  outputs_to_springs(outputs, joints, springs);
  EXPECT_EQ(springs[0].rest, 0.0);
  EXPECT_EQ(springs[1].rest, 0.1);
  EXPECT_EQ(springs[2].rest, -0.2);
  const double quarters[] = {1.0, 0.25, 1.0, 0.75, 1.0, 0.25};
  outputs_to_springs(quarters, joints, springs);
  EXPECT_DOUBLE_EQ(springs[0].rest, -0.5 * 2.5307274153917776);
  EXPECT_DOUBLE_EQ(springs[1].rest, 0.2);
  EXPECT_DOUBLE_EQ(springs[2].rest, -0.3);
  const double upper_quarter[] = {1.0, 0.75, 1.0, 0.25, 1.0, 0.75};
  outputs_to_springs(upper_quarter, joints, springs);
  EXPECT_EQ(springs[0].rest, 0.0);  // the knee's upper limit is its neutral angle
  EXPECT_EQ(springs[1].rest, 0.1);  // the lower half maps onto [0.1, 0.1]
  EXPECT_EQ(springs[2].rest, -0.2);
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

TEST(ActuationTest, RestAngleNeverLeavesTheLimitsAndNeverDecreases) {
  // The products can round past a limit (or past the neutral angle) for o near 0, 0.5 or 1;
  // they must not, and r must not decrease as o grows.
  for (const auto& [lower, upper] :
       {std::pair{-0.7853981633974483, 0.5235987755982988}, std::pair{-2.6179938779914944, 0.0},
        std::pair{0.1, 0.30000000000000004}, std::pair{-0.30000000000000004, -0.1},
        std::pair{-0.8726646259971648, 0.3490658503988659}}) {
    JointDesc joint;
    joint.limited = true;
    joint.lower = lower;
    joint.upper = upper;
    const double neutral = std::clamp(0.0, lower, upper);
    const std::vector<JointDesc> joints = {joint};
    auto rest = [&](double o) {
      const double outputs[] = {1.0, o};
      SpringCommand spring[1];
      outputs_to_springs(outputs, joints, spring);
      return spring[0].rest;
    };
    for (const double start : {0.0, 0.5, 1.0}) {
      for (const double toward : {0.0, 1.0}) {
        if (start == toward) continue;
        double o = start;
        double previous = rest(o);
        for (int i = 0; i < 20000; ++i) {
          o = std::nextafter(o, toward);
          const double r = rest(o);
          ASSERT_LE(r, upper) << o;
          ASSERT_GE(r, lower) << o;
          if (o < 0.5) {
            ASSERT_LE(r, neutral) << o;
          } else if (o > 0.5) {
            ASSERT_GE(r, neutral) << o;
          }
          if (toward > start) {
            ASSERT_GE(r, previous) << o;
          } else {
            ASSERT_LE(r, previous) << o;
          }
          previous = r;
        }
      }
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
  // 0.5 everywhere: half the stiffness and the start pose (every humanoid joint's limits
  // contain 0), the springs that hold the humanoid standing.
  std::fill(outputs.begin(), outputs.end(), 0.5);
  outputs_to_springs(outputs, robot, springs);
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    EXPECT_EQ(springs[j].stiffness, 0.5 * robot.joints[j].max_stiffness);
    EXPECT_EQ(springs[j].rest, 0.0) << robot.joints[j].name;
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

// A passive prismatic joint takes no outputs and keeps its spring; an actuated one takes two,
// in its place among the driven joints, its rest position mapped onto its limits in metres.
TEST(ActuationTest, PrismaticJointsArePassiveUnlessActuated) {
  std::vector<JointDesc> joints = two_joints();
  JointDesc passive;
  passive.name = "shock";
  passive.type = JointType::kPrismatic;
  JointDesc actuated = passive;
  actuated.name = "leg";
  actuated.actuated = true;
  actuated.limited = true;
  actuated.lower = -0.04;
  actuated.upper = 0.02;
  actuated.max_stiffness = 20000.0;
  joints.insert(joints.begin() + 1, passive);
  joints.push_back(actuated);
  // revolute, passive prismatic, revolute, actuated prismatic: three driven joints.
  const double outputs[] = {0.0, 0.0, 1.0, 1.0, 0.5, 1.0};
  SpringCommand springs[4];
  springs[1] = {123.0, 0.004};  // left alone
  outputs_to_springs(outputs, joints, springs);
  EXPECT_EQ(springs[0].stiffness, 0.0);
  EXPECT_EQ(springs[1].stiffness, 123.0);
  EXPECT_EQ(springs[1].rest, 0.004);
  EXPECT_EQ(springs[2].stiffness, joints[2].max_stiffness);
  EXPECT_EQ(springs[2].rest, std::numbers::pi);  // unlimited: the upper end of [-pi, pi]
  EXPECT_EQ(springs[3].stiffness, 10000.0);
  EXPECT_EQ(springs[3].rest, 0.02);
  try {
    const double four[] = {0.5, 0.5, 0.5, 0.5};
    outputs_to_springs(four, joints, springs);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(),
                 "actuation: 4 outputs and 4 springs for 4 joints, 3 driven (need 2 outputs per "
                 "driven joint)");
  }
}

}  // namespace
}  // namespace gaitlab
