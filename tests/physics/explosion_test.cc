// Blow-ups (Simulation::step, WorldSettings::explosion) and the engines' own messages
// (physics/engine_messages.h), on every backend: a body past a bound ends the episode with one
// SimulationError naming the body and the time, and what an engine says about itself is counted,
// not printed.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "physics/error.h"
#include "physics/registry.h"
#include "physics/simulation.h"
#include "tests/physics/scenes.h"

namespace gaitlab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

class Explosion : public ::testing::TestWithParam<std::string> {
 protected:
  std::string backend() const { return GetParam(); }

  // Steps until the simulation throws (its message) or `seconds` pass (empty).
  std::string run(const RobotDescription& robot, const WorldSettings& settings,
                  std::vector<BodyState> initial, double seconds) {
    Simulation sim(make_backend(backend()));
    sim.reset(robot, settings, initial);
    try {
      while (sim.state().time < seconds) sim.step();
    } catch (const SimulationError& e) {
      return e.what();
    }
    return "";
  }
};

// A box moving at `v` (m/s) along x, 1 m above the ground.
std::vector<BodyState> flying(const RobotDescription& robot, double vx, double omega = 0.0) {
  BodyState s;
  s.x = robot.bodies[0].position.x;
  s.y = 1.0;
  s.vx = vx;
  s.omega = omega;
  return {s};
}

// Without gravity, so that a body keeps the speed it starts with.
WorldSettings weightless() {
  WorldSettings settings;
  settings.gravity = {0.0, 0.0};
  return settings;
}

TEST_P(Explosion, TooFastEndsTheEpisode) {
  const RobotDescription r = scenes::box_scene(0.2, 0.2, 1.0, 0.5);
  WorldSettings settings = weightless();
  // Below Box2D's own limit: it moves a body at most 2 m a step (b2_maxTranslation), 960 m/s at
  // the default 1/480 s, so the default bound of 1000 m/s is for the other engines.
  settings.explosion.speed = 400.0;
  EXPECT_EQ(run(r, settings, flying(r, 500.0), 0.1),
            "backend " + backend() +
                ": body 'box' moves at 500 m/s, beyond explosion_speed (400 m/s) at t = "
                "0.016666666666666666 s: the simulation blew up");
  // The same flight within the bound is a result.
  settings.explosion.speed = 600.0;
  EXPECT_EQ(run(r, settings, flying(r, 500.0), 0.1), "");
}

TEST_P(Explosion, TooFarEndsTheEpisode) {
  const RobotDescription r = scenes::box_scene(0.2, 0.2, 1.0, 0.5);
  WorldSettings settings = weightless();
  settings.explosion.distance = 10.0;
  // At 60 m/s, 1 m a control step, 1 m above the ground: 10.05 m from the origin at step 10.
  const std::string error = run(r, settings, flying(r, 60.0), 1.0);
  EXPECT_TRUE(error.starts_with("backend " + backend() + ": body 'box' is 10.04")) << error;
  EXPECT_TRUE(
      error.ends_with(" m from the origin, beyond explosion_distance (10 m) at t = "
                      "0.16666666666666669 s: the simulation blew up"))
      << error;
}

TEST_P(Explosion, TooFastATurnEndsTheEpisode) {
  const RobotDescription r = scenes::box_scene(0.2, 0.2, 1.0, 0.5);
  WorldSettings settings;
  settings.explosion.angular_speed = 10.0;
  EXPECT_EQ(run(r, settings, flying(r, 0.0, 20.0), 0.1),
            "backend " + backend() +
                ": body 'box' turns at 20 rad/s, beyond explosion_angular_speed (10 rad/s) at t "
                "= 0.016666666666666666 s: the simulation blew up");
}

// A box started 10 cm deep in the ground: every engine pushes it out, and the potential energy
// it gains (about 1 J/kg) is far beyond a bound of 0.1 J/kg, in a passive scene.
RobotDescription sunk_box() {
  return scenes::box_scene(0.4, 0.4, 2.0, 0.5, -0.1);
}

TEST_P(Explosion, APassiveSceneThatGainsEnergyEndsTheEpisode) {
  WorldSettings settings;
  settings.explosion.energy_gain = 0.1;
  const std::string error = run(sunk_box(), settings, {}, 2.0);
  EXPECT_TRUE(error.starts_with("backend " + backend() +
                                ": body 'box' moves in a passive scene whose energy rose by "))
      << error;
  EXPECT_NE(error.find(" J/kg, beyond explosion_energy_gain (0.1 J/kg) at t = "), std::string::npos)
      << error;
  EXPECT_TRUE(error.ends_with(" s: the simulation blew up")) << error;
  // The default bound (100 J/kg, a rise of 10 m) lets the engine's push-out be.
  EXPECT_EQ(run(sunk_box(), WorldSettings{}, {}, 2.0), "");
}

TEST_P(Explosion, ADrivenSceneMayGainEnergy) {
  WorldSettings settings;
  settings.explosion.energy_gain = 0.1;
  // A pendulum driven by its joint's spring gains energy: no blow-up.
  const RobotDescription r = scenes::pendulum_scene(0.5, 0.05, 1.0, {0.0, 1.0});
  Simulation sim(make_backend(backend()));
  sim.reset(r, settings);
  sim.springs()[0] = {50.0, 1.0};
  for (int i = 0; i < 60; ++i) ASSERT_NO_THROW(sim.step());
  // So does the sunk box while a force (a feather's weight) acts on it.
  const RobotDescription box = sunk_box();  // outlives the episode, as reset() requires
  sim.reset(box, settings);
  sim.backend().set_external_force(0, {0.0, 1e-3});
  for (int i = 0; i < 120; ++i) ASSERT_NO_THROW(sim.step());
}

TEST_P(Explosion, BoundsAreWorldKeys) {
  WorldSettings settings;
  const std::vector<Setting> keys{{"explosion_speed", Value{50.0}, "here"},
                                  {"explosion_angular_speed", Value{kInf}, "here"},
                                  {"explosion_distance", Value{7.0}, "here"},
                                  {"explosion_energy_gain", Value{3.0}, "here"}};
  world_schema().apply(settings, keys, "world");
  EXPECT_EQ(settings.explosion.speed, 50.0);
  EXPECT_EQ(settings.explosion.angular_speed, kInf);
  EXPECT_EQ(settings.explosion.distance, 7.0);
  EXPECT_EQ(settings.explosion.energy_gain, 3.0);
}

INSTANTIATE_TEST_SUITE_P(Backends, Explosion, ::testing::ValuesIn(backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace gaitlab
