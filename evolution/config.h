// The evolution config: every parameter of a run, in one TOML file whose defaults are the seed
// paper's values (where the paper gives one; the rest are gaitlab's choices, marked so in
// evolution/configs/paper.toml). Each table's keys, limits and documentation are defined once,
// in config.cc's schemas (util/schema.h); `evolve --help-config` prints them. Unknown keys and
// wrong values are ConfigErrors "FILE:LINE:COL: TABLE: KEY: why". The resolved config (every
// value, the world after the robot's [world]) is what a run folder keeps, and its hash (of the
// values that differ from the defaults) is what --resume checks.
//
//   seed, generations, threads
//   [algorithm]  the optimizer (AlgorithmConfig)
//   [fitness]    the staged fitness (evolution/fitness.h)
//   [episode]    length, noise, start pose, episodes per genome
//   [network]    the controller (control/controller.h, ControllerSpec)
//   [physics]    the world: the same keys as a robot file's [world] (physics/settings.h), and
//                [physics.ENGINE] for an engine's options (physics/<engine>/<engine>_options.h)
//   [terrain]    the ground of each generation, and its curriculum
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "control/controller.h"
#include "control/episode.h"
#include "evolution/openai_es.h"
#include "evolution/optimizer.h"
#include "evolution/sep_cmaes.h"
#include "evolution/simple_evolution.h"
#include "physics/settings.h"
#include "robots/description.h"
#include "util/error.h"
#include "util/schema.h"

