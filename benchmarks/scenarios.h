// The standard scenarios of the artefact study, shared by bench-physics and the tests: each
// runs on any registered backend, with foot anchoring off or on, and returns one RunResult
// (the row of bench-physics' table, JSON and CSV).
//
//   drop        the humanoid, lifted 0.3 m, falls passively (zero springs, joint damping only):
//               settling time, rebound, bounce, penetration
//   stand       the humanoid held by its springs (k = joint max_stiffness, rest 0), 10 s:
//               foot bounce, contact events, slip, whether it stays up
//   push        the same on slippery ground (the feet's friction mixes to mu = 0.03) with a
//               smooth forward push on the pelvis, 30 sin^2(pi (t - 1 s) / 3 s) N from t = 1 s
//               to 4 s, 7 s: whether a loaded foot slides under a horizontal load while the
//               robot is held standing, and whether anchoring stops it (see below)
//   slide       a 1 kg box under gravity tilted by 40 degrees, mu = 0.5, 2 s: distance against
//               the analytic g (sin a - mu cos a) t^2 / 2
//   pendulum    a 1 m rod released horizontal from a ground pivot, 10 s: period against the
//               exact large-amplitude period, energy drift over the energy that can move (the
//               rod's start energy less its energy hanging still)
//   pendulum-large  the same rod released 80 degrees above horizontal (10 short of upright, an
//               amplitude of 170 degrees), 10 s: the same figures, where the period is 2.4 times
//               the small-angle one
//   double-pendulum
//               two 1 m, 1 kg rods, the first on a ground pivot 3 m up, the second on the
//               first's far end, released horizontal, 10 s: energy drift over the energy that
//               can move, and the time the second rod's far end first strays more than 5 cm
//               from the trajectory of the exact equations (benchmarks/reference.h, Runge-Kutta
//               at 1e-5 s; divergence_time_s, null if it never does; largest_tip_gap_m;
//               reference_energy_drift, the reference's own, over the same energy)
//   stack       five 0.2 m, 1 kg boxes one on another (built touching), and a pyramid of six (a
//               base of three 1 cm apart, two, one), 10 s each: the top box's largest sink and
//               drift (stack_top_sink_m, stack_top_drift_m, pyramid_...), whether any box turned
//               more than 0.2 rad (..._toppled), and the ground's push at the end against the
//               whole weight (..._ground_load_error); the analytic rest is 0 for each. The row's
//               probes are the stack's
//   bounce      a 1 kg ball (radius 0.1 m) dropped from rest 1 m above the ground, once per
//               restitution 0, 0.25, 0.5, 0.75 and 1 (ground restitution 0, so the contact's is
//               the ball's; it lands at 4.4 m/s, above the restitution threshold), 1.5 s each:
//               the first rebound's apex against e^2 h (rebound_m_eN, rebound_error_eN, N = e in
//               ten thousandths), and how deep the e = 0 ball rests (rest_depth_m, positive
//               below the ground); the row's probes are those of the e = 0 drop
//   gait        the open-loop walking pattern of gait_pattern(), or a controller file, 10 s:
//               distance, time upright, falls, slip per step
//   throughput  random springs every control step (fixed seed), 40 s: physics steps per second
//               through gaitlab and through a bare loop over the engine's own API
//               (physics/bare_loop.h) in the same run; overhead = raw / gaitlab
//
// "steps" are physics substeps (settings.physics_dt() each) everywhere.
//
// Why push is what it is. docs/engines.md's push (150 N on the chest for 1 s) topples the
// spring-held humanoid on every engine, anchored or not (kept as the variant push-hard), so its
// slip is that of a falling robot. A foot slides when its horizontal load exceeds mu times its
// normal load; on the ordinary ground (mu = 1 for the feet) that needs about 690 N on the
// robot, while the robot tips long before: the heel is only 6 cm behind the ankle and the
// springs are barely damped, so even 40 N on the pelvis (smooth, over 2 s) throws it over
// backwards on the rebound, on all three engines. So the feet can only be made to slide, with
// the robot standing, on slippery ground: mu = 0.03 (wet ice) slides them from 0.03 x 687 N =
// 21 N, and the 30 N peak is small enough for the anchored robot (infinite friction) to stay
// up; on the pelvis, near the centre of mass, so it mostly translates the robot; sin^2 and 3 s
// (longer than the 1.75 s sway period of the spring-held body) so it does not set it swinging.
// Measured: anchoring off, the feet slide 0.35-0.39 m (summed) and the robot stays up on every
// engine; on, under 1 mm, and it stays up. With --seconds shorter than 7 s the push is scaled
// into the shorter run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "physics/simulation.h"
#include "robots/description.h"
#include "util/value.h"

