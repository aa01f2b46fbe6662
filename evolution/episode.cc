#include "evolution/episode.h"

#include <limits>
#include <stdexcept>

#include "physics/error.h"
#include "physics/registry.h"

namespace gaitlab {

EpisodeRunner::EpisodeRunner(const RobotDescription& robot, std::string_view backend,
                             const EvolutionConfig& config)
    : EpisodeRunner(robot, make_backend(backend), config) {}

EpisodeRunner::EpisodeRunner(const RobotDescription& robot, std::unique_ptr<PhysicsBackend> backend,
                             const EvolutionConfig& config, std::optional<bool> anchoring)
    : robot_(robot),
      config_(config),
      settings_(world_settings(config, robot)),
      episode_(robot, std::move(backend), step_terms_config(config.fitness)),
      controller_(robot, config.network) {
  if (anchoring) settings_.anchoring.enabled = *anchoring;
  // What cannot work for any genome is a setup error, reported now: a fitness without the
  // roles it needs, a world that cannot be built, a stride outside the hips' limits.
  FitnessTracker(robot_, config_.fitness, Stage::kWalk, settings_.control_dt, 0);
  EpisodeSettings probe = config.episode;
  probe.seconds = 0.0;
  EpisodeOutcome built;
  try {
    built = episode_.run(nullptr, settings_, probe, 0, {});
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("episode.stride: ") + e.what());
  }
  if (built.failed) throw SimulationError(built.error);
}

EpisodeResult EpisodeRunner::run(std::span<const double> genome, Stage stage, std::uint64_t seed,
                                 const Terrain& terrain) {
  controller_.set_parameters(genome);
  settings_.terrain = terrain;
  FitnessTracker fitness(robot_, config_.fitness, stage, settings_.control_dt,
                         episode_control_steps(config_.episode.seconds, settings_.control_dt));
  const EpisodeOutcome outcome =
      episode_.run(&controller_, settings_, config_.episode, seed, {&fitness});
  EpisodeResult result;
  result.steps = outcome.steps;
  result.failed = outcome.failed;
  result.error = outcome.error;
  result.fitness = outcome.failed ? -std::numeric_limits<double>::infinity() : fitness.fitness();
  return result;
}

}  // namespace gaitlab
