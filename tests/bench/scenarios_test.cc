// The scenario library directly: analytic answers (each engine's figures within its bounds in
// physics/<engine>/conformance.toml) and the shape of a row.
#include "benchmarks/scenarios.h"

#include <gtest/gtest.h>

#include <cmath>

#include "physics/registry.h"
#include "tests/support/engine_bounds.h"

namespace gaitlab::bench {
namespace {

class ScenarioOnBackend : public ::testing::TestWithParam<std::string> {};

// The slide scenario's analytic check: the box under tilted gravity slides g (sin a - mu cos a) t^2
// / 2 within 5% on every backend.
TEST_P(ScenarioOnBackend, SlideMatchesTheAnalyticDistance) {
  ScenarioOptions o;
  o.seconds = 1.0;
  const RunResult r = run_scenario("slide", GetParam(), false, o);
  ASSERT_TRUE(r.skipped.empty()) << r.skipped;
  const Metric distance = r.metric("distance_m"), analytic = r.metric("analytic_m");
  ASSERT_TRUE(distance && analytic);
  EXPECT_GT(*analytic, 1.0);  // 0.5 * 9.81 * (sin 40 - 0.5 cos 40) = 1.27 m in 1 s
  EXPECT_NEAR(*r.metric("relative_error"), (*distance - *analytic) / *analytic, 1e-12);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "relative_error",
                             std::abs(*distance - *analytic) / *analytic, 0.05);
}

// A passive rod released horizontal swings with the exact large-amplitude period and keeps its
// energy, within a few per cent.
TEST_P(ScenarioOnBackend, PendulumPeriodAndEnergy) {
  ScenarioOptions o;
  o.seconds = 4.5;  // two full periods of 1.93 s
  const RunResult r = run_scenario("pendulum", GetParam(), false, o);
  ASSERT_TRUE(r.metric("period_s")) << r.summary;
  EXPECT_NEAR(*r.metric("analytic_period_s"), 1.9337, 1e-3);
  const double analytic = *r.metric("analytic_period_s");
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "period_relative_error",
                             std::abs(*r.metric("period_s") - analytic) / analytic, 0.03);
  ASSERT_TRUE(r.metric("energy_drift"));
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "energy_drift", std::abs(*r.metric("energy_drift")), 0.05);
  EXPECT_FALSE(r.metric("foot_slip_m"));  // no feet: does not apply
}

// The rod released 10 degrees from upright: the exact period is 2 pi sqrt(I / (m g d)) 2/pi
// K(sin 85 degrees) = 3.99634 s (hand calculation: I = 1 kg (1.0016 / 12 + 0.25) m^2, d = 0.5 m);
// near the top an engine's loss of energy shortens the period most.
TEST_P(ScenarioOnBackend, LargeSwingPeriodAndEnergy) {
  ScenarioOptions o;
  o.seconds = 8.5;  // two full periods
  const RunResult r = run_scenario("pendulum-large", GetParam(), false, o);
  ASSERT_TRUE(r.metric("period_s")) << r.summary;
  EXPECT_NEAR(*r.metric("analytic_period_s"), 3.99634, 1e-5);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "period_relative_error",
                             std::abs(*r.metric("period_error")), 0.03);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "energy_drift", std::abs(*r.metric("energy_drift")), 0.05);
}

// Two rods released horizontal: the engine keeps the energy that can move and follows the
// exact equations' trajectory for the first 3 s (the far end within 5 cm, where the engine's
// bound allows), and the reference itself keeps its energy.
TEST_P(ScenarioOnBackend, DoublePendulumAgainstTheExactEquations) {
  ScenarioOptions o;
  o.seconds = 3.0;
  const RunResult r = run_scenario("double-pendulum", GetParam(), false, o);
  ASSERT_TRUE(r.metric("energy_drift")) << r.summary;
  EXPECT_LT(std::abs(*r.metric("reference_energy_drift")), 1e-10);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "energy_drift", std::abs(*r.metric("energy_drift")), 0.05);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "largest_tip_gap_m", *r.metric("largest_tip_gap_m"), 0.05);
}