namespace gaitlab::bench {

// A metric's value, or nothing where it does not apply (null in JSON, empty in CSV).
using Metric = std::optional<double>;

// The keys every row carries, in this order (the bench-physics contract), before the
// scenario's own.
const std::vector<std::string>& standard_metric_keys();

// One control step of an episode, for plots.
struct TracePoint {
  double t = 0.0;
  double foot_x = 0.0;  // left foot's centre of mass x minus its start, m
  double foot_y = 0.0;  // left foot's lowest point above the ground, m
  double head_y = 0.0;  // head's y, m
  double angle = 0.0;   // the first joint's angle, rad (the pendulum's)
};

struct ScenarioOptions {
  double seconds = 0.0;  // > 0: replaces every scenario's own duration (tests use it)
  int substeps = 0;      // > 0: physics substeps per control step, replacing the world's
  // Engines' own options (ENGINE.KEY, physics/README.md) applied to every scenario's world
  // (bench-physics --engine-option): how a setting changes an artefact.
  std::vector<Setting> engine_options;
  int repeats = 3;  // throughput: timed runs of each loop; the minimum time is kept
  std::filesystem::path robot = default_robot_path();  // the humanoid
  std::filesystem::path controller;  // gait: replay this controller instead of the pattern
  std::uint64_t seed = 1;            // throughput: the random springs
  // The ground of every scenario (bench-physics --terrain-amplitude/--terrain-seed); flat by
  // default. The throughput scenario's bare engine loops always run on flat ground.
  TerrainParams terrain;

  static std::filesystem::path default_robot_path();
};

struct RunResult {
  std::string backend;
  std::string scenario;
  bool anchoring = false;
  std::string skipped;    // not empty: the row was not run, and this is why
  double timestep = 0.0;  // physics step, s
  int substeps = 0;       // physics steps per control step
  double seconds = 0.0;   // simulated
  long steps = 0;         // physics steps timed
  double wall_s = 0.0;    // throughput: the fastest of the repeats; otherwise the episode loop
  double steps_per_s = 0.0;
  std::vector<std::pair<std::string, Metric>> metrics;  // standard keys first
  std::string summary;                                  // a few words for the table
  std::vector<TracePoint> trace;

  Metric metric(std::string_view key) const;  // nothing if absent or null
};

struct ScenarioInfo {
  std::string name;
  std::string what;
};
// Every standard scenario, in the order bench-physics runs them.
const std::vector<ScenarioInfo>& scenarios();
// Documented variants, run only when asked for by name (or bench-physics --variants):
//   push-hard   docs/engines.md's push: 150 N on the upper torso as a 1 s step from t = 1 s, ground
//               friction as the world's (mu 1), 6 s. The humanoid falls on every engine.
const std::vector<ScenarioInfo>& variant_scenarios();
bool is_scenario(std::string_view name);  // a standard scenario or a variant

// Runs one scenario. Anchoring on a backend without Capabilities::foot_anchoring gives a row
// with `skipped` set. Throws std::invalid_argument for an unknown scenario or backend, and
// whatever loading the robot or controller throws; a physics blow-up is a result (metric
// blew_up = 1), not an exception.
RunResult run_scenario(std::string_view scenario, std::string_view backend, bool anchoring,
                       const ScenarioOptions& options);

// The open-loop gait (scenario gait without a controller): f = 1 Hz, phase p = 2 pi f t, the
// right leg half a cycle behind the left (p + pi), amplitudes ramped in linearly over the first
// second; every joint's spring has k = max_stiffness; rest angles (rad, docs/design.md's signs):
//   hip       0.20 sin p                 (flexion forward, extension back)
//   knee     -0.60 max(0, cos p)         (flexes while the hip swings forward)
//   ankle     0.05 + 0.10 max(0, cos p) - 0.05 max(0, -cos p)
//             (a slight forward lean; toes up in swing, push-off in stance)
//   shoulder -0.30 sin p (against the same side's hip), elbow 0.30, waist -0.05, neck, head 0
// It has no feedback: on every engine it takes a few steps and falls within about 2 s. What it
// measures is how the engines differ under the same open-loop drive, not walking. The knee
// amplitude is 0.60, not the 0.40 first used: with 0.40 the swing foot rose at most 7 mm (both
// feet bear the weight, so flexing a knee mostly lowers the pelvis), below the anchors' 20 mm
// release, and with anchoring on the feet stayed pinned and the robot shuffled in place for
// 10 s with no step, on ODE and Bullet (measured with anchoring off too: 7 mm; the anchor was
// not holding the foot down). With 0.60 the swing foot rises 55-75 mm before the robot falls
// with anchoring off, and 14-38 mm with it on (released, steps taken). Throws
// std::invalid_argument naming a joint the robot lacks.
struct GaitPattern {
  double frequency = 1.0;  // Hz
  double hip = 0.20;
  double knee = 0.60;
  double ankle_lean = 0.05;
  double ankle_swing = 0.10;
  double ankle_push = 0.05;
  double shoulder = 0.30;
  double elbow = 0.30;
  double waist = -0.05;
  double ramp_s = 1.0;
};
void gait_pattern(const RobotDescription& robot, double t, std::span<SpringCommand> springs,
                  const GaitPattern& pattern = {});

// The scenes, as RobotDescription values (the same as tests/data/box.toml, pendulum.toml).
RobotDescription slide_box();
// The pendulum's rod, its axis at start_angle from +x (0: horizontal, pendulum; pendulum-large:
// 80 degrees up).
RobotDescription pendulum_rod(double start_angle = 0.0);
// stack's scenes: the five boxes one on another, and the pyramid of six (the top box last).
RobotDescription box_stack();
RobotDescription box_pyramid();
// double-pendulum's two rods (1 x 0.04 m boxes, 1 kg), both horizontal.
RobotDescription double_pendulum_rods();
// bounce's ball: a 1 kg disc of radius 0.1 m at rest, its lowest point 1 m above the ground.
RobotDescription bounce_ball(double restitution);

}  // namespace gaitlab::bench
