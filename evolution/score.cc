#include "evolution/score.h"

#include <cmath>

#include "evolution/fitness.h"
#include "physics/error.h"

namespace gaitlab {
namespace {

double com_x(const RobotDescription& robot, const State& state) {
  double mass = 0.0, moment = 0.0;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const BodyDesc& b = robot.bodies[i];
    if (b.fixed) continue;
    const BodyState& s = state.bodies[i];
    const Vec2 r = rotate(b.mass.center, s.angle);
    mass += b.mass.mass;
    moment += b.mass.mass * (s.x + r.x);
  }
  return mass > 0.0 ? moment / mass : 0.0;
}

}  // namespace

EpisodeScore score_episode(Simulation& sim, const RobotDescription& robot,
                           const WorldSettings& settings, Controller& controller,
                           const ScoreOptions& options) {
  FitnessConfig fitness_config;
  fitness_config.head_height_fraction = options.head_height_fraction;
  fitness_config.foot_switch_hysteresis = options.foot_hysteresis;
  fitness_config.foot_switch_min_advance = options.foot_min_advance;
  FitnessTracker walk(robot, fitness_config, Stage::kWalk, settings.control_dt);
  FitnessTracker stand(robot, fitness_config, Stage::kStand, settings.control_dt);

  EpisodeScore score;
  const long steps = std::lround(options.seconds / settings.control_dt);
  sim.reset(robot, settings, options.initial);
  walk.begin(sim.state());
  stand.begin(sim.state());
  const double start_com = com_x(robot, sim.state());
  double start_min_x = sim.state().bodies.empty() ? 0.0 : sim.state().bodies[0].x;
  for (const BodyState& b : sim.state().bodies) start_min_x = std::min(start_min_x, b.x);
  long done = 0;
  try {
    for (; done < steps; ++done) {
      controller.act(sim.state(), sim.springs());
      sim.step();
      walk.observe(sim.state());
      stand.observe(sim.state());
    }
  } catch (const SimulationError& e) {
    score.failed = true;
    score.error = e.what();
  }
  score.seconds = static_cast<double>(done) * settings.control_dt;
  score.upright_s = stand.fitness();
  score.head_high_s = (walk.steps() - walk.low_head_steps()) * settings.control_dt;
  score.foot_changes = walk.foot_changes();
  score.steps = walk.foot_switches();
  if (!score.failed) {
    const State& end = sim.state();
    score.distance_m = com_x(robot, end) - start_com;
    double min_x = end.bodies.empty() ? 0.0 : end.bodies[0].x;
    for (const BodyState& b : end.bodies) min_x = std::min(min_x, b.x);
    score.min_x_m = min_x - start_min_x;
  }
  return score;
}

}  // namespace gaitlab