// Boxes at rest stay where they were put (the analytic answer: no sink, no drift, the ground
// carrying the whole weight), the five of the stack and the six of the pyramid.
TEST_P(ScenarioOnBackend, StackAndPyramidRest) {
  const RunResult r = run_scenario("stack", GetParam(), false, ScenarioOptions{});
  for (const char* key : {"stack_top_sink_m", "stack_top_drift_m", "stack_toppled",
                          "stack_ground_load_error", "pyramid_top_sink_m", "pyramid_top_drift_m",
                          "pyramid_toppled", "pyramid_ground_load_error"}) {
    ASSERT_TRUE(r.metric(key)) << key;
    EXPECT_TRUE(std::isfinite(*r.metric(key))) << key << ": " << r.summary;
  }
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "stack_top_sink_m", *r.metric("stack_top_sink_m"), 0.001);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "stack_top_drift_m", *r.metric("stack_top_drift_m"),
                             0.001);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "stack_toppled", *r.metric("stack_toppled"), 0.0);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "pyramid_top_sink_m", *r.metric("pyramid_top_sink_m"),
                             0.001);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "pyramid_top_drift_m", *r.metric("pyramid_top_drift_m"),
                             0.001);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "pyramid_ground_load_error",
                             std::abs(*r.metric("pyramid_ground_load_error")), 0.01);
}

// A ball dropped 1 m rebounds to e^2 h (a hand calculation: 0.25 m at e = 0.5), a ball with
// restitution 0 does not rebound, and it rests on the ground, not in it; every figure of the
// sweep is finite on every engine.
TEST_P(ScenarioOnBackend, BounceAgainstTheRestitution) {
  const RunResult r = run_scenario("bounce", GetParam(), false, ScenarioOptions{});
  for (const char* e : {"2500", "5000", "7500", "10000"}) {
    ASSERT_TRUE(r.metric(std::string("rebound_error_e") + e)) << e << ": " << r.summary;
    EXPECT_TRUE(std::isfinite(*r.metric(std::string("rebound_error_e") + e))) << r.summary;
  }
  const double at_half = *r.metric("rebound_m_e5000");
  EXPECT_NEAR(*r.metric("rebound_error_e5000"), (at_half - 0.25) / 0.25, 1e-12);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "rebound_relative_error_at_half",
                             std::abs(*r.metric("rebound_error_e5000")), 0.1);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "zero_restitution_rebound_m", *r.metric("rebound_m_e0"),
                             0.001);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "rest_depth_m", std::abs(*r.metric("rest_depth_m")),
                             0.001);
}