namespace gaitlab {

class ConfigError : public Error {
 public:
  using Error::Error;
};

enum class Algorithm { kSimple, kSepCmaes, kOpenAiEs };
std::string_view to_string(Algorithm algorithm);  // "simple", "sep-cmaes", "openai-es"

// [algorithm]: the optimizer and its parameters. Each algorithm's own keys apply only with its
// name (a config for one written with another's keys is refused, naming the key); init_sigma,
// median_fraction and start_from apply to all (the schema sets init_sigma and median_fraction
// in all three params).
struct AlgorithmConfig {
  Algorithm name = Algorithm::kSimple;
  SimpleEvolutionParams simple;
  SepCmaesParams sep_cmaes;
  OpenAiEsParams openai_es;
  // A controller file (control/controller_file.h) whose weights start the search: simple's
  // pool member 0 and the centre of the rest, the ES optimizers' initial mean. Relative to
  // the config file's folder; kept as written, so that the resolved config and its hash stay
  // the same on --resume (which restores the optimizer from the checkpoint and does not read
  // the file again). "" = none: the optimizer's own N(0, init_sigma).
  std::string start_from;
  // With a clock in the network ([network] clock_period) and no start_from: > 0 makes the start
  // genome a bank of oscillators (evolution/start_genome.h), 0 = the optimizer's N(0,
  // init_sigma).
  double clock_basis = 0.0;
};

// The walk stage's progress term: the paper's least x, or the centre of mass's advance while
// a foot stands (evolution/fitness.h).
enum class Progress { kMinX, kPlanted };

// What the stage after the stand stage rewards: the walk (the paper's) or a jump
// (evolution/fitness.h).
enum class Objective { kWalk, kJump };
// What the jump objective's apex measures: the robot's lowest point above the ground, or its
// centre of mass above where it started.
enum class JumpHeight { kClearance, kCenterOfMass };

// The staged fitness (evolution/fitness.h says exactly what each number does). The terms
// after foot_switch_min_advance reward walking rather than hopping or skating; they are off
// (0, "min_x") by default, so that the defaults are the paper's.
struct FitnessConfig {
  Objective objective = Objective::kWalk;
  int stand_generations = 60;            // generations 0..59 use the stand fitness (the paper's 60)
  double head_height_fraction = 0.9;     // "above 90% of its initial height"
  double fall_penalty = 1.0;             // per control step with the head low (gaitlab's choice)
  double foot_switch_bonus = 1.0;        // per change of the front foot (gaitlab's choice)
  double foot_switch_hysteresis = 0.05;  // m; the feet must be this far apart to count
  // m; a change earns the bonus only if the new front foot is this far ahead of the front foot
  // at the last step (gaitlab's choice: rewards steps, not jitter; evolution/fitness.h)
  double foot_switch_min_advance = 0.1;
  Progress progress = Progress::kMinX;
  double planted_speed = 0.05;     // m/s: a foot whose lowest contact is slower stands
  double airborne_penalty = 0.0;   // per control step with no body on the ground
  double step_length_bonus = 0.0;  // per metre of step length (each step's advance)
  double energy_cost = 0.0;        // per joule of the actuators' work
  // The walk stage ends an episode when the head first drops, every remaining control step
  // counted as one with the head low (evolution/fitness.h).
  bool end_on_fall = false;
  // Walk stage: subtracted per metre the feet slid while loaded (the foot slip evaluate reports,
  // physics/probes.h); 0 = off.
  double slip_cost = 0.0;
  // Jump: s after the apex for which the head must stay high (the part the episode does not
  // show counts as head low).
  double landing_seconds = 3.0;
  // Jump: what rises (evolution/fitness.h).
  JumpHeight jump_height = JumpHeight::kClearance;
};

// How a genome's several episodes make one fitness.
enum class Aggregate { kMean, kWorst };

// An episode (control/episode.h: its length, noise and start pose; the paper's noise was a
// "lost enhancement"), and how many a genome gets. Every draw of an episode comes from its
// seed derive_seed(run seed, kEpisode, generation, index), so a run stays reproducible for any
// thread count and across --resume. Several episodes per genome (episodes > 1): episode k of
// genome i gets index i * episodes + k (so episodes = 1 keeps the single-episode seeds) and
// terrain k of the generation; the genome's fitness is their mean or their worst (aggregate).
// With `backends` (engine names), every episode of a genome runs on each of them, with the same
// seeds, and the genome's fitness on each engine is made as above; its fitness is then the
// worst (the least) or the mean of those (backend_aggregate). Empty: the run's --backend alone.
// With `anchoring` ("off", "on"), every episode runs with foot anchoring so set, on each engine
// (overriding [physics] anchoring), and those fitnesses are aggregated with the engines'.
// With `anchor_force_schedule` ((generation, newtons) pairs, generations rising), the anchors of
// the anchored episodes hold at most that horizontal force from that generation on (inf: no
// limit; before the first pair, the world's [physics] anchor_max_force): a continuation that
// hardens the anchors step by step under a gait evolved with free feet, which firm anchors
// fell at once (evolution/README.md).
struct EpisodeConfig : EpisodeSettings {
  int episodes = 1;  // per genome and generation
  Aggregate aggregate = Aggregate::kMean;
  std::vector<std::string> backends;
  std::vector<bool> anchoring;
  Aggregate backend_aggregate = Aggregate::kWorst;
  std::vector<std::pair<int, double>> anchor_force_schedule;
  // Take-over episodes (control/take_over.h): a controller file (relative to the config file's
  // folder; a run folder keeps its copy, RunFolder::start_from_copy) whose episode, run once
  // on each engine, gives the states every episode starts from, one drawn per episode seed
  // from its states between start_earliest and start_latest seconds. "" = the usual start.
  std::string start_from;
  double start_earliest = 2.0;  // s, gaitlab's choice: past the first steps' settling
  double start_latest = 38.0;   // s
  // The bytes of start_from's file, read with the config by the program (evolution/run_inputs.h)
  // and sent to MPI ranks with it; not a key.
  std::string start_from_text;
};

// How the terrain amplitude grows with the generations (TerrainConfig).
enum class TerrainSchedule { kConstant, kExponential, kTable };

// The terrain of each generation's episodes (physics/terrain.h), and the curriculum of its
// bumpiness (the paper: "set to a constant that started at zero and increased to an asymptotic
// maximum with the number of generations"). Generation g's amplitude A(g), with
// n = g - from_generation (A = 0 while n < 0):
//   schedule "constant"     A = amplitude
//   schedule "exponential"  A = amplitude (1 - exp(-n / tau))
//   schedule "table"        piecewise linear through table's (generation, amplitude) points,
//                           held flat before the first and after the last (amplitude unused)
// Terrain k of generation g has the seed derive_seed(run seed, kTerrain, g, k) xor
// splitmix64(seed) when per_generation (a fresh ground every generation, the same for every
// genome of it), else seed + k (the same grounds throughout). A(g) = 0 is flat ground.
struct TerrainConfig {
  double amplitude = 0.0;  // m: the (asymptotic) largest bump; 0 = flat ground
  std::uint64_t seed = 0;
  bool per_generation = true;
  TerrainSchedule schedule = TerrainSchedule::kConstant;
  double tau = 50.0;  // generations (exponential)
  int from_generation = 0;
  std::vector<std::pair<int, double>> table;  // (generation, amplitude), generations rising
  double length = 40.0;
  double resolution = 0.05;
  double roughness = 0.6;
  double start = 0.5;
};

// The controller: hidden layers, activation, feature set, mirroring (the seed's 26-74-26).
using NetworkConfig = ControllerSpec;

// The most generations a run may have (config generations, --generations): far beyond any
// campaign (the longest ran 300), well inside the checkpoint's generation counter.
inline constexpr int kMaxGenerations = 1'000'000;

struct EvolutionConfig {
  std::uint64_t seed = 1;
  int generations = 300;
  int threads = 0;  // 0 = all cores; does not change the result
  AlgorithmConfig algorithm;
  FitnessConfig fitness;
  EpisodeConfig episode;
  NetworkConfig network;
  // The [physics] settings as written (checked when read); resolve_physics replaces them with
  // every value of the world they make with the robot's [world], so the resolved config says
  // everything.
  std::vector<Setting> physics;
  TerrainConfig terrain;
};

// The curriculum: generation g's terrain amplitude (see TerrainConfig).
double terrain_amplitude(const TerrainConfig& terrain, int generation);
// The anchors' force bound in generation g's episodes ([episode] anchor_force_schedule), or
// `world` (the world's anchor_max_force) before the schedule's first generation or without one.
double anchor_max_force(const EpisodeConfig& episode, int generation, double world);
// The parameters of terrain k of generation g (amplitude terrain_amplitude(g)).
TerrainParams episode_terrain_params(const EvolutionConfig& config, int generation, int k);

// Parses a config; `source` names it in messages. Throws ConfigError "source:line:col: ...".
EvolutionConfig parse_config(std::string_view text, std::string_view source);
EvolutionConfig load_config(const std::filesystem::path& path);

// Makes config.physics every value of the world that WorldSettings' defaults, the robot's
// [world] and the config's [physics] (in that order) give, so the config says everything.
void resolve_physics(EvolutionConfig& config, const RobotDescription& robot);
// The settings an episode uses: the same three, applied in that order.
WorldSettings world_settings(const EvolutionConfig& config, const RobotDescription& robot);

// The config as TOML, every value written (doubles in shortest round-trip form, so parsing the
// text gives the same bits). With `without_run_keys`, `generations` and `threads` are left
// out: they do not change what any generation computes.
std::string to_toml(const EvolutionConfig& config, bool without_run_keys = false);
// A hash of the config's values (those that differ from the defaults; generations and threads
// left out, so a run may be resumed with more generations or another thread count): what a
// checkpoint checks on --resume.
std::uint64_t config_hash(const EvolutionConfig& config);
// Every table's keys with their defaults and documentation (evolve --help-config).
std::string describe_config();

// A new optimizer for the configured algorithm; `start`: the start genome (dimension
// weights), or empty for none. Throws std::invalid_argument if the parameters cannot work.
std::unique_ptr<Optimizer> make_optimizer(const AlgorithmConfig& config, int dimension,
                                          std::uint64_t seed, std::span<const double> start = {});

}  // namespace gaitlab
