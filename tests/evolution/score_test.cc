// score_episode (what `evaluate` prints) on the real humanoid.
#include "evolution/score.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "evolution/config.h"
#include "evolution/episode.h"
#include "physics/registry.h"
#include "robots/loader.h"

namespace gaitlab {
namespace {

const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";

TEST(Score, AnUntrainedNetworkHoldsTheStartPose) {
  // All weights zero: every output is sigmoid(0) = 0.5, which actuation maps to half the
  // stiffness and rest angle 0, the start pose. The humanoid stands still the whole episode.
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig config;
  const WorldSettings settings = world_settings(config, robot);
  Controller controller(robot, config.network);
  controller.set_parameters(std::vector<double>(controller.parameter_count(), 0.0));
  Episode episode(robot, make_backend("box2d"));
  EpisodeSettings options;
  options.seconds = 5.0;
  const EpisodeScore s = score_episode(episode, controller, settings, options);
  EXPECT_FALSE(s.failed) << s.error;
  EXPECT_NEAR(s.seconds, 5.0, 1e-9);
  EXPECT_NEAR(s.upright_s.value(), 5.0, 1e-9);
  EXPECT_NEAR(s.head_high_s.value(), 5.0, 1e-9);
  EXPECT_LT(std::abs(s.distance_m), 0.02);
  EXPECT_LT(std::abs(s.min_x_m), 0.02);
  EXPECT_EQ(s.foot_changes, 0);
  EXPECT_EQ(s.steps, 0);
}

// A 3 s episode of the paper's world, for the tests below.
EvolutionConfig three_seconds(const RobotDescription& robot) {
  EvolutionConfig config;
  config.episode.seconds = 3.0;
  resolve_physics(config, robot);
  return config;
}

// A genome of the config's network that moves the humanoid about (and slides its feet).
std::vector<double> wavy_genome(const RobotDescription& robot, const EvolutionConfig& config) {
  std::vector<double> genome(
      static_cast<std::size_t>(Controller(robot, config.network).parameter_count()));
  for (std::size_t i = 0; i < genome.size(); ++i)
    genome[i] = 0.3 * std::sin(1.7 * static_cast<double>(i) + 0.4);
  return genome;
}

// score_episode of the genome in the config's world on Box2D: what evaluate prints.
EpisodeScore score_of(const RobotDescription& robot, const EvolutionConfig& config,
                      const std::vector<double>& genome) {
  Controller controller(robot, config.network);
  controller.set_parameters(genome);
  Episode episode(robot, make_backend("box2d"), step_terms_config(config.fitness));
  EpisodeSettings options;
  options.seconds = config.episode.seconds;
  return score_episode(episode, controller, world_settings(config, robot), options);
}

TEST(Score, AgreesWithTheEpisodesFitness) {
  // A random genome: the score's figures reproduce the walk and stand fitness of the episode.
  const RobotDescription robot = load_robot(kHumanoid);
  const EvolutionConfig config = three_seconds(robot);
  EpisodeRunner runner(robot, "box2d", config);
  const std::vector<double> genome = wavy_genome(robot, config);
  const EpisodeResult walk = runner.run(genome, Stage::kWalk, 1);
  const EpisodeResult stand = runner.run(genome, Stage::kStand, 1);
  ASSERT_FALSE(walk.failed) << walk.error;

  const EpisodeScore s = score_of(robot, config, genome);
  ASSERT_FALSE(s.failed) << s.error;
  EXPECT_DOUBLE_EQ(s.upright_s.value(), stand.fitness);
  const int low_steps = static_cast<int>(std::lround((s.seconds - s.head_high_s.value()) * 60.0));
  EXPECT_NEAR(walk.fitness,
              s.min_x_m - config.fitness.fall_penalty * low_steps +
                  config.fitness.foot_switch_bonus * s.steps,
              1e-9);
  EXPECT_GE(s.foot_changes, s.steps);
}

TEST(Score, SlipCostIsTheSlipEvaluateReports) {
  // A random genome that slides its feet: the walk fitness with slip_cost c is the one without,
  // less c times the foot slip score_episode (evaluate) measures in the same episode.
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig config = three_seconds(robot);
  const std::vector<double> genome = wavy_genome(robot, config);
  EpisodeRunner plain(robot, "box2d", config);
  const EpisodeResult without = plain.run(genome, Stage::kWalk, 1);
  config.fitness.slip_cost = 2.5;
  EpisodeRunner costed(robot, "box2d", config);
  const EpisodeResult with = costed.run(genome, Stage::kWalk, 1);
  ASSERT_FALSE(with.failed) << with.error;

  const EpisodeScore s = score_of(robot, config, genome);
  ASSERT_GT(s.foot_slip_m, 0.01);  // it does slide: the test can see the cost
  EXPECT_NEAR(with.fitness, without.fitness - 2.5 * s.foot_slip_m, 1e-9);
  // The stand stage does not count it.
  EXPECT_EQ(costed.run(genome, Stage::kStand, 1).fitness,
            plain.run(genome, Stage::kStand, 1).fitness);
}

}  // namespace
}  // namespace gaitlab

namespace gaitlab {
namespace {

// [episode] anchor_force_schedule: the runner's anchored episode of generation g holds the feet
// with that generation's bound, the same episode as a world whose anchor_max_force is it.
TEST(EpisodeRunner, AnchorForceScheduleSetsEachGenerationsAnchors) {
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig config = three_seconds(robot);
  const std::vector<double> genome = wavy_genome(robot, config);
  EvolutionConfig weak = config;  // a world whose anchors hold 20 N
  for (Setting& s : weak.physics) {
    if (s.key == "anchor_max_force") s.value = Value{20.0};
  }
  config.episode.anchor_force_schedule = {{3, 20.0}, {6, std::numeric_limits<double>::infinity()}};
  EpisodeRunner scheduled(robot, make_backend("box2d"), config, true);
  EpisodeRunner firm(robot, make_backend("box2d"), EvolutionConfig(three_seconds(robot)), true);
  EpisodeRunner held_weakly(robot, make_backend("box2d"), weak, true);
  const double at_2 = scheduled.run(genome, Stage::kWalk, 1, {}, 2).fitness;
  const double at_4 = scheduled.run(genome, Stage::kWalk, 1, {}, 4).fitness;
  const double at_9 = scheduled.run(genome, Stage::kWalk, 1, {}, 9).fitness;
  const double firm_fitness = firm.run(genome, Stage::kWalk, 1).fitness;
  EXPECT_EQ(at_2, firm_fitness) << "before the schedule: the world's anchors (no limit)";
  EXPECT_EQ(at_4, held_weakly.run(genome, Stage::kWalk, 1).fitness);
  EXPECT_EQ(at_9, firm_fitness);
  EXPECT_NE(at_4, firm_fitness) << "20 N anchors must let this genome's feet slide";
}

}  // namespace
}  // namespace gaitlab
