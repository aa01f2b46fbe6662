// The evolution config: the paper's defaults, strict parsing, the resolved round trip.
#include "evolution/config.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "physics/ode/ode_options.h"

namespace gaitlab {
namespace {

// The world a config makes for a robot file without [world].
WorldSettings world_of(const EvolutionConfig& c) {
  return world_settings(c, RobotDescription{});
}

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
  EXPECT_EQ(c.algorithm.name, Algorithm::kSimple);
  EXPECT_EQ(c.algorithm.simple.pool, 60);
  EXPECT_EQ(c.algorithm.simple.elite, 20);
  EXPECT_EQ(c.algorithm.simple.mutated, 50);
  EXPECT_FALSE(c.algorithm.simple.crossover);
  EXPECT_EQ(c.algorithm.simple.median_fraction, 0.15);
  EXPECT_EQ(c.fitness.stand_generations, 60);
  EXPECT_EQ(c.fitness.head_height_fraction, 0.9);
  EXPECT_EQ(c.episode.seconds, 40.0);
  EXPECT_EQ(c.network.hidden, std::vector<int>{74});
  EXPECT_EQ(c.network.activation, Activation::kSigmoid);
  EXPECT_FALSE(c.network.mirrored);
  EXPECT_TRUE(c.physics.empty());
  EXPECT_EQ(world_of(c).substeps, WorldSettings{}.substeps);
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
[physics.ode]
solver = "quickstep"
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
  EXPECT_EQ(c.network.activation, Activation::kTanh);
  const WorldSettings w = world_of(c);
  EXPECT_EQ(w.substeps, 4);
  EXPECT_TRUE(std::isinf(w.ground_friction));
  EXPECT_TRUE(w.anchoring.enabled);
  EXPECT_EQ(engine_options(ode_option_schema(), w).solver, OdeStepper::kQuickStep);

