// Terrain: the generator (physics/terrain.h), the engine-neutral ground (WorldSettings::ground_at,
// ground_penetration, anchoring against it), and a conformance part run on every backend
// (Backends/TerrainConformance.NAME/BACKEND): the same heights become the same ground, each
// figure within the engine's bound in physics/<engine>/conformance.toml.
#include "physics/terrain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <vector>

#include "physics/backend.h"
#include "physics/geometry.h"
#include "physics/registry.h"
#include "physics/settings.h"
#include "physics/simulation.h"
#include "tests/physics/scenes.h"
#include "tests/support/engine_bounds.h"
#include "tests/support/expect_error.h"

namespace gaitlab {
namespace {

std::uint64_t bits_hash(std::span<const double> v) {
  std::uint64_t h = 1469598103934665603ULL;
  for (double d : v) {
    std::uint64_t b = 0;
    std::memcpy(&b, &d, sizeof b);
    for (int i = 0; i < 8; ++i) {
      h ^= (b >> (8 * i)) & 0xFF;
      h *= 1099511628211ULL;
    }
  }
  return h;
}

TerrainParams params(std::uint64_t seed, double amplitude) {
  TerrainParams p;
  p.seed = seed;
  p.amplitude = amplitude;
  return p;
}

TEST(Terrain, SameSeedGivesTheSameHeights) {
  const Terrain a = generate_terrain(params(7, 0.1));
  const Terrain b = generate_terrain(params(7, 0.1));
  ASSERT_FALSE(a.flat());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(bits_hash(a.heights()), bits_hash(b.heights()));
  EXPECT_EQ(a.x0(), b.x0());
  EXPECT_EQ(a.dx(), b.dx());
  // The generator is portable (SplitMix64, no std distributions): these bits are the same on
  // every platform. A change here changes every terrain of every run.
  EXPECT_EQ(bits_hash(a.heights()), 0xc8fe1c9d74695582ULL);
  EXPECT_EQ(a.size(), 1025u);
  EXPECT_EQ(a.dx(), 0.0390625);
}

TEST(Terrain, AnotherSeedGivesOtherHeights) {
  const Terrain a = generate_terrain(params(7, 0.1));
  const Terrain b = generate_terrain(params(8, 0.1));
  EXPECT_NE(bits_hash(a.heights()), bits_hash(b.heights()));
}

TEST(Terrain, StartAndEndAtTheSameElevationAndPeakIsTheAmplitude) {
  for (std::uint64_t seed : {1, 2, 3, 99}) {
    const Terrain t = generate_terrain(params(seed, 0.25));
    EXPECT_EQ(t.heights().front(), 0.0);
    EXPECT_EQ(t.heights().back(), 0.0);
    EXPECT_NEAR(t.max_abs_height(), 0.25, 1e-12);
    EXPECT_LE(t.dx(), 0.05);
    EXPECT_NEAR(t.x_end() - t.x0(), 40.0, 1e-9);
    EXPECT_EQ(t.x0(), 0.5);  // the flat start pad
    EXPECT_EQ(t.height_at(0.0), 0.0);
    EXPECT_EQ(t.height_at(t.x_end() + 3.0), 0.0);
  }
}

TEST(Terrain, AmplitudeZeroIsExactlyFlat) {
  const Terrain t = generate_terrain(params(5, 0.0));
  EXPECT_TRUE(t.flat());
  WorldSettings s;
  s.ground_height = 0.3;
  s.terrain = t;
  for (double x : {-5.0, 0.0, 0.7, 13.3, 100.0}) {
    EXPECT_EQ(s.ground_at(x), 0.3);
    EXPECT_EQ(s.ground_slope_at(x), 0.0);
  }
}

TEST(Terrain, LinearBetweenSamples) {
  const Terrain t(1.0, 0.5, {0.0, 0.2, -0.1, 0.0});
  EXPECT_DOUBLE_EQ(t.height_at(1.25), 0.1);
  EXPECT_DOUBLE_EQ(t.height_at(1.5), 0.2);
  EXPECT_DOUBLE_EQ(t.height_at(1.75), 0.05);
  EXPECT_DOUBLE_EQ(t.slope_at(1.25), 0.4);
  EXPECT_DOUBLE_EQ(t.slope_at(1.6), -0.6);
  EXPECT_EQ(t.height_at(0.9), 0.0);
  EXPECT_EQ(t.height_at(2.6), 0.0);
  EXPECT_EQ(t.slope_at(3.0), 0.0);
}

TEST(Terrain, BadParametersAreRefused) {
  TerrainParams p = params(1, -0.1);
  EXPECT_THROW_MESSAGE(generate_terrain(p), std::invalid_argument,
                       "terrain amplitude must be between 0 and 10 m");
  p = params(1, 0.1);
  p.resolution = 0.001;
  EXPECT_NE(check_terrain_params(p), "");
  p = params(1, 0.1);
  p.roughness = 0.0;
  EXPECT_NE(check_terrain_params(p), "");
  EXPECT_THROW_MESSAGE(Terrain(0.0, 0.0, {0.0, 1.0}), std::invalid_argument,
                       "terrain: dx must be finite and > 0, x0 finite");
}

TEST(Terrain, PenetrationIsMeasuredAgainstTheTerrain) {
  WorldSettings s;
  s.terrain = Terrain(0.0, 1.0, {0.0, 0.5, 0.0});  // a tent: up 0.5 over 1 m, down again
  const RobotDescription r = scenes::box_scene(0.2, 0.2, 1.0, 0.8);
  // Box centred at x = 0.5 (ground 0.25 there), bottom at y = 0.2: corners at x 0.4 (ground
  // 0.2) and 0.6 (ground 0.3, 0.1 above the corner's 0.2).
  const BodyState pose{0.5, 0.3, 0.0};
  EXPECT_NEAR(ground_penetration(r.bodies[0], pose, s), 0.1, 1e-12);
  // Centred on the peak (x = 1, height 0.5) with its bottom at 0.47: the peak is 0.03 inside.
  const BodyState on_peak{1.0, 0.57, 0.0};
  EXPECT_NEAR(ground_penetration(r.bodies[0], on_peak, s), 0.03, 1e-12);
  const RobotDescription ball = [] {
    RobotDescription b;
    scenes::add_body(b, "ball", scenes::circle(0.1), 1.0, {0.0, 0.0});
    return b;
  }();
  // On the up slope (1:2), a circle whose centre is d above the ground: distance to the line
  // is d / sqrt(1.25).
  const BodyState c{0.25, 0.125 + 0.1 * std::sqrt(1.25), 0.0};
  EXPECT_NEAR(ground_penetration(ball.bodies[0], c, s), 0.0, 1e-12);
}

// --- every backend ---------------------------------------------------------------------

class TerrainConformance : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!make_backend(GetParam())->capabilities().terrain) {
      GTEST_SKIP() << "backend " << GetParam() << " has no terrain yet";
    }
  }
};

