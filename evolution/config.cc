#include "evolution/config.h"

#include <cmath>

#include "control/episode_schema.h"
#include "control/features.h"
#include "control/network.h"
#include "physics/physics_table.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "util/config_errors.h"
#include "util/random.h"
#include "util/thread_pool.h"
#include "util/toml_table.h"

namespace gaitlab {

namespace {

// The top level's own keys (the tables are read by their schemas).
struct RunKeys {
  std::uint64_t seed = 1;
  int generations = 300;
  int threads = 0;
};

Schema<RunKeys> make_run_schema() {
  Schema<RunKeys> s("");
  s.integer("seed", &RunKeys::seed, 0, std::numeric_limits<std::int64_t>::max(),
            "the run seed: every random draw derives from it (util/random.h)");
  s.integer("generations", &RunKeys::generations, 0, kMaxGenerations,
            "generations to run (gaitlab's choice: the paper does not say)");
  s.integer("threads", &RunKeys::threads, 0, kMaxThreads,
            "worker threads, 0 = all cores; the result "
            "does not depend on it");
  return s;
}

// The names of [algorithm] name, and the keys of each algorithm's own (the rest apply to all).
const std::vector<std::pair<std::string, Algorithm>> kAlgorithmNames = {
    {"simple", Algorithm::kSimple},
    {"sep-cmaes", Algorithm::kSepCmaes},
    {"openai-es", Algorithm::kOpenAiEs}};
const std::vector<std::string> kSimpleKeys = {"pool", "elite", "mutated", "sigma", "crossover"};
const std::vector<std::string> kSepCmaesKeys = {"lambda",  "mu",      "step_size", "c_c",
                                                "c_sigma", "d_sigma", "c_1",       "c_mu"};
const std::vector<std::string> kOpenAiEsKeys = {"population",   "noise_sigma", "learning_rate",
                                                "weight_decay", "adam_beta1",  "adam_beta2",
                                                "adam_epsilon"};

const std::vector<std::string>& own_keys(Algorithm a) {
  switch (a) {
    case Algorithm::kSepCmaes:
      return kSepCmaesKeys;
    case Algorithm::kOpenAiEs:
      return kOpenAiEsKeys;
    case Algorithm::kSimple:
      break;
  }
  return kSimpleKeys;
}

// The keys of `owner` apply only with name = owner; else this says which keys the config's
// name takes.
Schema<AlgorithmConfig>::Rule only_with(Algorithm owner) {
  return [owner](const AlgorithmConfig& a) -> std::string {
    if (a.name == owner) return "";
    std::string keys;
    for (const std::string& k : own_keys(a.name)) keys += (keys.empty() ? "" : ", ") + k;
    return "applies only with name = \"" + std::string(to_string(owner)) + "\"; name = \"" +
           std::string(to_string(a.name)) + "\" takes " + keys +
           " (and init_sigma, median_fraction, start_from)";
  };
}

// A learning rate that may be -1, the default: "" when it is -1 or in its interval.
std::string rate_check(double v, bool zero_ok, bool one_ok) {
  if (v == -1.0) return "";
  const bool ok = (zero_ok ? v >= 0.0 : v > 0.0) && (one_ok ? v <= 1.0 : v < 1.0);
  if (ok) return "";
  return std::string("must be -1 (the default) or in ") + (zero_ok ? "[0" : "(0") + ", 1" +
         (one_ok ? "]" : ")");
}

void add_shared_keys(Schema<AlgorithmConfig>& s) {
  using A = AlgorithmConfig;
  s.choice("name", &A::name, kAlgorithmNames,
           "the optimizer: \"simple\" (the seed paper's), \"sep-cmaes\" (Ros & Hansen 2008), "
           "\"openai-es\" (Salimans et al. 2017)");
  s.text("start_from", &A::start_from,
         "a controller file to start from (relative to this file's folder); \"\" = none, "
         "N(0, init_sigma)");
  s.real("clock_basis", &A::clock_basis, Range::between(0.0, 100.0),
         "with a network clock and no start_from: > 0 starts from a bank of oscillators, hidden "
         "unit i = sigmoid(G sin(phase + 2 pi i / H)) for G this value, every other weight 0 "
         "(evolution/start_genome.h); 0 = N(0, init_sigma)");
}

void add_simple_keys(Schema<AlgorithmConfig>& s) {
  using A = AlgorithmConfig;
  s.integer(
      "pool", [](A& a) -> int& { return a.simple.pool; }, 2, 100000,
      "simple: genomes per generation");
  s.integer(
      "elite", [](A& a) -> int& { return a.simple.elite; }, 1, 100000,
      "simple: the best `elite` are copied over the worst `elite`");
  s.integer(
      "mutated", [](A& a) -> int& { return a.simple.mutated; }, 0, 100000,
      "simple: the lowest-ranked `mutated` (the clones among them) get noise");
  s.real(
      "sigma", [](A& a) -> double& { return a.simple.sigma; }, Range::at_least(0.0),
      "simple: standard deviation of the mutation noise, per weight");
  FieldSpec init = spec("init_sigma", FieldKind::kReal,
                        "standard deviation of the initial weights (simple: of the pool; the ES "
                        "optimizers: of the initial mean)");
  init.range = Range::at_least(0.0);
  s.field(
      init, [](const A& a) { return Value{a.simple.init_sigma}; },
      [](A& a, const Value& v) {
        const double x = std::get<double>(v.v);
        a.simple.init_sigma = a.sep_cmaes.init_sigma = a.openai_es.init_sigma = x;
      });
  s.flag(
      "crossover", [](A& a) -> bool& { return a.simple.crossover; },
      "simple: clones become uniform-crossover children of two elite genomes");
  FieldSpec median = spec("median_fraction", FieldKind::kReal,
                          "the reported per-weight median is over this top fraction");
  median.range = {0.0, 1.0, true, false};
  s.field(
      median, [](const A& a) { return Value{a.simple.median_fraction}; },
      [](A& a, const Value& v) {
        const double x = std::get<double>(v.v);
        a.simple.median_fraction = a.sep_cmaes.median_fraction = a.openai_es.median_fraction = x;
      });
  s.rule({"elite", "pool"}, [](const A& a) {
    return a.simple.elite <= a.simple.pool / 2 ? "" : std::string("must be at most pool / 2");
  });
  s.rule({"mutated", "pool"}, [](const A& a) {
    return a.simple.mutated <= a.simple.pool ? "" : std::string("must be at most pool");
  });
  s.only_if(kSimpleKeys, only_with(Algorithm::kSimple));
}

void add_sep_cmaes_keys(Schema<AlgorithmConfig>& s) {
  using A = AlgorithmConfig;
  s.integer(
      "lambda", [](A& a) -> int& { return a.sep_cmaes.lambda; }, 0, 100000,
      "sep-cmaes: samples per generation; 0 = 4 + floor(3 ln n) (28 for 3948 weights)");
  s.integer(
      "mu", [](A& a) -> int& { return a.sep_cmaes.mu; }, 0, 100000,
      "sep-cmaes: parents, the best mu recombined with log weights; 0 = floor(lambda / 2)");
  s.real(
      "step_size", [](A& a) -> double& { return a.sep_cmaes.step_size; }, Range::positive(),
      "sep-cmaes: the initial step size sigma, per weight (gaitlab's choice: simple's sigma)");
  const auto rate = [&s](const char* key, double SepCmaesParams::*m, const char* doc) {
    s.real(
        key, [m](A& a) -> double& { return a.sep_cmaes.*m; }, Range::at_least(-1.0), doc);
  };
  rate("c_c", &SepCmaesParams::c_c,
       "sep-cmaes: cumulation of the C path, in (0, 1]; -1 = 4 / (n + 4)");
  rate("c_sigma", &SepCmaesParams::c_sigma,
       "sep-cmaes: cumulation of the sigma path, in (0, 1); -1 = (mu_eff + 2) / (n + mu_eff + 3)");
  rate("d_sigma", &SepCmaesParams::d_sigma,
       "sep-cmaes: damping of sigma, > 0; -1 = 1 + 2 max(0, sqrt((mu_eff - 1) / (n + 1)) - 1) + "
       "c_sigma");
  rate("c_1", &SepCmaesParams::c_1,
       "sep-cmaes: rank-one rate, in [0, 1]; -1 = (n + 2) / 3 c_cov / mu_eff (sep_cmaes.h)");
  rate("c_mu", &SepCmaesParams::c_mu,
       "sep-cmaes: rank-mu rate, in [0, 1], c_1 + c_mu <= 1; -1 = (n + 2) / 3 c_cov (1 - 1 / "
       "mu_eff)");
  s.rule({"mu", "lambda"}, [](const A& a) {
    const SepCmaesParams& p = a.sep_cmaes;
    if (p.lambda == 1) return std::string("must be 0 (the default) or at least 2");
    return p.lambda == 0 || p.mu <= p.lambda ? "" : std::string("must be at most lambda");
  });
  s.rule({"c_c"}, [](const A& a) { return rate_check(a.sep_cmaes.c_c, false, true); });
  s.rule({"c_sigma"}, [](const A& a) { return rate_check(a.sep_cmaes.c_sigma, false, false); });
  s.rule({"d_sigma"}, [](const A& a) {
    const double d = a.sep_cmaes.d_sigma;
    return d == -1.0 || d > 0.0 ? "" : std::string("must be -1 (the default) or > 0");
  });
  s.rule({"c_1"}, [](const A& a) { return rate_check(a.sep_cmaes.c_1, true, true); });
  s.rule({"c_mu"}, [](const A& a) { return rate_check(a.sep_cmaes.c_mu, true, true); });
  s.rule({"c_mu", "c_1"}, [](const A& a) {
    const SepCmaesParams& p = a.sep_cmaes;
    return p.c_1 == -1.0 || p.c_mu == -1.0 || p.c_1 + p.c_mu <= 1.0
               ? ""
               : std::string("c_1 + c_mu must be at most 1");
  });
  s.only_if(kSepCmaesKeys, only_with(Algorithm::kSepCmaes));
}

void add_openai_es_keys(Schema<AlgorithmConfig>& s) {
  using A = AlgorithmConfig;
  s.integer(
      "population", [](A& a) -> int& { return a.openai_es.population; }, 2, 100000,
      "openai-es: samples per generation, even: population / 2 antithetic pairs");
  s.real(
      "noise_sigma", [](A& a) -> double& { return a.openai_es.sigma; }, Range::positive(),
      "openai-es: standard deviation of the perturbations, fixed (the paper's 0.02)");
  s.real(
      "learning_rate", [](A& a) -> double& { return a.openai_es.learning_rate; },
      Range::at_least(0.0), "openai-es: Adam's step size (the paper's 0.01)");
  s.real(
      "weight_decay", [](A& a) -> double& { return a.openai_es.weight_decay; },
      Range::at_least(0.0), "openai-es: L2 coefficient (the paper's 0.005)");
  s.real(
      "adam_beta1", [](A& a) -> double& { return a.openai_es.beta1; }, {0.0, 1.0, false, true},
      "openai-es: Adam's first-moment decay");
  s.real(
      "adam_beta2", [](A& a) -> double& { return a.openai_es.beta2; }, {0.0, 1.0, false, true},
      "openai-es: Adam's second-moment decay");
  s.real(
      "adam_epsilon", [](A& a) -> double& { return a.openai_es.epsilon; }, Range::positive(),
      "openai-es: Adam's epsilon");
  s.rule({"population"}, [](const A& a) {
    return a.openai_es.population % 2 == 0 ? "" : std::string("must be even (antithetic pairs)");
  });
  s.only_if(kOpenAiEsKeys, only_with(Algorithm::kOpenAiEs));
}

Schema<AlgorithmConfig> make_algorithm_schema() {
  Schema<AlgorithmConfig> s("algorithm");
  add_shared_keys(s);
  add_simple_keys(s);
  add_sep_cmaes_keys(s);
  add_openai_es_keys(s);
  return s;
}

Schema<FitnessConfig> make_fitness_schema() {
  using F = FitnessConfig;
  Schema<F> s("fitness");
  s.choice("objective", &F::objective,
           std::vector<std::pair<std::string, Objective>>{{"walk", Objective::kWalk},
                                                          {"jump", Objective::kJump}},
           "what the stage after the stand stage rewards: the walk (the paper's), or a jump "
           "(the height the robot's lowest point reaches, landed with the head high)");
  s.integer("stand_generations", &F::stand_generations, 0, std::numeric_limits<int>::max(),
            "generations 0 .. this-1 use the stand fitness (the paper's 60)");
  s.real("head_height_fraction", &F::head_height_fraction, {0.0, 1.0, true, false},
         "the head is low below this fraction of its start height (the paper's 90%)");
  s.real("fall_penalty", &F::fall_penalty, Range::at_least(0.0),
         "walk stage: subtracted per control step with the head low");
  s.real("foot_switch_bonus", &F::foot_switch_bonus, Range::at_least(0.0),
         "walk stage: added per step (a change of the front foot that advances it)");
  s.real("foot_switch_hysteresis", &F::foot_switch_hysteresis, Range::at_least(0.0),
         "m, the feet must be this far apart for the front foot to change");
  s.real("foot_switch_min_advance", &F::foot_switch_min_advance, Range::at_least(0.0),
         "m, a change is a step only if the new front foot is this far past the last step's");
  s.choice("progress", &F::progress,
           std::vector<std::pair<std::string, Progress>>{{"min_x", Progress::kMinX},
                                                         {"planted", Progress::kPlanted}},
           "walk stage progress: the least x of any body (the paper's), or the centre of "
           "mass's advance counted only while a foot is planted and not sliding");
  s.real("planted_speed", &F::planted_speed, Range::positive(),
         "m/s, a foot on the ground whose lowest contact moves slower than this is planted");
  s.real("airborne_penalty", &F::airborne_penalty, Range::at_least(0.0),
         "walk stage: subtracted per control step with no body on the ground (hopping)");
  s.real("step_length_bonus", &F::step_length_bonus, Range::at_least(0.0),
         "walk stage: added per metre of step length (each step's advance past the last)");
  s.real("energy_cost", &F::energy_cost, Range::at_least(0.0),
         "walk stage: subtracted per joule of the actuators' work (sum of |torque x rate| dt)");
  s.flag("end_on_fall", &F::end_on_fall,
         "walk stage: the episode ends when the head first drops, every remaining control step "
         "counted with the head low (false: the paper's, a fallen robot may get up)");
  s.real("slip_cost", &F::slip_cost, Range::at_least(0.0),
         "walk stage: subtracted per metre the feet slid while loaded (evaluate's foot_slip_m, "
         "physics/probes.h)");
  s.real("landing_seconds", &F::landing_seconds, Range::between(0.0, 1e6),
         "jump stage: s after the apex the head must stay high, fall_penalty per control step "
         "it is low (the part the episode does not show counts as low)");
  const auto only_for = [](Objective owner, const char* name) {
    return [owner, name](const FitnessConfig& f) -> std::string {
      return f.objective == owner ? ""
                                  : std::string("applies only with objective = \"") + name + "\"";
    };
  };
  s.choice("jump_height", &F::jump_height,
           std::vector<std::pair<std::string, JumpHeight>>{{"clearance", JumpHeight::kClearance},
                                                           {"com", JumpHeight::kCenterOfMass}},
           "jump: what the apex measures: the lowest point above the ground (\"clearance\"), or "
           "the centre of mass above its height at the start (\"com\": rises before the feet "
           "leave the ground, so a crouch and push earn from the first)");
  s.only_if({"landing_seconds", "jump_height"}, only_for(Objective::kJump, "jump"));
  s.only_if({"foot_switch_bonus", "foot_switch_hysteresis", "foot_switch_min_advance", "progress",
             "planted_speed", "airborne_penalty", "step_length_bonus", "energy_cost", "end_on_fall",
             "slip_cost"},
            only_for(Objective::kWalk, "walk"));
  return s;
}

Schema<EpisodeConfig> make_episode_schema() {
  using E = EpisodeConfig;
  Schema<E> s("episode");
  add_episode_settings_keys(s, [](E& e) -> EpisodeSettings& { return e; });
  s.integer("episodes", &E::episodes, 1, 1000, "episodes per genome and generation");
  s.choice("aggregate", &E::aggregate,
           std::vector<std::pair<std::string, Aggregate>>{{"mean", Aggregate::kMean},
                                                          {"worst", Aggregate::kWorst}},
           "how a genome's episodes make one fitness");
  FieldSpec backends = spec("backends", FieldKind::kChoiceArray,
                            "engines every episode runs on, with the same seeds (empty: the "
                            "run's --backend alone)");
  backends.choices = backend_names();
  s.field(
      backends,
      [](const E& e) {
        ValueList l;
        for (const std::string& b : e.backends) l.push_back({b});
        return Value{l};
      },
      [](E& e, const Value& v) {
        e.backends.clear();
        for (const Value& b : std::get<ValueList>(v.v))
          e.backends.push_back(std::get<std::string>(b.v));
      });
  FieldSpec anchoring = spec("anchoring", FieldKind::kChoiceArray,
                             "foot anchoring of every episode, each setting in turn (\"off\", "
                             "\"on\"; empty: the world's [physics] anchoring)");
  anchoring.choices = {"off", "on"};
  s.field(
      anchoring,
      [](const E& e) {
        ValueList l;
        for (bool a : e.anchoring) l.push_back({std::string(a ? "on" : "off")});
        return Value{l};
      },
      [](E& e, const Value& v) {
        e.anchoring.clear();
        for (const Value& a : std::get<ValueList>(v.v))
          e.anchoring.push_back(std::get<std::string>(a.v) == "on");
      });
  s.choice("backend_aggregate", &E::backend_aggregate,
           std::vector<std::pair<std::string, Aggregate>>{{"worst", Aggregate::kWorst},
                                                          {"mean", Aggregate::kMean}},
           "how the fitness on each engine (and anchoring) makes one: the worst (least) or the "
           "mean");
  s.generation_table(
      "anchor_force_schedule", [](E & e) -> auto& { return e.anchor_force_schedule; },
      Range::positive().with_infinity(),
      "(generation, N) pairs, generations rising: from that generation on the anchors hold at "
      "most that horizontal force (inf: no limit; before the first, [physics] anchor_max_force)");
  s.text("start_from", &E::start_from,
         "a controller file (relative to this file's folder) whose episode's states every "
         "episode starts from: take-over training; \"\" = the usual start");
  s.real("start_earliest", &E::start_earliest, {0.0, 1e6, true, false},
         "s, the earliest time of start_from's episode a start is drawn from");
  s.real("start_latest", &E::start_latest, {0.0, 1e6, true, false},
         "s, the latest (start_from's episode is run this long)");
  s.only_if({"start_earliest", "start_latest"}, [](const E& e) -> std::string {
    return e.start_from.empty() ? "applies only with start_from" : "";
  });
  s.rule({"start_latest", "start_earliest"}, [](const E& e) -> std::string {
    return e.start_latest >= e.start_earliest ? "" : "must be at least start_earliest";
  });
  return s;
}

TerrainParams params_of(const TerrainConfig& t) {
  TerrainParams p;
  p.amplitude = t.amplitude;
  p.length = t.length;
  p.resolution = t.resolution;
  p.roughness = t.roughness;
  p.start = t.start;
  return p;
}

Schema<TerrainConfig> make_terrain_schema() {
  using T = TerrainConfig;
  Schema<T> s("terrain");
  s.real("amplitude", &T::amplitude, Range::between(0.0, 10.0),
         "m, the (asymptotic) largest bump; 0 = flat ground");
  s.integer("seed", &T::seed, 0, std::numeric_limits<std::int64_t>::max(), "terrain seed");
  s.flag("per_generation", &T::per_generation,
         "a fresh ground every generation, else the same grounds throughout");
  s.choice("schedule", &T::schedule,
           std::vector<std::pair<std::string, TerrainSchedule>>{
               {"constant", TerrainSchedule::kConstant},
               {"exponential", TerrainSchedule::kExponential},
               {"table", TerrainSchedule::kTable}},
           "how the amplitude grows with the generations");
  s.real("tau", &T::tau, Range::positive(), "generations, the exponential schedule's time scale");
  s.integer("from_generation", &T::from_generation, 0, std::numeric_limits<int>::max(),
            "flat ground before this generation");
  s.generation_table(
      "table", [](T & t) -> auto& { return t.table; }, Range::between(0.0, 10.0),
      "(generation, amplitude) points of the table schedule, generations rising");
  s.real("length", &T::length, {0.0, 10000.0, true, false}, "m of fractal profile");
  s.real("resolution", &T::resolution, Range::at_least(0.01),
         "m, the largest spacing between samples");
  s.real("roughness", &T::roughness, {0.0, 1.0, true, false},
         "displacement factor per level: larger is rougher");
  s.real("start", &T::start, Range::between(-10000.0, 10000.0),
         "m, x where the profile begins (flat before it)");
  s.rule({"table", "schedule"}, [](const T& t) {
    return t.schedule != TerrainSchedule::kTable || !t.table.empty()
               ? std::string()
               : "schedule \"table\" needs a non-empty table";
  });
  s.rule({"resolution", "length"}, [](const T& t) { return check_terrain_params(params_of(t)); });
  return s;
}

const Schema<RunKeys>& run_schema() {
  static const Schema<RunKeys> s = make_run_schema();
  return s;
}
const Schema<AlgorithmConfig>& algorithm_schema() {
  static const Schema<AlgorithmConfig> s = make_algorithm_schema();
  return s;
}
const Schema<FitnessConfig>& fitness_schema() {
  static const Schema<FitnessConfig> s = make_fitness_schema();
  return s;
}
const Schema<EpisodeConfig>& episode_schema() {
  static const Schema<EpisodeConfig> s = make_episode_schema();
  return s;
}
const Schema<NetworkConfig>& network_schema() {
  return controller_spec_schema();
}
const Schema<TerrainConfig>& terrain_schema() {
  static const Schema<TerrainConfig> s = make_terrain_schema();
  return s;
}

// Reads one table of the config through its schema (absent: all defaults).
template <class T>
void read_table(const TomlTable& root, const Schema<T>& schema, T& out) {
  const toml::table* t = root.table(schema.name());
  if (t == nullptr) return;
  const TomlTable table(*t, root.source(), schema.name());
  table.check_keys(schema.keys());  // at the key's own position
  for (auto&& [key, node] : *t) {
    if (node.is_table()) table.fail_at(node, key.str(), "expected a value, got a table");
  }
  schema.apply(out, settings_of(*t, root.source()), schema.name());
}

RunKeys run_keys(const EvolutionConfig& c) {
  return {c.seed, c.generations, c.threads};
}

}  // namespace

std::string_view to_string(Algorithm algorithm) {
  switch (algorithm) {
    case Algorithm::kSimple:
      return "simple";
    case Algorithm::kSepCmaes:
      return "sep-cmaes";
    case Algorithm::kOpenAiEs:
      return "openai-es";
  }
  return "?";
}

EvolutionConfig parse_config(std::string_view text, std::string_view source) {
  return with_error_type<ConfigError>([&] {
    const toml::table doc = parse_toml(text, source);
    const TomlTable root(doc, source, "");
    root.check_keys({"seed", "generations", "threads", "algorithm", "fitness", "episode", "network",
                     "physics", "terrain"});
    EvolutionConfig c;
    std::vector<Setting> top;
    for (const Setting& s : settings_of(doc, source)) {
      if (run_schema().find(s.key) != nullptr) top.push_back(s);
    }
    RunKeys run;
    run_schema().apply(run, top, "");
    c.seed = run.seed;
    c.generations = run.generations;
    c.threads = run.threads;
    read_table(root, algorithm_schema(), c.algorithm);
    read_table(root, fitness_schema(), c.fitness);
    read_table(root, episode_schema(), c.episode);
    read_table(root, network_schema(), c.network);
    read_table(root, terrain_schema(), c.terrain);
    c.physics = read_physics_table(root);
    return c;
  });
}

EvolutionConfig load_config(const std::filesystem::path& path) {
  const std::string text = with_error_type<ConfigError>(
      [&] { return read_text_file(path.string(), "an evolution config (.toml)"); });
  return parse_config(text, path.string());
}

WorldSettings world_settings(const EvolutionConfig& config, const RobotDescription& robot) {
  return with_error_type<ConfigError>([&] { return physics_world(robot, config.physics); });
}

void resolve_physics(EvolutionConfig& config, const RobotDescription& robot) {
  config.physics =
      with_error_type<ConfigError>([&] { return resolved_physics(robot, config.physics); });
}

double terrain_amplitude(const TerrainConfig& t, int generation) {
  const int n = generation - t.from_generation;
  if (n < 0) return 0.0;
  switch (t.schedule) {
    case TerrainSchedule::kExponential:
      return t.amplitude * (1.0 - std::exp(-static_cast<double>(n) / t.tau));
    case TerrainSchedule::kTable: {
      if (t.table.empty()) return 0.0;
      if (n <= t.table.front().first) return t.table.front().second;
      for (std::size_t i = 1; i < t.table.size(); ++i) {
        const auto [g1, a1] = t.table[i];
        if (n <= g1) {
          const auto [g0, a0] = t.table[i - 1];
          return a0 + (a1 - a0) * static_cast<double>(n - g0) / static_cast<double>(g1 - g0);
        }
      }
      return t.table.back().second;
    }
    case TerrainSchedule::kConstant:
      break;
  }
  return t.amplitude;
}

double anchor_max_force(const EpisodeConfig& episode, int generation, double world) {
  double force = world;
  for (const auto& [from, f] : episode.anchor_force_schedule) {
    if (generation < from) break;
    force = f;
  }
  return force;
}

TerrainParams episode_terrain_params(const EvolutionConfig& config, int generation, int k) {
  const TerrainConfig& t = config.terrain;
  TerrainParams p = params_of(t);
  p.amplitude = terrain_amplitude(t, generation);
  p.seed = t.per_generation ? derive_seed(config.seed, SeedStream::kTerrain,
                                          static_cast<std::uint64_t>(generation),
                                          static_cast<std::uint64_t>(k)) ^
                                  splitmix64(t.seed)
                            : t.seed + static_cast<std::uint64_t>(k);
  return p;
}

std::string to_toml(const EvolutionConfig& c, bool without_run_keys) {
  std::string s = "# gaitlab evolve config (resolved: every value)\n";
  s += "seed = " + std::to_string(c.seed) + "\n";
  if (!without_run_keys) {
    s += "generations = " + std::to_string(c.generations) + "\n";
    s += "threads = " + std::to_string(c.threads) + "\n";
  }
  s += "\n[algorithm]\n" + algorithm_schema().to_toml(c.algorithm);
  s += "\n[fitness]\n" + fitness_schema().to_toml(c.fitness);
  s += "\n[episode]\n" + episode_schema().to_toml(c.episode);
  s += "\n[network]\n" + network_schema().to_toml(c.network);
  // Only what the config sets: a resolved config sets every key (resolve_physics).
  s += "\n[physics]\n" + physics_keys_toml(c.physics);
  s += "\n[terrain]\n" + terrain_schema().to_toml(c.terrain);
  s += physics_engine_tables_toml(c.physics);
  return s;
}

std::uint64_t config_hash(const EvolutionConfig& c) {
  Fnv1a h;
  h.str("gaitlab-evolve-config/2");
  RunKeys run = run_keys(c);
  run.generations = RunKeys{}.generations;
  run.threads = RunKeys{}.threads;
  run_schema().hash(h, run);
  const auto table = [&h](std::string_view name) { h.str(name); };
  table("algorithm");
  algorithm_schema().hash(h, c.algorithm);
  table("fitness");
  fitness_schema().hash(h, c.fitness);
  table("episode");
  episode_schema().hash(h, c.episode);
  table("network");
  network_schema().hash(h, c.network);
  table("physics");
  hash_physics(h, c.physics);
  table("terrain");
  terrain_schema().hash(h, c.terrain);
  return h.value();
}

std::string describe_config() {
  std::string out = run_schema().describe();
  out += "\n[algorithm]\n" + algorithm_schema().describe();
  out += "\n[fitness]\n" + fitness_schema().describe();
  out += "\n[episode]\n" + episode_schema().describe();
  out += "\n[network]\n" + network_schema().describe();
  out += "\n[physics]  (a robot file's [world] takes the same keys)\n" + world_schema().describe();
  out += "\n[physics.ENGINE]  (a robot file's [world.ENGINE] takes the same keys)\n" +
         describe_engine_options();
  out += "\n[terrain]\n" + terrain_schema().describe();
  return out;
}

std::unique_ptr<Optimizer> make_optimizer(const AlgorithmConfig& config, int dimension,
                                          std::uint64_t seed, std::span<const double> start) {
  switch (config.name) {
    case Algorithm::kSimple:
      return std::make_unique<SimpleEvolution>(config.simple, dimension, seed, start);
    case Algorithm::kSepCmaes:
      return std::make_unique<SepCmaes>(config.sep_cmaes, dimension, seed, start);
    case Algorithm::kOpenAiEs:
      return std::make_unique<OpenAiEs>(config.openai_es, dimension, seed, start);
  }
  throw ConfigError("unknown algorithm");
}

}  // namespace gaitlab
