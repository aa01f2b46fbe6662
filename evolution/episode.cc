#include "evolution/episode.h"

#include <limits>
#include <stdexcept>

#include "control/controller_file.h"
#include "physics/error.h"
#include "physics/probes.h"
#include "physics/registry.h"
#include "util/error.h"

namespace gaitlab {

namespace {

// The feet's slide while loaded, for [fitness] slip_cost: the probes evaluate's foot_slip_m
// comes from, fed the same States.
class SlipObserver final : public EpisodeObserver {
 public:
  SlipObserver(const RobotDescription& robot, const WorldSettings& world) : probes_(robot, world) {}
  void begin(const State& initial, const StepTerms&) override { probes_.observe(initial); }
  bool observe(const EpisodeStep& step) override {
    probes_.observe(step.state);
    return true;
  }
  double slip() const { return probes_.metrics().foot_slip_m.value_or(0.0); }

 private:
  ArtefactProbes probes_;
};

}  // namespace

EpisodeRunner::EpisodeRunner(const RobotDescription& robot, std::string_view backend,
                             const EvolutionConfig& config)
    : EpisodeRunner(robot, make_backend(backend), config) {}

EpisodeRunner::EpisodeRunner(const RobotDescription& robot, std::unique_ptr<PhysicsBackend> backend,
                             const EvolutionConfig& config, std::optional<bool> anchoring)
    : robot_(robot),
      config_(config),
      settings_(world_settings(config, robot)),
      world_anchor_max_force_(settings_.anchoring.max_force),
      episode_(robot, std::move(backend), step_terms_config(config.fitness)),
      controller_(robot, config.network) {
  if (anchoring) settings_.anchoring.enabled = *anchoring;
  // What cannot work for any genome is a setup error, reported now: a fitness without the
  // roles it needs, a world that cannot be built, a stride outside the hips' limits.
  FitnessTracker(robot_, config_.fitness, objective_stage(config_.fitness), settings_.control_dt,
                 0);
  if (config_.fitness.stand_generations > 0)
    FitnessTracker(robot_, config_.fitness, Stage::kStand, settings_.control_dt, 0);
  EpisodeSettings probe = config.episode;
  probe.seconds = 0.0;
  EpisodeOutcome built;
  try {
    built = episode_.run(nullptr, settings_, probe, 0, {});
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("episode.stride: ") + e.what());
  }
  if (built.failed) throw SimulationError(built.error);
  if (!config.episode.start_from_text.empty()) record_take_over_states();
}

void EpisodeRunner::record_take_over_states() {
  const EpisodeConfig& e = config_.episode;
  if (config_.terrain.amplitude > 0.0 || !config_.terrain.table.empty()) {
    throw ConfigError(
        "episode.start_from: take-over episodes start on the flat ground their "
        "states were recorded on; [terrain] must be flat (amplitude 0, no table)");
  }
  const std::unique_ptr<Policy> source =
      make_policy(parse_controller(e.start_from_text, e.start_from, robot_), robot_);
  EpisodeSettings quiet;
  quiet.stride = e.stride;
  try {
    take_over_.emplace(episode_, *source, settings_, quiet, 0, e.start_earliest, e.start_latest);
  } catch (const Error& err) {
    throw ConfigError("episode.start_from: " + e.start_from + ": " + err.what());
  }
}

EpisodeResult EpisodeRunner::run(std::span<const double> genome, Stage stage, std::uint64_t seed,
                                 const Terrain& terrain, int generation) {
  controller_.set_parameters(genome);
  settings_.terrain = terrain;
  settings_.anchoring.max_force =
      anchor_max_force(config_.episode, generation, world_anchor_max_force_);
  FitnessTracker fitness(robot_, config_.fitness, stage, settings_.control_dt,
                         episode_control_steps(config_.episode.seconds, settings_.control_dt));
  const bool count_slip = stage == Stage::kWalk && config_.fitness.slip_cost > 0.0;
  std::optional<SlipObserver> slip;
  if (count_slip) slip.emplace(robot_, settings_);
  const EpisodeStart start =
      take_over_ ? take_over_->start(take_over_->pick(seed)) : EpisodeStart{};
  const EpisodeOutcome outcome =
      count_slip
          ? episode_.run(&controller_, settings_, config_.episode, seed, {&fitness, &*slip}, start)
          : episode_.run(&controller_, settings_, config_.episode, seed, {&fitness}, start);
  EpisodeResult result;
  result.steps = outcome.steps;
  result.failed = outcome.failed;
  result.error = outcome.error;
  result.fitness = outcome.failed ? -std::numeric_limits<double>::infinity() : fitness.fitness();
  if (count_slip && !outcome.failed) result.fitness -= config_.fitness.slip_cost * slip->slip();
  return result;
}

}  // namespace gaitlab