// The x of the steepest stretch of a terrain (slope averaged over +-w), and its slope.
double steepest(const Terrain& t, double w, double& slope_out) {
  double best = 0.0, best_x = t.x0();
  for (double x = t.x0() + 1.0; x < t.x_end() - 1.0; x += 0.05) {
    const double s = (t.height_at(x + w) - t.height_at(x - w)) / (2 * w);
    if (std::abs(s) > std::abs(best)) {
      best = s;
      best_x = x;
    }
  }
  slope_out = best;
  return best_x;
}

TEST_P(TerrainConformance, BallRollsDownhill) {
  WorldSettings settings;
  settings.terrain = generate_terrain(params(3, 0.4));
  double slope = 0.0;
  const double x = steepest(settings.terrain, 0.4, slope);
  ASSERT_GT(std::abs(slope), 0.1);
  RobotDescription r;
  r.name = "ball";
  // A ball larger than the profile's small-scale bumps (samples every 4 cm), released 2 mm
  // above the highest ground under it.
  const double radius = 0.15;
  double y = -1e9;
  for (double u = x - radius; u <= x + radius; u += 0.001) {
    y = std::max(
        y, settings.ground_at(u) + std::sqrt(std::max(0.0, radius * radius - (u - x) * (u - x))));
  }
  scenes::add_body(r, "ball", scenes::circle(radius), 1.0, {x, y + 0.002}, 0.0, 0.8);
  std::unique_ptr<PhysicsBackend> backend = make_backend(GetParam());
  backend->reset(r, settings);
  State s;
  double deepest = -1.0;
  const double dt = settings.physics_dt();
  for (int i = 0; i < 240; ++i) {  // 0.5 s: still on the slope (then a valley may stop it)
    backend->step({}, dt);
    backend->read_state(s);
    deepest = std::max(deepest, ground_penetration(r.bodies[0], s.bodies[0], settings));
  }
  const double moved = s.bodies[0].x - x;
  std::cout << "[ measured ] " << GetParam() << " ball on slope " << slope << " moved " << moved
            << " m in 0.5 s\n";
  EXPECT_LT(moved * slope, 0.0) << "the ball should roll downhill";
  EXPECT_GT(std::abs(moved), 0.01);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "deepest_m", deepest, 0.01);
}

