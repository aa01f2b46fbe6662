// The control layer on the real humanoid (robots/models/humanoid.toml, through the loader).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "control/controller.h"
#include "control/controller_file.h"
#include "control/features.h"
#include "control/mirror.h"
#include "robots/loader.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

const RobotDescription& humanoid() {
  static const RobotDescription robot =
      load_robot(GAITLAB_SOURCE_DIR "/robots/models/humanoid.toml");
  return robot;
}

// The name with _l and _r swapped, or the name itself.
std::string partner_name(const std::string& name) {
  if (name.ends_with("_l")) return name.substr(0, name.size() - 2) + "_r";
  if (name.ends_with("_r")) return name.substr(0, name.size() - 2) + "_l";
  return name;
}

State random_state(const RobotDescription& robot, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  State s;
  for (const BodyDesc& b : robot.bodies) {
    BodyState bs;
    bs.x = b.position.x + u(rng);
    bs.y = b.position.y + u(rng);
    bs.angle = b.angle + u(rng);
    bs.vx = u(rng);
    bs.vy = u(rng);
    bs.omega = u(rng);
    s.bodies.push_back(bs);
  }
  s.joints.resize(robot.joints.size());
  for (JointState& j : s.joints) j.angle = u(rng);
  return s;
}

State swapped(const RobotDescription& robot, const State& s) {
  State out = s;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const int partner = robot.find_body(partner_name(robot.bodies[i].name));
    out.bodies[i] = s.bodies[partner];
  }
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const int partner = robot.joints[j].mirror;
    out.joints[j] = s.joints[partner >= 0 ? partner : static_cast<int>(j)];
  }
  return out;
}

TEST(HumanoidControlTest, TwentySixFeaturesAndTheSeedNetwork) {
  const RobotDescription& robot = humanoid();
  EXPECT_EQ(FeatureExtractor(robot).size(), 26);
  const Controller c(robot, ControllerSpec{});
  EXPECT_EQ(c.layer_sizes(), (std::vector<int>{26, 74, 26}));
  EXPECT_EQ(c.parameter_count(), 3948);
}

TEST(HumanoidControlTest, RightJointsAreTheRightOnes) {
  const RobotDescription& robot = humanoid();
  const std::vector<JointMirror> m = mirror_joints(robot);
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const std::string& name = robot.joints[j].name;
    const Side expected = name.ends_with("_r")   ? Side::kRight
                          : name.ends_with("_l") ? Side::kLeft
                                                 : Side::kCentre;
    EXPECT_EQ(m[j].side, expected) << name;
  }
}

TEST(HumanoidControlTest, AtRestTheCentreOfMassHeightIsTheMassWeightedMean) {
  const RobotDescription& robot = humanoid();
  State s;
  double weighted = 0.0;
  for (const BodyDesc& b : robot.bodies) {
    s.bodies.push_back({b.position.x, b.position.y, b.angle});
    weighted += b.mass.mass * to_world(b.mass.center, b.position, b.angle).y;
  }
  s.joints.resize(robot.joints.size());
  std::vector<double> f(26), m(26);
  const FeatureExtractor features(robot);
  features.compute(s, f);
  features.compute_mirrored(s, m);
  EXPECT_NEAR(f[15], weighted / robot.total_mass(), 1e-12);
  // The pose is left/right symmetric, so mirroring changes nothing.
  EXPECT_EQ(f, m);
  // Feet on the ground: their centres are below the ankle (0.07 m).
  EXPECT_GT(f[17], 0.0);
  EXPECT_LT(f[17], 0.07);
}

TEST(HumanoidControlTest, MirroredStateGivesMirroredSprings) {
  const RobotDescription& robot = humanoid();
  Controller c(robot, ControllerSpec{.mirrored = true});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> w(static_cast<std::size_t>(c.parameter_count()));
  for (double& x : w) x = normal(rng);
  c.set_parameters(w);
  for (unsigned seed = 0; seed < 5; ++seed) {
    const State s = random_state(robot, seed);
    std::vector<SpringCommand> a(robot.joints.size()), b(robot.joints.size());
    c.act(s, a);
    c.act(swapped(robot, s), b);
    for (std::size_t j = 0; j < robot.joints.size(); ++j) {
      const int partner = robot.joints[j].mirror;
      if (partner < 0) continue;
      EXPECT_NEAR(b[j].stiffness, a[partner].stiffness, 1e-9) << robot.joints[j].name;
      EXPECT_NEAR(b[j].rest, a[partner].rest, 1e-12) << robot.joints[j].name;
    }
  }
}

TEST(HumanoidControlTest, ControllerFileRoundTripWithTheRealHash) {
  const RobotDescription& robot = humanoid();
  Controller c(robot, ControllerSpec{});
  std::mt19937_64 rng(4);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> w(static_cast<std::size_t>(c.parameter_count()));
  for (double& x : w) x = normal(rng);
  c.set_parameters(w);
  const fs::path p = fs::path(::testing::TempDir()) / "gaitlab_humanoid_controller.toml";
  save_controller(p, make_controller_file(c, robot));
  const ControllerFile loaded = load_controller(p, robot);
  fs::remove(p);
  EXPECT_EQ(loaded.robot_hash, robot.hash);
  ASSERT_EQ(loaded.weights.size(), w.size());
  EXPECT_EQ(std::memcmp(loaded.weights.data(), w.data(), w.size() * sizeof(double)), 0);
}

}  // namespace
}  // namespace gaitlab
