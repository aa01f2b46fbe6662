#include "evolution/episode.h"

#include <cmath>
#include <limits>
#include <random>

#include "evolution/random.h"
#include "physics/error.h"
#include "physics/registry.h"

namespace gaitlab {

ControllerSpec controller_spec(const NetworkConfig& network) {
  ControllerSpec spec;
  spec.hidden = network.hidden;
  const auto activation = parse_activation(network.activation);
  if (!activation) {
    throw ConfigError("network.activation: unknown activation '" + network.activation +
                      "' (known: sigmoid, tanh)");
  }
  const auto features = parse_feature_set(network.features);
  if (!features) {
    throw ConfigError("network.features: unknown feature set '" + network.features +
                      "' (known: " + std::string(feature_set_names()) + ")");
  }
  spec.activation = *activation;
  spec.features = *features;
  spec.mirrored = network.mirrored;
  return spec;
}

EpisodeRunner::EpisodeRunner(const RobotDescription& robot, std::string_view backend,
                             const EvolutionConfig& config)
    : EpisodeRunner(robot, make_backend(backend), config) {}

EpisodeRunner::EpisodeRunner(const RobotDescription& robot, std::unique_ptr<PhysicsBackend> backend,
                             const EvolutionConfig& config)
    : robot_(robot),
      config_(config),
      settings_(world_settings(config, robot)),
      sim_(std::move(backend)),
      controller_(robot, controller_spec(config.network)) {
  steps_ = static_cast<int>(std::lround(config.episode.seconds / settings_.control_dt));
  // A world that cannot even be built is a setup error, reported now, not a genome's failure.
  sim_.reset(robot_, settings_);
  FitnessTracker(robot_, config_.fitness, Stage::kWalk, settings_.control_dt);
}

EpisodeResult EpisodeRunner::run(std::span<const double> genome, Stage stage, std::uint64_t seed) {
  EpisodeResult result;
  controller_.set_parameters(genome);
  FitnessTracker fitness(robot_, config_.fitness, stage, settings_.control_dt);
  const double noise = config_.episode.state_noise;
  std::mt19937_64 rng(seed);
  std::vector<double> draws;
  try {
    sim_.reset(robot_, settings_);
    fitness.begin(sim_.state());
    for (int k = 0; k < steps_; ++k) {
      if (noise > 0.0) {
        // What the controller sees: every body's pose and velocity with N(0, noise) added.
        noisy_ = sim_.state();
        draws.resize(noisy_.bodies.size() * 6);
        fill_gaussian(rng, noise, draws);
        std::size_t d = 0;
        for (BodyState& b : noisy_.bodies) {
          for (double* v : {&b.x, &b.y, &b.angle, &b.vx, &b.vy, &b.omega}) *v += draws[d++];
        }
        controller_.act(noisy_, sim_.springs());
      } else {
        controller_.act(sim_.state(), sim_.springs());
      }
      sim_.step();
      ++result.steps;
      if (!fitness.observe(sim_.state())) break;
    }
    result.fitness = fitness.fitness();
  } catch (const SimulationError& e) {
    result.failed = true;
    result.error = e.what();
    result.fitness = -std::numeric_limits<double>::infinity();
  }
  return result;
}

}  // namespace gaitlab