  // The resolved text parses back to the same config, bit for bit.
  const std::string text = to_toml(c);
  const EvolutionConfig back = parse_config(text, "resolved.toml");
  EXPECT_EQ(to_toml(back), text);
  EXPECT_EQ(config_hash(back), config_hash(c));
}

TEST(Config, UnknownKeysNameFileLineAndColumn) {
  EXPECT_EQ(error_of("seed = 1\n[algorithm]\npool = 60\n  sigmaa = 0.1\n"),
            "run.toml:4:3: algorithm: sigmaa: unknown key (did you mean 'sigma'?)");
  EXPECT_EQ(error_of("gnerations = 3\n"),
            "run.toml:1:1: gnerations: unknown key (did you mean 'generations'?)");
  EXPECT_EQ(error_of("[physic]\n"), "run.toml:1:2: physic: unknown key (did you mean 'physics'?)");
  EXPECT_EQ(error_of("[physics]\nsubstep = 4\n"),
            "run.toml:2:1: physics: substep: unknown key (did you mean 'substeps'?)");
  EXPECT_EQ(error_of("[physics.odee]\nsolver = \"quickstep\"\n"),
            "run.toml:1:10: physics: odee: unknown key (did you mean 'ode'?)");
  EXPECT_EQ(error_of("[physics.ode]\nsolver = \"fast\"\n"),
            "run.toml:2:10: physics.ode: solver: expected one of \"worldstep\" or "
            "\"quickstep\", got \"fast\"");
}

TEST(Config, WrongTypesAndValuesNameTheKey) {
  EXPECT_EQ(error_of("[algorithm]\npool = 6.5\n"),
            "run.toml:2:8: algorithm: pool: expected an integer from 2 to 100000, got 6.5");
  EXPECT_EQ(error_of("[algorithm]\nelite = 40\n"),
            "run.toml:2:9: algorithm: elite: must be at most pool / 2");
  EXPECT_EQ(error_of("[episode]\nseconds = -1.0\n"),
            "run.toml:2:11: episode: seconds: expected a number > 0 and <= 1e+06, got -1.0");
  EXPECT_EQ(
      error_of("[episode]\naggregate = \"max\"\n"),
      "run.toml:2:13: episode: aggregate: expected one of \"mean\" or \"worst\", got \"max\"");
  EXPECT_EQ(error_of("[network]\nhidden = [74, \"x\"]\n"),
            "run.toml:2:10: network: hidden: expected an array of 0 to 16 integers from 1 to "
            "100000, got \"x\" as element 2");
  EXPECT_EQ(error_of("[physics]\nsubsteps = 0\n"),
            "run.toml:2:12: physics: substeps: expected an integer from 1 to 10000, got 0");
  EXPECT_EQ(error_of("[physics]\nanchor_release_distance = 0.001\n"),
            "run.toml:2:27: physics: anchor_release_distance: must be greater than "
            "anchor_capture_distance, so that an anchor cannot flicker on and off");
  EXPECT_EQ(error_of("[episode]\nanchor_force_schedule = [[0, 30.0], [0, 50.0]]\n"),
            "run.toml:2:25: episode: anchor_force_schedule: generations must rise");
  EXPECT_EQ(error_of("[episode]\nanchor_force_schedule = [[0, 0.0]]\n"),
            "run.toml:2:25: episode: anchor_force_schedule: expected an array of [integer from 0 "
            "to 2147483647, number > 0 (inf allowed)] pairs, got an array as element 1");
  EXPECT_EQ(error_of("algorithm = 3\n"),
            "run.toml:1:13: algorithm: expected a table [algorithm], got an integer");
  EXPECT_NE(error_of("[algorithm\n").find("run.toml:1:"), std::string::npos);
}

// The anchors' force bound of each generation: the world's before the schedule, then each
// pair's from its generation on; the schedule reads and writes back, inf included.
TEST(Config, AnchorForceScheduleGivesEachGenerationsBound) {
  const EvolutionConfig c = parse_config(
      "[episode]\nanchor_force_schedule = [[10, 30.0], [20, 80.0], [30, inf]]\n", "run.toml");
  const std::vector<std::pair<int, double>> expected = {
      {10, 30.0}, {20, 80.0}, {30, std::numeric_limits<double>::infinity()}};
  EXPECT_EQ(c.episode.anchor_force_schedule, expected);
  EXPECT_EQ(anchor_max_force(c.episode, 0, 500.0), 500.0);
  EXPECT_EQ(anchor_max_force(c.episode, 9, 500.0), 500.0);
  EXPECT_EQ(anchor_max_force(c.episode, 10, 500.0), 30.0);
  EXPECT_EQ(anchor_max_force(c.episode, 19, 500.0), 30.0);
  EXPECT_EQ(anchor_max_force(c.episode, 20, 500.0), 80.0);
  EXPECT_TRUE(std::isinf(anchor_max_force(c.episode, 30, 500.0)));
  EXPECT_TRUE(std::isinf(anchor_max_force(c.episode, 1000, 500.0)));
  EXPECT_EQ(anchor_max_force(EvolutionConfig{}.episode, 7, 500.0), 500.0);
  EXPECT_EQ(parse_config(to_toml(c), "again.toml").episode.anchor_force_schedule, expected);
}

// The hash is of the values, not of the text: spelling out a default, reordering keys or
// writing 1 for 1.0 does not change it; a value does.
TEST(Config, HashIsOfTheValues) {
  const EvolutionConfig plain = parse_config("", "a.toml");
  const EvolutionConfig spelled = parse_config(
      "[physics]\nsubsteps = 8\n[episode]\nstride = 0.0\naggregate = \"mean\"\n"
      "[algorithm]\nsigma = 0.05\n",
      "b.toml");
  EXPECT_EQ(config_hash(plain), config_hash(spelled));
  EXPECT_EQ(config_hash(parse_config("[algorithm]\nsigma = 1\n", "c.toml")),
            config_hash(parse_config("[algorithm]\nsigma = 1.0\n", "d.toml")));
  EXPECT_NE(config_hash(plain), config_hash(parse_config("[physics]\nsubsteps = 9\n", "e.toml")));
  EXPECT_NE(config_hash(plain),
            config_hash(parse_config("[physics.ode]\nsolver = \"quickstep\"\n", "f.toml")));
  EXPECT_NE(config_hash(plain),
            config_hash(parse_config("[network]\nactivation = \"tanh\"\n", "g.toml")));
}

// Every key of every table is documented with its default.
TEST(Config, DescribeListsEveryKeyWithItsDefault) {
  const std::string doc = describe_config();
  for (const char* line :
       {"seed = 1  # ", "pool = 60  # ", "substeps = 8  # ", "name = \"simple\"  # ",
        "lambda = 0  # ", "noise_sigma = 0.02  # ", "start_from = \"\"  # ",
        "ode.solver = \"worldstep\"  # ", "box2d.velocity_iterations = 8  # ",
        "bullet.solver_iterations = 10  # ", "aggregate = \"mean\"  # "}) {
    EXPECT_NE(doc.find(line), std::string::npos) << line;
  }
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

TEST(Config, ReadsEachAlgorithmsKeys) {
  const EvolutionConfig cma = parse_config(R"([algorithm]
name = "sep-cmaes"
lambda = 40
mu = 10
step_size = 0.2
c_c = 0.1
c_sigma = 0.2
d_sigma = 2
c_1 = 0.01
c_mu = 0.3
init_sigma = 0.05
median_fraction = 0.5
start_from = "best.controller.toml"
)",
                                           "cma.toml");
  EXPECT_EQ(cma.algorithm.name, Algorithm::kSepCmaes);
  const SepCmaesParams& p = cma.algorithm.sep_cmaes;
  EXPECT_EQ(p.lambda, 40);
  EXPECT_EQ(p.mu, 10);
  EXPECT_EQ(p.step_size, 0.2);
  EXPECT_EQ(p.c_c, 0.1);
  EXPECT_EQ(p.c_sigma, 0.2);
  EXPECT_EQ(p.d_sigma, 2.0);
  EXPECT_EQ(p.c_1, 0.01);
  EXPECT_EQ(p.c_mu, 0.3);
  EXPECT_EQ(p.init_sigma, 0.05);
  EXPECT_EQ(p.median_fraction, 0.5);
  EXPECT_EQ(cma.algorithm.start_from, "best.controller.toml");

  const EvolutionConfig es = parse_config(R"([algorithm]
name = "openai-es"
population = 100
noise_sigma = 0.05
learning_rate = 0.02
weight_decay = 0.0
adam_beta1 = 0.8
adam_beta2 = 0.99
adam_epsilon = 1e-6
init_sigma = 0.2
)",
                                          "es.toml");
  const OpenAiEsParams& q = es.algorithm.openai_es;
  EXPECT_EQ(es.algorithm.name, Algorithm::kOpenAiEs);
  EXPECT_EQ(q.population, 100);
  EXPECT_EQ(q.sigma, 0.05);
  EXPECT_EQ(q.learning_rate, 0.02);
  EXPECT_EQ(q.weight_decay, 0.0);
  EXPECT_EQ(q.beta1, 0.8);
  EXPECT_EQ(q.beta2, 0.99);
  EXPECT_EQ(q.epsilon, 1e-6);
  EXPECT_EQ(q.init_sigma, 0.2);
}