// The anchoring slip criterion (benchmarks/RESULTS.md): in stand and push, foot slip with anchoring
// on is at most a tenth of the figure with it off wherever that is above 1 mm; and push is what it
// is meant to be, a load that slides the feet (off) of a robot that stays standing (off and on).
// push runs its full 7 s (about a second per run on ODE), stand a short 2 s.
TEST_P(ScenarioOnBackend, AnchoringCutsFootSlipTenfoldInStandAndPush) {
  if (!make_backend(GetParam())->capabilities().foot_anchoring) {
    GTEST_SKIP() << "backend " << GetParam() << " has no foot anchoring";
  }
  for (const std::string scenario : {"stand", "push"}) {
    ScenarioOptions o;
    o.seconds = scenario == "stand" ? 2.0 : 0.0;
    const RunResult off = run_scenario(scenario, GetParam(), false, o);
    const RunResult on = run_scenario(scenario, GetParam(), true, o);
    ASSERT_TRUE(off.metric("foot_slip_m") && on.metric("foot_slip_m")) << scenario;
    const double slip_off = *off.metric("foot_slip_m"), slip_on = *on.metric("foot_slip_m");
    SCOPED_TRACE(scenario + ": off " + off.summary + "; on " + on.summary);
    // The criterion applies where the slip without anchoring is above 1 mm.
    EXPECT_WITHIN_ENGINE_BOUND(
        GetParam(), scenario + "_foot_slip_anchored_m", slip_on,
        slip_off > 0.001 ? 0.1 * slip_off : ::gaitlab::testing::kNoRequirement);
    if (scenario == "push") {
      EXPECT_GT(slip_off, 0.05) << "the push no longer slides the feet: " << off.summary;
      EXPECT_EQ(*off.metric("fell"), 0.0) << off.summary;
      EXPECT_EQ(*on.metric("fell"), 0.0) << on.summary;
      EXPECT_NEAR(*off.metric("foot_mu"), 0.03, 1e-12);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, ScenarioOnBackend, ::testing::ValuesIn(backend_names()),
                         [](const auto& p) { return p.param; });

// A registered backend for the tests that need one, whichever it is.
const std::string& any_backend() {
  return backend_names().front();
}

TEST(Scenarios, EveryRowCarriesTheStandardKeysFirst) {
  ScenarioOptions o;
  o.seconds = 0.2;
  const RunResult r = run_scenario("stand", any_backend(), false, o);
  const auto& keys = standard_metric_keys();
  ASSERT_GE(r.metrics.size(), keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(r.metrics[i].first, keys[i]);
  EXPECT_TRUE(r.metric("foot_slip_m"));
  EXPECT_FALSE(r.metric("energy_drift"));  // a driven scene: does not apply
  EXPECT_EQ(r.steps, 12L * r.substeps);    // 0.2 s of 1/60 s control steps
}

TEST(Scenarios, UnknownScenarioNamesTheKnownOnes) {
  try {
    run_scenario("hop", any_backend(), false, {});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown scenario 'hop' (known: drop, stand"),
              std::string::npos)
        << e.what();
  }
}

// The variant keeps docs/engines.md's push, outside the standard list (the contract's seven,
// pendulum-large, double-pendulum, stack and bounce).
TEST(Scenarios, PushHardIsAVariantOutsideTheStandardList) {
  EXPECT_EQ(scenarios().size(), 11u);
  for (const ScenarioInfo& s : scenarios()) EXPECT_NE(s.name, "push-hard");
  EXPECT_TRUE(is_scenario("push-hard"));
  ScenarioOptions o;
  o.seconds = 0.5;
  const RunResult r = run_scenario("push-hard", any_backend(), false, o);
  EXPECT_EQ(*r.metric("push_force_n"), 150.0);
  EXPECT_NEAR(*r.metric("foot_mu"), 1.0, 1e-12);
}

// Each backend's bare loop (physics/<engine>/<engine>_bare_loop.cc) builds the very scene the
// backend builds: it ends where gaitlab does, bit for bit where the engine's bound is 0. If
// this fails after a change to a backend, update its bare loop to match, or the overhead
// figure no longer compares like with like.
TEST_P(ScenarioOnBackend, ThroughputBareLoopReproducesGaitlab) {
  if (bare_loop(GetParam()) == nullptr) {
    GTEST_SKIP() << "backend " << GetParam() << " has no bare loop";
  }
  ScenarioOptions o;
  o.seconds = 1.0;
  o.repeats = 1;
  const RunResult r = run_scenario("throughput", GetParam(), false, o);
  ASSERT_TRUE(r.metric("raw_steps_per_s")) << r.summary;
  EXPECT_GT(*r.metric("overhead"), 0.0);
  EXPECT_GT(*r.metric("overhead_cpu"), 0.0);
  EXPECT_WITHIN_ENGINE_BOUND(GetParam(), "final_com_diff_m", *r.metric("raw_final_com_diff_m"),
                             ::gaitlab::testing::kNoRequirement);
}

}  // namespace
}  // namespace gaitlab::bench
