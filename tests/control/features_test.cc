#include "control/features.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "control/error.h"
#include "control/mirror.h"
#include "tests/control/test_robot.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/expect_error.h"

namespace gaitlab {
namespace {

using testing::mirror_body;
using testing::test_humanoid;
namespace tb = testing;

// The robot at rest in the description's pose.
State rest_state(const RobotDescription& robot) {
  State s;
  for (const BodyDesc& b : robot.bodies) {
    BodyState bs;
    bs.x = b.position.x;
    bs.y = b.position.y;
    bs.angle = b.angle;
    s.bodies.push_back(bs);
  }
  s.joints.resize(robot.joints.size());
  return s;
}

// Every body and joint moving, seeded.
State random_state(const RobotDescription& robot, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s = rest_state(robot);
  for (BodyState& b : s.bodies) {
    b.x += 0.1 * u(rng);
    b.y += 0.1 * u(rng);
    b.angle = u(rng);
    b.vx = u(rng);
    b.vy = u(rng);
    b.omega = 3.0 * u(rng);
  }
  for (JointState& j : s.joints) {
    j.angle = u(rng);
    j.rate = u(rng);
  }
  return s;
}

// The same instant with left and right swapped: each body and joint takes its partner's state.
State swapped(const RobotDescription& robot, const State& s) {
  State out = s;
  for (std::size_t i = 0; i < s.bodies.size(); ++i) {
    out.bodies[i] = s.bodies[mirror_body(static_cast<int>(i))];
  }
  for (std::size_t j = 0; j < s.joints.size(); ++j) {
    const int m = robot.joints[j].mirror;
    out.joints[j] = s.joints[m >= 0 ? m : static_cast<int>(j)];
  }
  return out;
}

TEST(FeaturesTest, SeedSetHas26FeaturesInTheDocumentedOrder) {
  const RobotDescription robot = test_humanoid();
  const FeatureExtractor f(robot);
  ASSERT_EQ(f.size(), 26);
  const std::vector<std::string> expected = {
      "angle:waist",   "angle:neck",       "angle:nod",        "angle:shoulder_l",
      "angle:elbow_l", "angle:shoulder_r", "angle:elbow_r",    "angle:hip_l",
      "angle:knee_l",  "angle:ankle_l",    "angle:hip_r",      "angle:knee_r",
      "angle:ankle_r", "com_vx",           "com_vy",           "com_y",
      "right_foot_x",  "right_foot_y",     "right_foot_angle", "left_foot_x",
      "left_foot_y",   "left_foot_angle",  "head_x",           "head_y",
      "head_vx",       "head_vy"};
  EXPECT_EQ(f.names(), expected);
  EXPECT_EQ(parse_feature_set(to_string(FeatureSet::kSeed26)), FeatureSet::kSeed26);
  EXPECT_EQ(parse_feature_set("seed27"), std::nullopt);
}

TEST(FeaturesTest, AtRestInTheDescriptionPose) {
  const RobotDescription robot = test_humanoid();
  const FeatureExtractor f(robot);
  std::vector<double> out(26);
  f.compute(rest_state(robot), out);

  double mass = 0.0, mx = 0.0, my = 0.0;
  for (const BodyDesc& b : robot.bodies) {
    mass += b.mass.mass;
    mx += b.mass.mass * (b.position.x + b.mass.center.x);
    my += b.mass.mass * (b.position.y + b.mass.center.y);
  }
  const double com_x = mx / mass;
  const double com_y = my / mass;
  for (int j = 0; j < 13; ++j) EXPECT_EQ(out[j], 0.0) << j;
  EXPECT_EQ(out[13], 0.0);                           // com vx
  EXPECT_EQ(out[14], 0.0);                           // com vy
  EXPECT_NEAR(out[15], com_y, 1e-15);                // com y: the mass-weighted mean
  EXPECT_NEAR(out[16], 0.05 + 0.03 - com_x, 1e-15);  // right foot x, at its centre of mass
  EXPECT_NEAR(out[17], 0.035 - 0.01, 1e-15);         // right foot y
  EXPECT_EQ(out[18], 0.0);                           // right foot angle
  EXPECT_NEAR(out[19], 0.05 + 0.03 - com_x, 1e-15);  // left foot: the same pose
  EXPECT_NEAR(out[20], 0.035 - 0.01, 1e-15);
  EXPECT_EQ(out[21], 0.0);
  EXPECT_NEAR(out[22], 0.02 - com_x, 1e-15);  // head x
  EXPECT_NEAR(out[23], 1.62 + 0.03, 1e-15);   // head y
  EXPECT_EQ(out[24], 0.0);
  EXPECT_EQ(out[25], 0.0);
}

TEST(FeaturesTest, CentresOfMassRotateWithTheBodyAndMoveWithOmega) {
  const RobotDescription robot = test_humanoid();
  const FeatureExtractor f(robot);
  State s = rest_state(robot);
  // Only the head turns a quarter turn and spins; its centre (0.02, 0.03) rotates to
  // (-0.03, 0.02), and moves at omega x r = 2 * (-0.02, -0.03).
  BodyState& head = s.bodies[tb::kHead];
  head.angle = std::numbers::pi / 2;
  head.vx = 0.5;
  head.vy = -0.25;
  head.omega = 2.0;
  std::vector<double> out(26);
  f.compute(s, out);

  const double total = robot.total_mass();
  double mx = 0.0;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const BodyDesc& b = robot.bodies[i];
    const double cx = i == tb::kHead ? -0.03 : b.mass.center.x;
    mx += b.mass.mass * (b.position.x + cx);
  }
  const double com_x = mx / total;
  const double head_vx = 0.5 - 2.0 * 0.02;
  const double head_vy = -0.25 + 2.0 * -0.03;
  EXPECT_NEAR(out[13], 5.0 * head_vx / total, 1e-12);
  EXPECT_NEAR(out[14], 5.0 * head_vy / total, 1e-12);
  EXPECT_NEAR(out[22], 0.0 - 0.03 - com_x, 1e-12);
  EXPECT_NEAR(out[23], 1.62 + 0.02, 1e-12);
  EXPECT_NEAR(out[24], head_vx, 1e-12);
  EXPECT_NEAR(out[25], head_vy, 1e-12);
}

TEST(FeaturesTest, JointAnglesAndFootAnglesComeFromTheState) {
  const RobotDescription robot = test_humanoid();
  const FeatureExtractor f(robot);
  const State s = random_state(robot, 3);
  std::vector<double> out(26);
  f.compute(s, out);
  for (int j = 0; j < 13; ++j) EXPECT_EQ(out[j], s.joints[j].angle) << j;
  EXPECT_EQ(out[18], s.bodies[tb::kFootR].angle);
  EXPECT_EQ(out[21], s.bodies[tb::kFootL].angle);
}

TEST(FeaturesTest, MirroredFeaturesSwapLeftAndRight) {
  const RobotDescription robot = test_humanoid();
  const FeatureExtractor f(robot);
  const State s = random_state(robot, 11);
  std::vector<double> plain(26), mirrored(26);
  f.compute(s, plain);
  f.compute_mirrored(s, mirrored);
  // Joint slots: paired joints take the partner's angle, the centre line keeps its own.
  EXPECT_EQ(mirrored[tb::kWaist], plain[tb::kWaist]);
  EXPECT_EQ(mirrored[tb::kNeckJoint], plain[tb::kNeckJoint]);
  EXPECT_EQ(mirrored[tb::kNod], plain[tb::kNod]);
  EXPECT_EQ(mirrored[tb::kHipR], plain[tb::kHipL]);
  EXPECT_EQ(mirrored[tb::kHipL], plain[tb::kHipR]);
  EXPECT_EQ(mirrored[tb::kAnkleR], plain[tb::kAnkleL]);
  EXPECT_EQ(mirrored[tb::kShoulderL], plain[tb::kShoulderR]);
  // Centre of mass and head unchanged; foot triples traded.
  for (int k : {13, 14, 15, 22, 23, 24, 25}) EXPECT_EQ(mirrored[k], plain[k]) << k;
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(mirrored[16 + k], plain[19 + k]);
    EXPECT_EQ(mirrored[19 + k], plain[16 + k]);
  }
  // And they are the features of the swapped world.
  std::vector<double> of_swapped(26);
  f.compute(swapped(robot, s), of_swapped);
  for (int k = 0; k < 26; ++k) EXPECT_NEAR(of_swapped[k], mirrored[k], 1e-14) << k;
}