// The literature's defaults: the paper's formulas for sep-CMA-ES (-1 and 0 stand for them),
// the paper's code's values for OpenAI-ES.
TEST(Config, EsDefaultsAreTheLiteratures) {
  const EvolutionConfig c = parse_config("", "empty.toml");
  EXPECT_EQ(c.algorithm.sep_cmaes.lambda, 0);
  EXPECT_EQ(c.algorithm.sep_cmaes.mu, 0);
  EXPECT_EQ(c.algorithm.sep_cmaes.c_c, -1.0);
  EXPECT_EQ(c.algorithm.sep_cmaes.c_mu, -1.0);
  EXPECT_EQ(c.algorithm.openai_es.sigma, 0.02);
  EXPECT_EQ(c.algorithm.openai_es.learning_rate, 0.01);
  EXPECT_EQ(c.algorithm.openai_es.weight_decay, 0.005);
  EXPECT_EQ(c.algorithm.openai_es.beta1, 0.9);
  EXPECT_EQ(c.algorithm.openai_es.beta2, 0.999);
  EXPECT_EQ(c.algorithm.openai_es.epsilon, 1e-8);
  EXPECT_TRUE(c.algorithm.start_from.empty());
}

// A config for one algorithm written with another's keys is refused at the key, whatever the
// order of the keys, with the keys its own name takes.
TEST(Config, AnotherAlgorithmsKeysAreRefused) {
  EXPECT_EQ(error_of("[algorithm]\nname = \"sep-cmaes\"\npool = 30\n"),
            "run.toml:3:8: algorithm: pool: applies only with name = \"simple\"; name = "
            "\"sep-cmaes\" takes lambda, mu, step_size, c_c, c_sigma, d_sigma, c_1, c_mu (and "
            "init_sigma, median_fraction, start_from)");
  EXPECT_EQ(error_of("[algorithm]\nsigma = 0.02\nname = \"openai-es\"\n"),
            "run.toml:2:9: algorithm: sigma: applies only with name = \"simple\"; name = "
            "\"openai-es\" takes population, noise_sigma, learning_rate, weight_decay, "
            "adam_beta1, adam_beta2, adam_epsilon (and init_sigma, median_fraction, start_from)");
  EXPECT_EQ(error_of("[algorithm]\nlambda = 12\n"),
            "run.toml:2:10: algorithm: lambda: applies only with name = \"sep-cmaes\"; name = "
            "\"simple\" takes pool, elite, mutated, sigma, crossover (and init_sigma, "
            "median_fraction, start_from)");
  // Even at its default value: the key says the config was meant for another algorithm.
  EXPECT_EQ(error_of("[algorithm]\nname = \"sep-cmaes\"\npopulation = 60\n"),
            "run.toml:3:14: algorithm: population: applies only with name = \"openai-es\"; name = "
            "\"sep-cmaes\" takes lambda, mu, step_size, c_c, c_sigma, d_sigma, c_1, c_mu (and "
            "init_sigma, median_fraction, start_from)");
}

