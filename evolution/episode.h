// One genome's episode for the evolver: the episode loop (control/episode.h) with a Controller
// holding the genome's weights and the staged fitness (evolution/fitness.h) as its observer.
// An EpisodeRunner owns its Episode (and so its backend) and its Controller; one per worker
// thread, never shared.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "control/controller.h"
#include "control/episode.h"
#include "control/take_over.h"
#include "evolution/config.h"
#include "evolution/fitness.h"
#include "robots/description.h"

namespace gaitlab {

struct EpisodeResult {
  double fitness = 0.0;  // -infinity when the physics blew up
  bool failed = false;   // a SimulationError ended the episode
  int steps = 0;         // control steps simulated
  int episodes = 1;      // episodes behind this result (EpisodeConfig::episodes)
  std::string error;     // the SimulationError's message when failed
};

class EpisodeRunner {
 public:
  // `robot` must outlive the runner. Throws if the backend is unknown, if the controller
  // cannot be built for the robot, or (ConfigError) if the start pose cannot be made or
  // [episode] start_from's controller cannot give states to start from. With start_from, the
  // runner runs that controller's episode once (on its backend and world, with the stride and
  // no noise, seed 0) and keeps its states (control/take_over.h).
  EpisodeRunner(const RobotDescription& robot, std::string_view backend,
                const EvolutionConfig& config);
  // The same with a backend already made (tests give a fake one). `anchoring`, when set,
  // overrides the world's foot anchoring.
  EpisodeRunner(const RobotDescription& robot, std::unique_ptr<PhysicsBackend> backend,
                const EvolutionConfig& config, std::optional<bool> anchoring = std::nullopt);

  int parameter_count() const { return controller_.parameter_count(); }
  Controller& controller() { return controller_; }

  // Runs one episode of config.episode.seconds (rounded to whole control steps) with the
  // genome, scoring it for `stage`, on `terrain` (flat by default), with the anchors of
  // `generation` ([episode] anchor_force_schedule). `seed` feeds every randomness of the
  // episode, and with [episode] start_from picks the state it starts in. Ends early when the
  // fitness can no longer change (stand stage: the head dropped).
  EpisodeResult run(std::span<const double> genome, Stage stage, std::uint64_t seed,
                    const Terrain& terrain = {}, int generation = 0);

 private:
  void record_take_over_states();

  const RobotDescription& robot_;
  EvolutionConfig config_;
  WorldSettings settings_;
  double world_anchor_max_force_;  // the world's, before any schedule
  Episode episode_;
  Controller controller_;
  std::optional<TakeOverStarts> take_over_;  // [episode] start_from's states
};

}  // namespace gaitlab