TEST(FeaturesTest, ClockIsTheLastTwoAndHalfAPeriodOnWhenMirrored) {
  const RobotDescription robot = test_humanoid();
  const FeatureExtractor f(robot, FeatureSet::kSeed26, 1.2);
  ASSERT_EQ(f.size(), 28);
  EXPECT_EQ(f.names()[26], "clock_sin");
  EXPECT_EQ(f.names()[27], "clock_cos");
  State s = random_state(robot, 3);
  s.time = 0.3;  // a quarter of the period: phase pi / 2
  std::vector<double> plain(28), mirrored(28), seed(26);
  f.compute(s, plain);
  f.compute_mirrored(s, mirrored);
  EXPECT_NEAR(plain[26], 1.0, 1e-15);
  EXPECT_NEAR(plain[27], 0.0, 1e-15);
  EXPECT_EQ(mirrored[26], -plain[26]);
  EXPECT_EQ(mirrored[27], -plain[27]);
  // The features before it are the seed set's, untouched.
  FeatureExtractor(robot).compute(s, seed);
  EXPECT_EQ(std::vector<double>(plain.begin(), plain.begin() + 26), seed);
  // The same world half a period later: the plain clock is what the mirrored one was.
  s.time = 0.9;
  std::vector<double> later(28);
  f.compute(s, later);
  EXPECT_NEAR(later[26], mirrored[26], 1e-15);
  EXPECT_NEAR(later[27], mirrored[27], 1e-15);
  EXPECT_THROW_MESSAGE(FeatureExtractor(robot, FeatureSet::kSeed26, -1.0), ControllerError,
                       "robot 'test_humanoid' (test_robot.h): clock period -1 s: must be 0 (no "
                       "clock) or a positive number of seconds");
}