TEST_P(TerrainConformance, BoxRestsOnABumpWithoutSinking) {
  WorldSettings settings;
  settings.terrain = generate_terrain(params(11, 0.15));
  const Terrain& t = settings.terrain;
  // The highest point.
  std::size_t top = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t.heights()[i] > t.heights()[top]) top = i;
  }
  const double x = t.x_at(top);
  RobotDescription r = scenes::box_scene(0.3, 0.15, 5.0, 0.9);
  // Bottom face 5 mm above the highest ground under it.
  double highest = -1e9;
  for (double u = x - 0.15; u <= x + 0.15; u += 0.005)
    highest = std::max(highest, settings.ground_at(u));
  r.bodies[0].position = {x, highest + 0.075 + 0.005};
  std::unique_ptr<PhysicsBackend> backend = make_backend(GetParam());
  backend->reset(r, settings);
  State s;
  double deepest = -1.0;
  const double dt = settings.physics_dt();
  for (int i = 0; i < 960; ++i) {  // 2 s
    backend->step({}, dt);
    backend->read_state(s);
    deepest = std::max(deepest, ground_penetration(r.bodies[0], s.bodies[0], settings));
  }
  std::cout << "[ measured ] " << GetParam() << " box on a bump: moved " << s.bodies[0].x - x
            << " m, y " << s.bodies[0].y << "\n";
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "deepest_m", deepest, 0.01);
  EXPECT_GT(s.bodies[0].y, settings.ground_at(s.bodies[0].x) - 0.01);  // not fallen through
}

TEST_P(TerrainConformance, FlatTerrainIsTheFlatGroundBitForBit) {
  const RobotDescription r = scenes::box_scene(0.4, 0.2, 3.0, 0.8, 0.05);
  WorldSettings a;
  WorldSettings b;
  b.terrain = generate_terrain(params(4, 0.0));
  auto run = [&](const WorldSettings& w) {
    std::unique_ptr<PhysicsBackend> backend = make_backend(GetParam());
    backend->reset(r, w);
    backend->set_external_force(0, {3.0, 0.0});
    for (int i = 0; i < 480; ++i) backend->step({}, w.physics_dt());
    State s;
    backend->read_state(s);
    return s.bodies[0];
  };
  const BodyState x = run(a), y = run(b);
  EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0);
}

TEST_P(TerrainConformance, AnchoringUsesTheTerrain) {
  std::unique_ptr<PhysicsBackend> backend = make_backend(GetParam());
  if (!backend->capabilities().foot_anchoring) GTEST_SKIP() << GetParam() << " has no anchoring";
  WorldSettings settings;
  settings.terrain = Terrain(-1.0, 0.5, {0.0, 0.1, 0.1, 0.1, 0.1, 0.0});  // a 0.1 m plateau
  settings.anchoring.enabled = true;
  RobotDescription r = scenes::box_scene(0.2, 0.1, 2.0, 0.8);
  r.bodies[0].role = BodyRole::kLeftFoot;
  r.bodies[0].position = {0.0, 0.1 + 0.05 + 0.002};  // 2 mm above the plateau
  Simulation sim(std::move(backend));
  sim.reset(r, settings);
  EXPECT_TRUE(sim.state().anchors.empty()) << "no contact is known before the first step";
  // It falls the 2 mm (20 ms) and is anchored at the first State that has it bear on the ground.
  int steps = 0;
  while (sim.state().anchors.empty() && steps < 6) {
    sim.step();
    ++steps;
  }
  ASSERT_EQ(sim.state().anchors.size(), 1u);
  EXPECT_NEAR(sim.state().anchors[0].y, 0.1, 1e-9);  // the plateau's height, exactly
  for (; steps < 60; ++steps) sim.step();
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "rest_height_error_m",
                             std::abs(sim.state().bodies[0].y - 0.15), 0.005);
}

INSTANTIATE_TEST_SUITE_P(Backends, TerrainConformance, ::testing::ValuesIn(backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace gaitlab
