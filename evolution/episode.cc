#include "evolution/episode.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "evolution/random.h"
#include "physics/error.h"
#include "physics/geometry.h"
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

namespace {

// The description's pose tilted by `angle` about the point midway between the feet's lowest
// points (the lowest point of all bodies when the robot has no feet), then lifted so that no
// body starts inside the ground. Velocities zero.
std::vector<BodyState> tilted_pose(const RobotDescription& robot, const WorldSettings& settings,
                                   double angle) {
  std::vector<BodyState> pose(robot.bodies.size());
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    pose[b] =
        BodyState{robot.bodies[b].position.x, robot.bodies[b].position.y, robot.bodies[b].angle};
  }
  Vec2 pivot;
  int n = 0;
  for (BodyRole role : {BodyRole::kLeftFoot, BodyRole::kRightFoot}) {
    const int f = robot.body_with_role(role);
    if (f < 0) continue;
    pivot = pivot + lowest_point(robot.bodies[f], pose[f]);
    ++n;
  }
  if (n == 0) {
    pivot = lowest_point(robot.bodies[0], pose[0]);
    for (std::size_t b = 1; b < pose.size(); ++b) {
      const Vec2 p = lowest_point(robot.bodies[b], pose[b]);
      if (p.y < pivot.y) pivot = p;
    }
  } else {
    pivot = (1.0 / n) * pivot;
  }
  for (std::size_t b = 0; b < pose.size(); ++b) {
    if (robot.bodies[b].fixed) continue;
    const Vec2 p = pivot + rotate(Vec2{pose[b].x, pose[b].y} - pivot, angle);
    pose[b].x = p.x;
    pose[b].y = p.y;
    pose[b].angle += angle;
  }
  double lift = 0.0;
  for (std::size_t b = 0; b < pose.size(); ++b) {
    if (robot.bodies[b].fixed) continue;
    lift = std::max(lift, ground_penetration(robot.bodies[b], pose[b], settings));
  }
  for (std::size_t b = 0; b < pose.size(); ++b) {
    if (!robot.bodies[b].fixed) pose[b].y += lift;
  }
  return pose;
}

}  // namespace

EpisodeResult EpisodeRunner::run(std::span<const double> genome, Stage stage, std::uint64_t seed,
                                 const Terrain& terrain) {
  EpisodeResult result;
  controller_.set_parameters(genome);
  FitnessTracker fitness(robot_, config_.fitness, stage, settings_.control_dt);
  const EpisodeConfig& ep = config_.episode;
  const double noise = ep.state_noise;
  // One generator per kind of noise, so that turning one on does not change the others' draws
  // (the state noise keeps the generator it always had, seeded with `seed` itself).
  std::mt19937_64 rng(seed);
  std::mt19937_64 feature_rng(splitmix64(seed ^ 0x6665617475726573ULL));
  std::mt19937_64 torque_rng(splitmix64(seed ^ 0x746F727175657321ULL));
  std::mt19937_64 pose_rng(splitmix64(seed ^ 0x706F736521212121ULL));
  std::vector<double> draws;
  settings_.terrain = terrain;
  try {
    if (ep.pose_noise > 0.0) {
      double tilt = 0.0;
      fill_gaussian(pose_rng, ep.pose_noise, std::span<double>(&tilt, 1));
      initial_ = tilted_pose(robot_, settings_, tilt);
      sim_.reset(robot_, settings_, initial_);
    } else {
      sim_.reset(robot_, settings_);
    }
    controller_.set_ground(settings_);
    feature_noise_.assign(ep.feature_noise > 0.0 ? controller_.features().size() : 0, 0.0);
    const std::span<double> extra = sim_.extra_torques();
    fitness.begin(sim_.state());
    for (int k = 0; k < steps_; ++k) {
      if (!feature_noise_.empty()) fill_gaussian(feature_rng, ep.feature_noise, feature_noise_);
      if (ep.torque_noise > 0.0) fill_gaussian(torque_rng, ep.torque_noise, extra);
      if (noise > 0.0) {
        // What the controller sees: every body's pose and velocity with N(0, noise) added.
        noisy_ = sim_.state();
        draws.resize(noisy_.bodies.size() * 6);
        fill_gaussian(rng, noise, draws);
        std::size_t d = 0;
        for (BodyState& b : noisy_.bodies) {
          for (double* v : {&b.x, &b.y, &b.angle, &b.vx, &b.vy, &b.omega}) *v += draws[d++];
        }
        controller_.act(noisy_, sim_.springs(), feature_noise_);
      } else {
        controller_.act(sim_.state(), sim_.springs(), feature_noise_);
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