TEST(FeaturesTest, ComputeDoesNotAllocate) {
  const RobotDescription robot = test_humanoid();
  const FeatureExtractor f(robot);
  const State s = random_state(robot, 5);
  std::vector<double> out(26);
  tb::AllocationCounter counter;
  f.compute(s, out);
  f.compute_mirrored(s, out);
  EXPECT_EQ(counter.count(), 0u);
}

TEST(FeaturesTest, FixedBodiesDoNotCountTowardsTheCentreOfMass) {
  RobotDescription robot = test_humanoid();
  robot.bodies.push_back(tb::make_body("wall", {5.0, 5.0}, 1000.0));
  robot.bodies.back().fixed = true;
  const FeatureExtractor f(robot);
  std::vector<double> with_wall(26), without(26);
  f.compute(rest_state(robot), with_wall);
  FeatureExtractor(test_humanoid()).compute(rest_state(test_humanoid()), without);
  EXPECT_EQ(with_wall, without);
}

TEST(FeaturesTest, MissingRoleIsNamed) {
  for (const auto& [body, role] : {std::pair{tb::kHead, "head"}, std::pair{tb::kFootL, "left_foot"},
                                   std::pair{tb::kFootR, "right_foot"}}) {
    RobotDescription robot = test_humanoid();
    robot.bodies[body].role = BodyRole::kNone;
    try {
      FeatureExtractor f(robot);
      FAIL() << role;
    } catch (const ControllerError& e) {
      EXPECT_EQ(std::string(e.what()),
                std::string("robot 'test_humanoid' (test_robot.h): feature set 'seed26' needs a "
                            "body with role '") +
                    role + "', and none has it");
    }
  }
}

// A panel with a wheel on an axle without limits, and no roles: the seed paper's wheel robot.
RobotDescription wheel_robot() {
  RobotDescription robot;
  robot.name = "wheel";
  robot.bodies.push_back(tb::make_body("panel", {-0.4, 0.08}, 2.0));
  robot.bodies.push_back(tb::make_body("wheel", {0.0, 0.15}, 1.0, {0.0, 0.01}));
  robot.joints.push_back(tb::make_joint("axle", 0, 1, {0.0, 0.15}, -180, 180, 100.0, false));
  return robot;
}

TEST(FeaturesTest, TheBodiesSetNeedsNoRolesAndTurnsUnlimitedAnglesIntoSinAndCos) {
  const RobotDescription robot = wheel_robot();
  EXPECT_THROW(FeatureExtractor(robot, FeatureSet::kSeed26), ControllerError);  // needs roles
  const FeatureExtractor f(robot, FeatureSet::kBodies);
  EXPECT_EQ(f.names(),
            (std::vector<std::string>{"sin:axle", "cos:axle", "rate:axle", "com_vx", "com_vy",
                                      "com_y", "sin:panel", "cos:panel", "omega:panel", "y:panel",
                                      "sin:wheel", "cos:wheel", "omega:wheel", "y:wheel"}));
  State s = rest_state(robot);
  s.joints[0] = {7.0, -2.0};  // more than a turn
  s.bodies[0].vx = 0.3;
  s.bodies[1].vx = 0.6;
  s.bodies[1].angle = 7.0;
  s.bodies[1].omega = -2.0;
  std::vector<double> out(static_cast<std::size_t>(f.size()));
  f.compute(s, out);
  EXPECT_DOUBLE_EQ(out[0], std::sin(7.0));
  EXPECT_DOUBLE_EQ(out[1], std::cos(7.0));
  EXPECT_EQ(out[2], -2.0);
  // The wheel's centre of mass is 1 cm off its origin, turned by 7 rad and moving with omega.
  const double cy = 0.01 * std::cos(7.0);
  EXPECT_NEAR(out[3], (2.0 * 0.3 + 1.0 * (0.6 - (-2.0) * cy)) / 3.0, 1e-15);
  EXPECT_NEAR(out[5], (2.0 * 0.08 + 1.0 * (0.15 + cy)) / 3.0, 1e-15);
  EXPECT_EQ(out[6], 0.0);  // the panel's angle 0
  EXPECT_EQ(out[7], 1.0);
  EXPECT_DOUBLE_EQ(out[10], std::sin(7.0));
  EXPECT_EQ(out[12], -2.0);
  EXPECT_NEAR(out[13], 0.15 + cy, 1e-15);
  EXPECT_THROW_MESSAGE(f.compute_mirrored(s, out), ControllerError,
                       "feature set 'bodies' has no mirrored form");
}