TEST(Config, EsValuesOutOfRangeNameTheKey) {
  EXPECT_EQ(error_of("[algorithm]\nname = \"openai-es\"\npopulation = 7\n"),
            "run.toml:3:14: algorithm: population: must be even (antithetic pairs)");
  EXPECT_EQ(error_of("[algorithm]\nname = \"sep-cmaes\"\nc_sigma = 1.5\n"),
            "run.toml:3:11: algorithm: c_sigma: must be -1 (the default) or in (0, 1)");
  EXPECT_EQ(error_of("[algorithm]\nname = \"sep-cmaes\"\nlambda = 6\nmu = 7\n"),
            "run.toml:4:6: algorithm: mu: must be at most lambda");
  EXPECT_EQ(error_of("[algorithm]\nname = \"sep-cmaes\"\nc_1 = 0.5\nc_mu = 0.6\n"),
            "run.toml:4:8: algorithm: c_mu: c_1 + c_mu must be at most 1");
  EXPECT_EQ(error_of("[algorithm]\nname = \"cma\"\n"),
            "run.toml:2:8: algorithm: name: expected one of \"simple\", \"sep-cmaes\" or "
            "\"openai-es\", got \"cma\"");
  EXPECT_EQ(error_of("[algorithm]\nstart_from = 3\n"),
            "run.toml:2:14: algorithm: start_from: expected a string, got 3");
}

