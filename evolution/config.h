// The evolution config: every parameter of a run, in one TOML file whose defaults are the seed
// paper's values (where the paper gives one; the rest are gaitlab's choices, marked so).
// Unknown keys and wrong types are errors naming file:line:column. The resolved config (every
// value, physics included after the robot's world defaults) is what a run folder keeps.
//
//   seed = 1                  # run seed; every random draw derives from it (evolution/random.h)
//   generations = 300         # gaitlab's choice (the paper does not say)
//   threads = 0               # 0 = all cores; does not change the result
//   [algorithm]   name = "simple", pool = 60, elite = 20, mutated = 50, sigma = 0.05,
//                 init_sigma = 0.5, crossover = false, median_fraction = 0.15
//   [fitness]     stand_generations = 60, head_height_fraction = 0.9, fall_penalty = 1.0,
//                 foot_switch_bonus = 1.0, foot_switch_hysteresis = 0.05
//   [episode]     seconds = 40.0, state_noise = 0.0
//   [network]     hidden = [74], activation = "sigmoid", features = "seed26", mirrored = false
//   [physics]     control_dt, substeps, ground_friction, ground_restitution, spring_damping,
//                 anchoring (each optional: unset = WorldSettings' default after the robot's)
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "evolution/optimizer.h"
#include "evolution/simple_evolution.h"
#include "physics/settings.h"
#include "robots/description.h"

namespace gaitlab {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct AlgorithmConfig {
  std::string name = "simple";  // the only one so far; CMA-ES / OpenAI-ES go beside it
  SimpleEvolutionParams simple;
};

// The staged fitness (evolution/fitness.h says exactly what each number does).
struct FitnessConfig {
  int stand_generations = 60;            // generations 0..59 use the stand fitness (the paper's 60)
  double head_height_fraction = 0.9;     // "above 90% of its initial height"
  double fall_penalty = 1.0;             // per control step with the head low (gaitlab's choice)
  double foot_switch_bonus = 1.0;        // per change of the front foot (gaitlab's choice)
  double foot_switch_hysteresis = 0.05;  // m; the feet must be this far apart to count
};

struct EpisodeConfig {
  double seconds = 40.0;     // simulated seconds per episode (the paper's 40)
  double state_noise = 0.0;  // std dev of Gaussian noise on what the controller sees (0 = off)
};

struct NetworkConfig {
  std::vector<int> hidden = {74};  // the seed's 26-74-26
  std::string activation = "sigmoid";
  std::string features = "seed26";
  bool mirrored = false;  // the paper's lost enhancement; off as in its first results
};

// World overrides; unset means WorldSettings' default after the robot file's [world].
struct PhysicsConfig {
  std::optional<double> control_dt;
  std::optional<int> substeps;
  std::optional<double> ground_friction;
  std::optional<double> ground_restitution;
  std::optional<double> spring_damping;
  std::optional<bool> anchoring;
};

struct EvolutionConfig {
  std::uint64_t seed = 1;
  int generations = 300;
  int threads = 0;
  AlgorithmConfig algorithm;
  FitnessConfig fitness;
  EpisodeConfig episode;
  NetworkConfig network;
  PhysicsConfig physics;
};

// Parses a config; `source` names it in messages. Throws ConfigError "source:line:col: key: why".
EvolutionConfig parse_config(std::string_view text, std::string_view source);
EvolutionConfig load_config(const std::filesystem::path& path);

// Fills every unset physics value from WorldSettings' defaults and the robot's [world], so the
// config says everything, and returns the settings an episode uses.
void resolve_physics(EvolutionConfig& config, const RobotDescription& robot);
WorldSettings world_settings(const EvolutionConfig& config, const RobotDescription& robot);

// The config as TOML, every value written (doubles in shortest round-trip form, so parsing the
// text gives the same bits). With `for_hash`, `generations` and `threads` are left out: they do
// not change what any generation computes, so a run may be resumed with more generations or
// another thread count.
std::string to_toml(const EvolutionConfig& config, bool for_hash = false);
// FNV-1a of to_toml(config, true): what a checkpoint checks on --resume.
std::uint64_t config_hash(const EvolutionConfig& config);

// A new optimizer for the configured algorithm; throws ConfigError for an unknown name.
std::unique_ptr<Optimizer> make_optimizer(const AlgorithmConfig& config, int dimension,
                                          std::uint64_t seed);

}  // namespace gaitlab
