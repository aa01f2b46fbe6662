// [episode] stride: the start pose with the legs apart (control/start_pose.h), the symmetry
// break mirrored control needs on the humanoid, whose legs coincide in the description's pose.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "control/controller.h"
#include "control/start_pose.h"
#include "evolution/config.h"
#include "evolution/episode.h"
#include "evolution/run.h"
#include "evolution/score.h"
#include "physics/geometry.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "tests/support/expect_error.h"
#include "tests/support/files.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";

std::string message_of(std::string_view text) {
  try {
    parse_config(text, "bad.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Stride, ParsesRoundTripsAndIsLeftOutWhenOff) {
  const EvolutionConfig c = parse_config("[episode]\nstride = 0.15\n", "s.toml");
  EXPECT_EQ(c.episode.stride, 0.15);
  EXPECT_EQ(parse_config("[episode]\nstride = -1\n", "s.toml").episode.stride, -1.0);
  const EvolutionConfig back = parse_config(to_toml(c), "back.toml");
  EXPECT_EQ(back.episode.stride, 0.15);
  EXPECT_EQ(to_toml(back), to_toml(c));
  EXPECT_NE(config_hash(c), config_hash(EvolutionConfig{}));
  // Off (the default): the resolved config says so, and the hash (of the values that differ
  // from the defaults) is that of every config from before the option.
  EXPECT_NE(to_toml(EvolutionConfig{}).find("\nstride = 0.0\n"), std::string::npos);
  EXPECT_EQ(config_hash(parse_config("[episode]\nstride = 0.0\n", "s.toml")),
            config_hash(EvolutionConfig{}));
}

TEST(Stride, BadValuesNameFileLineAndKey) {
  EXPECT_NE(message_of("[episode]\nstride = 1.5\n")
                .find("bad.toml:2:10: episode: stride: expected a number from -1 to 1, got 1.5"),
            std::string::npos)
      << message_of("[episode]\nstride = 1.5\n");
  EXPECT_NE(message_of("[episode]\nstride = nan\n")
                .find("episode: stride: expected a number from -1 to 1, got nan"),
            std::string::npos);
  EXPECT_NE(message_of("[episode]\nstride = \"wide\"\n")
                .find("episode: stride: expected a number from -1 to 1, got \"wide\""),
            std::string::npos);
}

TEST(Stride, FindsTheHumanoidsHips) {
  const RobotDescription robot = load_robot(kHumanoid);
  const HipJoints h = find_hips(robot);
  EXPECT_EQ(h.left, robot.find_joint("hip_l"));
  EXPECT_EQ(h.right, robot.find_joint("hip_r"));
  RobotDescription no_feet = robot;
  for (BodyDesc& b : no_feet.bodies) b.role = BodyRole::kNone;
  EXPECT_THROW_MESSAGE(find_hips(no_feet), std::invalid_argument,
                       "robot 'humanoid': a stride needs a body with role 'left_foot'");
  RobotDescription unpaired = robot;
  for (JointDesc& j : unpaired.joints) j.mirror = -1;
  EXPECT_THROW_MESSAGE(find_hips(unpaired), std::invalid_argument,
                       "robot 'humanoid': no hip above the left_foot (a joint with a mirror "
                       "partner on the same parent body)");
}

double joint_angle(const std::vector<BodyState>& pose, const JointDesc& j) {
  const double parent = j.parent == kGround ? 0.0 : pose[static_cast<std::size_t>(j.parent)].angle;
  return pose[static_cast<std::size_t>(j.child)].angle - parent - j.reference_angle;
}

TEST(Stride, StartPoseHasTheHipAnglesAndStandsOnTheGround) {
  const RobotDescription robot = load_robot(kHumanoid);
  const WorldSettings settings = world_settings(EvolutionConfig{}, robot);
  for (double stride : {0.15, -0.3, 0.6}) {
    const std::vector<BodyState> pose = stride_pose(robot, settings, stride);
    ASSERT_EQ(pose.size(), robot.bodies.size());
    for (const JointDesc& j : robot.joints) {
      const double expected = j.name == "hip_l"   ? 0.5 * stride
                              : j.name == "hip_r" ? -0.5 * stride
                                                  : 0.0;
      EXPECT_NEAR(joint_angle(pose, j), expected, 1e-12) << j.name << " stride " << stride;
    }
    // Every joint still holds: both bodies put the anchor at the same world point.
    State s;
    s.bodies = pose;
    for (const JointDesc& j : robot.joints) {
      const Vec2 a = parent_anchor(j, s), b = child_anchor(j, s);
      EXPECT_NEAR(a.x, b.x, 1e-12) << j.name;
      EXPECT_NEAR(a.y, b.y, 1e-12) << j.name;
    }
    // Nothing below the ground, and the lowest point on it.
    double deepest = -1.0;
    for (std::size_t b = 0; b < pose.size(); ++b) {
      const double d = ground_penetration(robot.bodies[b], pose[b], settings);
      EXPECT_LE(d, 1e-12) << robot.bodies[b].name;
      deepest = std::max(deepest, d);
    }
    EXPECT_NEAR(deepest, 0.0, 1e-12);
    // The left foot forward for a positive stride; the trunk upright, only moved vertically.
    const int fl = robot.find_body("foot_l"), fr = robot.find_body("foot_r");
    EXPECT_EQ(pose[fl].x > pose[fr].x, stride > 0.0);
    const int torso = robot.find_body("upper_torso");
    EXPECT_EQ(pose[torso].x, robot.bodies[torso].position.x);
    EXPECT_EQ(pose[torso].angle, robot.bodies[torso].angle);
  }
  EXPECT_THROW_MESSAGE(stride_pose(robot, settings, std::nan("")), std::invalid_argument,
                       "stride: not a finite number");
  RobotDescription stiff = robot;
  stiff.joints[robot.find_joint("hip_r")].lower = -0.05;  // -stride/2 = -0.075 is beyond it
  EXPECT_THROW_MESSAGE(stride_pose(stiff, settings, 0.15), std::invalid_argument,
                       "stride 0.150000: hip_r would start at -0.075000 rad, outside its limits");
  EvolutionConfig c;
  c.episode.stride = 0.15;
  EXPECT_THROW_MESSAGE(
      EpisodeRunner(stiff, "box2d", c), ConfigError,
      "episode.stride: stride 0.150000: hip_r would start at -0.075000 rad, outside its limits");
}

TEST(Stride, TheSimulationStartsThereAndStandsWithOutputsAtOneHalf) {
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig config;
  const WorldSettings settings = world_settings(config, robot);
  Simulation sim(make_backend("box2d"));
  sim.reset(robot, settings, stride_pose(robot, settings, 0.15));
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const std::string& name = robot.joints[j].name;
    const double expected = name == "hip_l" ? 0.075 : name == "hip_r" ? -0.075 : 0.0;
    EXPECT_NEAR(sim.state().joints[j].angle, expected, 1e-6) << name;  // Box2D is float
  }
  // All weights zero: every output sigmoid(0) = 0.5 (rest angle 0, half stiffness). With a
  // stride of up to 0.06 rad the robot pulls its legs together and stays upright (5 s here).
  // From 0.07 rad it tips over backwards after 2-4 s, on every backend: the tilted feet stand
  // on the back foot's toe and the front foot's heel, both ahead of the centre of mass
  // (evolution/README.md).
  Controller controller(robot, config.network);
  controller.set_parameters(std::vector<double>(controller.parameter_count(), 0.0));
  Episode episode(robot, make_backend("box2d"));
  EpisodeSettings options;
  options.seconds = 5.0;
  for (double stride : {0.05, -0.05}) {
    options.stride = stride;
    const EpisodeScore s = score_episode(episode, controller, settings, options);
    EXPECT_FALSE(s.failed) << s.error;
    EXPECT_NEAR(s.upright_s.value(), 5.0, 1e-9) << stride;
    EXPECT_NEAR(s.head_high_s.value(), 5.0, 1e-9) << stride;
    EXPECT_LT(std::abs(s.distance_m), 0.05) << stride;
  }
  options.stride = 0.15;
  EXPECT_LT(score_episode(episode, controller, settings, options).upright_s, 3.0);
}

std::vector<double> wavy_genome(int n) {
  std::vector<double> g(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = 0.05 * std::sin(0.37 * static_cast<double>(i));
  return g;
}

TEST(Stride, BreaksTheMirroredControllersSymmetry) {
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig config;
  config.network.mirrored = true;
  const WorldSettings settings = world_settings(config, robot);
  Controller controller(robot, config.network);
  controller.set_parameters(wavy_genome(controller.parameter_count()));
  Simulation sim(make_backend("box2d"));
  std::vector<SpringCommand> springs(robot.joints.size());
  const auto hips = find_hips(robot);
  sim.reset(robot, settings);
  controller.act(sim.state(), springs);
  EXPECT_EQ(springs[hips.left].rest, springs[hips.right].rest);  // coincident legs: locked
  sim.reset(robot, settings, stride_pose(robot, settings, 0.15));
  controller.act(sim.state(), springs);
  EXPECT_NE(springs[hips.left].rest, springs[hips.right].rest);
}

TEST(Stride, EpisodesAreReproducibleAndDifferFromNoStride) {
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig c;
  c.episode.seconds = 2.0;
  c.network.hidden = {6};
  c.network.mirrored = true;
  EvolutionConfig s = c;
  s.episode.stride = 0.15;
  EpisodeRunner plain(robot, "box2d", c);
  EpisodeRunner stride(robot, "box2d", s);
  const std::vector<double> genome = wavy_genome(stride.parameter_count());
  const EpisodeResult a = stride.run(genome, Stage::kWalk, 3);
  const EpisodeResult b = stride.run(genome, Stage::kWalk, 3);
  ASSERT_FALSE(a.failed) << a.error;
  EXPECT_EQ(a.fitness, b.fitness);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_NE(a.fitness, plain.run(genome, Stage::kWalk, 3).fitness);
  // With pose noise as well: the stride pose tilted, reproducible per seed.
  s.episode.pose_noise = 0.03;
  EpisodeRunner both(robot, "box2d", s);
  const EpisodeResult t = both.run(genome, Stage::kWalk, 3);
  ASSERT_FALSE(t.failed) << t.error;
  EXPECT_EQ(t.fitness, both.run(genome, Stage::kWalk, 3).fitness);
  EXPECT_NE(t.fitness, a.fitness);
}

using ::gaitlab::testing::log_without_wall;
using ::gaitlab::testing::read;

// Two tiny mirrored generations with a stride, at 1 and at 2 threads: identical run folders
// (but wall time), and the stride in the resolved config.
TEST(Stride, TinyRunIsIdenticalForAnyThreadCount) {
  const fs::path root =
      fs::temp_directory_path() / ("gaitlab_stride_" + std::to_string(::getpid()));
  fs::remove_all(root);
  fs::create_directories(root);
  EvolutionConfig c;
  c.algorithm.simple.pool = 6;
  c.algorithm.simple.elite = 2;
  c.algorithm.simple.mutated = 4;
  c.fitness.stand_generations = 1;
  c.episode.seconds = 0.75;
  c.episode.stride = 0.15;
  c.network.hidden = {6};
  c.network.mirrored = true;
  c.generations = 2;
  { std::ofstream(root / "c.toml") << to_toml(c); }
  RunOptions o;
  o.robot = kHumanoid;
  o.backend = "box2d";
  o.config = root / "c.toml";
  std::ostringstream log;
  RunOptions one = o, two = o;
  one.threads = 1;
  one.out = root / "one";
  two.threads = 2;
  two.out = root / "two";
  ASSERT_EQ(run_evolve(one, log), 0) << log.str();
  ASSERT_EQ(run_evolve(two, log), 0) << log.str();
  EXPECT_NE(read(one.out / "config.toml").find("stride = 0.15"), std::string::npos);
  EXPECT_EQ(read(one.out / "best.controller.toml"), read(two.out / "best.controller.toml"));
  EXPECT_EQ(read(one.out / "report.csv"), read(two.out / "report.csv"));
  EXPECT_EQ(log_without_wall(one.out / "log.csv"), log_without_wall(two.out / "log.csv"));
  if (!HasFailure()) fs::remove_all(root);
}

}  // namespace
}  // namespace gaitlab