TEST(FeaturesTest, TheBodiesSetOfTheHumanoid) {
  // 12 limited joints (angle, rate), the neck without limits (sin, cos, rate), the centre of
  // mass, 14 bodies (sin, cos, omega, y).
  EXPECT_EQ(FeatureExtractor(test_humanoid(), FeatureSet::kBodies).size(), 12 * 2 + 3 + 3 + 14 * 4);
}

TEST(FeaturesTest, StateOfAnotherShapeIsAnError) {
  const RobotDescription robot = test_humanoid();
  const FeatureExtractor f(robot);
  State s = rest_state(robot);
  s.bodies.pop_back();
  std::vector<double> out(26);
  try {
    f.compute(s, out);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(), "features: the State has 13 bodies and 13 joints, the robot 14 and 13");
  }
  std::vector<double> small(25);
  try {
    f.compute(rest_state(robot), small);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(), "features: output has 25 values, expected 26");
  }
}

TEST(MirrorTest, SidesComeFromTheFeetThenTheNamesThenTheOrder) {
  const RobotDescription robot = test_humanoid();
  const std::vector<JointMirror> m = mirror_joints(robot);
  EXPECT_EQ(m[tb::kWaist].side, Side::kCentre);
  EXPECT_EQ(m[tb::kWaist].partner, -1);
  EXPECT_EQ(m[tb::kNod].side, Side::kCentre);
  // Legs: from the right foot's chain, although the left joints are listed first.
  EXPECT_EQ(m[tb::kHipR].side, Side::kRight);
  EXPECT_EQ(m[tb::kHipL].side, Side::kLeft);
  EXPECT_EQ(m[tb::kHipL].partner, tb::kHipR);
  EXPECT_EQ(m[tb::kKneeR].side, Side::kRight);
  EXPECT_EQ(m[tb::kAnkleR].side, Side::kRight);
  // Arms: from the names.
  EXPECT_EQ(m[tb::kShoulderR].side, Side::kRight);
  EXPECT_EQ(m[tb::kElbowL].side, Side::kLeft);

  // With names that say nothing, and no feet on the arms, the first listed is "right".
  RobotDescription anonymous = test_humanoid();
  anonymous.joints[tb::kShoulderL].name = "shoulder_a";
  anonymous.joints[tb::kShoulderR].name = "shoulder_b";
  const std::vector<JointMirror> a = mirror_joints(anonymous);
  EXPECT_EQ(a[tb::kShoulderL].side, Side::kRight);
  EXPECT_EQ(a[tb::kShoulderR].side, Side::kLeft);
  EXPECT_EQ(a[tb::kHipR].side, Side::kRight);  // still from the feet
}

TEST(MirrorTest, BrokenLinksAreErrors) {
  RobotDescription robot = test_humanoid();
  robot.joints[tb::kWaist].mirror = tb::kNod;
  try {
    mirror_joints(robot);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(),
                 "robot 'test_humanoid' (test_robot.h): joint 'waist' names 'nod' as its mirror "
                 "partner, but not the other way round");
  }
  robot.joints[tb::kWaist].mirror = 40;
  EXPECT_THROW_MESSAGE(
      mirror_joints(robot), ControllerError,
      "robot 'test_humanoid' (test_robot.h): joint 'waist' has mirror index 40, not a joint");
  robot.joints[tb::kWaist].mirror = tb::kWaist;
  EXPECT_THROW_MESSAGE(
      mirror_joints(robot), ControllerError,
      "robot 'test_humanoid' (test_robot.h): joint 'waist' is its own mirror partner");
}

}  // namespace
}  // namespace gaitlab