// The resolved config holds the keys its algorithm uses and no others, and reads back to the
// same config and hash; a simple config's hash does not see the other algorithms' keys.
TEST(Config, ResolvedConfigHoldsOnlyItsAlgorithmsKeys) {
  const EvolutionConfig cma = parse_config(
      "[algorithm]\nname = \"sep-cmaes\"\nlambda = 12\nstart_from = \"../a.toml\"\n", "a.toml");
  const std::string text = to_toml(cma);
  EXPECT_NE(text.find("\nlambda = 12\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nc_mu = -1.0\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\nstart_from = \"../a.toml\"\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\ninit_sigma = 0.1\n"), std::string::npos) << text;
  for (const char* other : {"\npool = ", "\nelite = ", "\nsigma = ", "\npopulation = "}) {
    EXPECT_EQ(text.find(other), std::string::npos) << other;
  }
  const EvolutionConfig back = parse_config(text, "resolved.toml");
  EXPECT_EQ(to_toml(back), text);
  EXPECT_EQ(config_hash(back), config_hash(cma));

  const std::string simple = to_toml(EvolutionConfig{});
  for (const char* key : {"\npool = 60\n", "\nmedian_fraction = 0.15\n", "\nstart_from = \"\"\n"}) {
    EXPECT_NE(simple.find(key), std::string::npos) << key;
  }
  EXPECT_EQ(simple.find("\nlambda = "), std::string::npos);
  EvolutionConfig other = EvolutionConfig{};
  other.algorithm.sep_cmaes.lambda = 40;  // not simple's: no part of its hash
  EXPECT_EQ(config_hash(other), config_hash(EvolutionConfig{}));
  other.algorithm.name = Algorithm::kSepCmaes;
  EXPECT_NE(config_hash(other), config_hash(EvolutionConfig{}));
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
  const EvolutionConfig cma =
      load_config(std::string(GAITLAB_SOURCE_DIR) + "/evolution/configs/sep-cmaes.toml");
  EXPECT_EQ(cma.algorithm.name, Algorithm::kSepCmaes);
  EXPECT_EQ(cma.generations, 300);
  EXPECT_EQ(cma.fitness.stand_generations, 60);
  const EvolutionConfig es =
      load_config(std::string(GAITLAB_SOURCE_DIR) + "/evolution/configs/openai-es.toml");
  EXPECT_EQ(es.algorithm.name, Algorithm::kOpenAiEs);
  EXPECT_EQ(es.generations, 300);
  EXPECT_EQ(es.algorithm.openai_es.population % 2, 0);
}

// Every config of evolution/configs/ (each a campaign variant) reads without error, and the
// walking recipes say what their comments say.
TEST(Config, EveryShippedConfigParses) {
  const std::filesystem::path dir = std::string(GAITLAB_SOURCE_DIR) + "/evolution/configs";
  std::map<std::string, EvolutionConfig> configs;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    SCOPED_TRACE(entry.path().string());
    configs[entry.path().stem().string()] = load_config(entry.path());
  }
  for (const char* name : {"paper", "paper-anchored", "walk", "walk-sep-cmaes", "walk-openai-es",
                           "walk-box2d-bullet"}) {
    EXPECT_EQ(configs.count(name), 1u) << name << ": a default variant of scripts/campaign";
  }
  for (const char* name : {"walk-oscillators", "walk-oscillators-anchoring",
                           "walk-oscillators-engines", "walk-oscillators-bullet"}) {
    const EvolutionConfig& c = configs.at(name);
    EXPECT_TRUE(c.network.mirrored) << name;
    EXPECT_EQ(c.network.clock_period, 1.0) << name;
    EXPECT_EQ(c.algorithm.clock_basis, 4.0) << name;
    EXPECT_TRUE(c.fitness.end_on_fall) << name;
  }
  EXPECT_EQ(configs.at("walk-oscillators-engines").episode.backends,
            (std::vector<std::string>{"box2d", "bullet"}));
}

// The jump objective's keys apply with it alone, and the walk's are refused with it.
TEST(Config, JumpKeysGoWithTheJumpObjective) {
  const EvolutionConfig c = parse_config(
      "[fitness]\nobjective = \"jump\"\njump_height = \"com\"\nlanding_seconds = 2\n", "j.toml");
  EXPECT_EQ(c.fitness.jump_height, JumpHeight::kCenterOfMass);
  EXPECT_EQ(c.fitness.landing_seconds, 2.0);
  EXPECT_EQ(parse_config(to_toml(c), "back.toml").fitness.jump_height, JumpHeight::kCenterOfMass);
  EXPECT_EQ(parse_config("[fitness]\nobjective = \"jump\"\n", "j.toml").fitness.jump_height,
            JumpHeight::kClearance);
  EXPECT_EQ(error_of("[fitness]\njump_height = \"com\"\n"),
            "run.toml:2:15: fitness: jump_height: applies only with objective = \"jump\"");
  EXPECT_EQ(error_of("[fitness]\nobjective = \"jump\"\nend_on_fall = true\n"),
            "run.toml:3:15: fitness: end_on_fall: applies only with objective = \"walk\"");
}

}  // namespace
}  // namespace gaitlab
