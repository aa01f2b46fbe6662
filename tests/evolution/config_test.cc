// The evolution config: the paper's defaults, strict parsing, the resolved round trip.
#include "evolution/config.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gaitlab {
namespace {

std::string error_of(std::string_view text) {
  try {
    parse_config(text, "run.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Config, DefaultsAreThePapers) {
  const EvolutionConfig c = parse_config("", "empty.toml");
  EXPECT_EQ(c.algorithm.name, "simple");
  EXPECT_EQ(c.algorithm.simple.pool, 60);
  EXPECT_EQ(c.algorithm.simple.elite, 20);
  EXPECT_EQ(c.algorithm.simple.mutated, 50);
  EXPECT_FALSE(c.algorithm.simple.crossover);
  EXPECT_EQ(c.algorithm.simple.median_fraction, 0.15);
  EXPECT_EQ(c.fitness.stand_generations, 60);
  EXPECT_EQ(c.fitness.head_height_fraction, 0.9);
  EXPECT_EQ(c.episode.seconds, 40.0);
  EXPECT_EQ(c.network.hidden, std::vector<int>{74});
  EXPECT_EQ(c.network.activation, "sigmoid");
  EXPECT_FALSE(c.network.mirrored);
  EXPECT_FALSE(c.physics.substeps.has_value());
}

TEST(Config, ReadsEveryKey) {
  const EvolutionConfig c = parse_config(R"(
seed = 5
generations = 12
threads = 2
[algorithm]
pool = 8
elite = 2
mutated = 6
sigma = 1      # an integer is a fine float
init_sigma = 0.25
crossover = true
median_fraction = 0.5
[fitness]
stand_generations = 3
head_height_fraction = 0.8
fall_penalty = 2.5
foot_switch_bonus = 3.0
foot_switch_hysteresis = 0.1
foot_switch_min_advance = 0.2
[episode]
seconds = 1.5
state_noise = 0.01
[network]
hidden = [8, 4]
activation = "tanh"
features = "seed26"
mirrored = true
[physics]
control_dt = 0.02
substeps = 4
ground_friction = inf
ground_restitution = 0.1
spring_damping = 0.5
anchoring = true
)",
                                         "full.toml");
  EXPECT_EQ(c.seed, 5u);
  EXPECT_EQ(c.generations, 12);
  EXPECT_EQ(c.threads, 2);
  EXPECT_EQ(c.algorithm.simple.pool, 8);
  EXPECT_EQ(c.algorithm.simple.sigma, 1.0);
  EXPECT_TRUE(c.algorithm.simple.crossover);
  EXPECT_EQ(c.fitness.stand_generations, 3);
  EXPECT_EQ(c.fitness.foot_switch_hysteresis, 0.1);
  EXPECT_EQ(c.fitness.foot_switch_min_advance, 0.2);
  EXPECT_EQ(c.episode.seconds, 1.5);
  EXPECT_EQ(c.network.hidden, (std::vector<int>{8, 4}));
  EXPECT_TRUE(c.network.mirrored);
  EXPECT_EQ(*c.physics.substeps, 4);
  EXPECT_TRUE(std::isinf(*c.physics.ground_friction));
  EXPECT_TRUE(*c.physics.anchoring);

  // The resolved text parses back to the same config, bit for bit.
  const std::string text = to_toml(c);
  const EvolutionConfig back = parse_config(text, "resolved.toml");
  EXPECT_EQ(to_toml(back), text);
  EXPECT_EQ(config_hash(back), config_hash(c));
}

TEST(Config, UnknownKeysNameFileLineAndColumn) {
  EXPECT_EQ(error_of("seed = 1\n[algorithm]\npool = 60\n  sigmaa = 0.1\n"),
            "run.toml:4:3: algorithm.sigmaa: unknown key");
  EXPECT_EQ(error_of("gnerations = 3\n"), "run.toml:1:1: gnerations: unknown key");
  EXPECT_EQ(error_of("[physic]\n"), "run.toml:1:2: physic: unknown key");
}

TEST(Config, WrongTypesAndValuesNameTheKey) {
  EXPECT_EQ(error_of("[algorithm]\npool = 6.5\n"),
            "run.toml:2:8: algorithm.pool: expected an integer");
  EXPECT_EQ(error_of("[algorithm]\nelite = 40\n"),
            "run.toml:2:9: algorithm.elite: must be between 1 and pool / 2");
  EXPECT_EQ(error_of("[episode]\nseconds = -1.0\n"),
            "run.toml:2:11: episode.seconds: must be a finite number > 0");
  EXPECT_EQ(error_of("[network]\nhidden = [74, \"x\"]\n"),
            "run.toml:2:15: network.hidden: expected an array of integers");
  EXPECT_EQ(error_of("algorithm = 3\n"), "run.toml:1:13: algorithm: expected a table [algorithm]");
  EXPECT_NE(error_of("[algorithm\n").find("run.toml:1:"), std::string::npos);
}

TEST(Config, HashIgnoresGenerationsAndThreadsOnly) {
  EvolutionConfig a;
  EvolutionConfig b = a;
  b.generations = 999;
  b.threads = 7;
  EXPECT_EQ(config_hash(a), config_hash(b));
  b.algorithm.simple.sigma = 0.06;
  EXPECT_NE(config_hash(a), config_hash(b));
  b = a;
  b.seed = 2;
  EXPECT_NE(config_hash(a), config_hash(b));
}

TEST(Config, ShippedConfigsParse) {
  const EvolutionConfig paper =
      load_config(std::string(GAITLAB_SOURCE_DIR) + "/evolution/configs/paper.toml");
  // paper.toml spells out the defaults, nothing else.
  EXPECT_EQ(config_hash(paper), config_hash(EvolutionConfig{}));
  EXPECT_EQ(paper.algorithm.simple.pool, 60);
  EXPECT_EQ(paper.episode.seconds, 40.0);
  const EvolutionConfig quick =
      load_config(std::string(GAITLAB_SOURCE_DIR) + "/evolution/configs/quick.toml");
  EXPECT_GT(quick.generations, 0);
}

}  // namespace
}  // namespace gaitlab
