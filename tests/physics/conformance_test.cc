// The conformance suite: one set of physical checks, run on every registered backend
// (ctest shows e.g. Backends/Conformance.FreeFall/box2d). Each test asserts an analytic
// answer, not a golden number. Each figure is held to two bounds: the engine's own, set from
// the residual measured on that engine (physics/<engine>/conformance.toml, about ten times
// above it; tests/support/engine_bounds.h), and the test's requirement, the engine-neutral
// bound every engine must meet (an engine that cannot says why in its file: shortfall). Every
// test prints what it measured ("[ measured ]" lines, also recorded as test properties).
//
// Some engine parameters were chosen by measuring on a scene of this suite (the hinge limits
// on JointLimitsHold, Bullet's bounce on RestitutionAndItsThreshold, its split impulse on
// DroppedBoxSettles, Box2D's skin on ShapesRestOnTheirOutline); each such scene has a held-out
// twin of other sizes, masses, speeds or heights (the tests named ...HeldOut) with its own
// bounds, so that the parameter is also checked on a scene it was not tuned on.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "physics/backend.h"
#include "physics/engine_rules.h"
#include "physics/error.h"
#include "physics/geometry.h"
#include "physics/registry.h"
#include "physics/settings.h"
#include "physics/simulation.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "tests/physics/scenes.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/engine_bounds.h"
#include "tests/support/subprocess.h"
#include "util/format.h"

namespace gaitlab {
namespace {

std::filesystem::path source_path(const char* relative) {
  return std::filesystem::path(GAITLAB_SOURCE_DIR) / relative;
}

constexpr double kG = 9.81;

class Conformance : public ::testing::TestWithParam<std::string> {
 protected:
  std::string_view backend_name() const { return GetParam(); }

  // Builds a fresh backend for `robot` (kept alive by the fixture).
  PhysicsBackend& start(RobotDescription robot, WorldSettings settings,
                        std::span<const BodyState> initial = {}) {
    robot_ = std::move(robot);
    settings_ = settings;
    backend_ = make_backend(backend_name());
    backend_->reset(robot_, settings_, initial);
    torques_.assign(robot_.joints.size(), 0.0);
    return *backend_;
  }

  // Steps the backend at the physics rate for `seconds`, calling `each` after every step.
  void run(double seconds, const std::function<void()>& each = {}) {
    const double dt = settings_.physics_dt();
    const int n = static_cast<int>(std::lround(seconds / dt));
    for (int i = 0; i < n; ++i) {
      backend_->step(torques_, dt);
      if (each) each();
    }
  }

  State read() const {
    State s;
    backend_->read_state(s);
    return s;
  }

  // Prints and records a figure that has no bound of its own.
  void measured(const std::string& what, double value) {
    std::cout << "[ measured ] " << backend_name() << " "
              << ::testing::UnitTest::GetInstance()->current_test_info()->name() << ": " << what
              << " = " << value << "\n";
    ::testing::Test::RecordProperty(what, std::to_string(value));
  }

  RobotDescription robot_;
  WorldSettings settings_;
  std::unique_ptr<PhysicsBackend> backend_;
  std::vector<double> torques_;
};

// Checks a figure against this engine's bound for it and the test's requirement.
#define EXPECT_BOUND(key, value, requirement) \
  EXPECT_WITHIN_ENGINE_BOUND(backend_name(), key, value, requirement)

WorldSettings zero_gravity() {
  WorldSettings s;
  s.gravity = {0.0, 0.0};
  return s;
}

// ---------------------------------------------------------------------------------------------
// Mass properties, checked physically in zero gravity.

// A force F at the centre of mass gives a = F / m.
TEST_P(Conformance, MassFromForce) {
  RobotDescription r;
  scenes::add_body(r, "box", scenes::box(0.3, 0.2), 2.5, {0.0, 5.0});
  start(r, zero_gravity());
  const Vec2 force{4.0, -3.0};
  backend_->set_external_force(0, force);
  const double t = 1.0;
  run(t);
  const State s = read();
  const double m = robot_.bodies[0].mass.mass;
  // Velocity is exact under any first-order integrator with a constant force.
  const double ax = s.bodies[0].vx / t, ay = s.bodies[0].vy / t;
  const double err =
      std::hypot(ax - force.x / m, ay - force.y / m) / std::hypot(force.x, force.y) * m;
  // Round-off alone: float in Box2D, double in ODE and Bullet.
  EXPECT_BOUND("acceleration_relative_error", err, 2e-5);
  EXPECT_BOUND("spin_rad_per_s", std::abs(s.bodies[0].omega), 1e-6);
}

// Two bodies pinned at their common centre of mass: a joint torque tau spins each about its
// own centre with omega = tau t / I (the parent the other way), and the centres stay put only
// if the engine has them where the description says. The child is a triangle, whose centre
// of mass is not its origin.
TEST_P(Conformance, InertiaAndCenterFromTorque) {
  RobotDescription r;
  const Shape tri = scenes::polygon({{0.0, 0.0}, {0.4, 0.0}, {0.0, 0.2}});
  const int child = scenes::add_body(r, "triangle", tri, 1.5, {0.0, 3.0}, 0.2);
  const Vec2 com = to_world(r.bodies[child].mass.center, r.bodies[child].position, 0.2);
  // The parent: a box centred on the triangle's centre of mass.
  RobotDescription full;
  const int parent = scenes::add_body(full, "box", scenes::box(0.3, 0.1), 2.0, com);
  full.bodies.push_back(r.bodies[child]);
  scenes::add_joint(full, "pin", parent, 1, com);
  start(full, zero_gravity());
  const double tau = 0.05, t = 0.5;
  torques_ = {tau};
  run(t);
  const State s = read();
  const double ic = robot_.bodies[1].mass.inertia, ip = robot_.bodies[0].mass.inertia;
  const double err_c = std::abs(s.bodies[1].omega - tau * t / ic) / (tau * t / ic);
  const double err_p = std::abs(s.bodies[0].omega + tau * t / ip) / (tau * t / ip);
  const Vec2 c_now = center_of_mass(robot_.bodies[1], s.bodies[1]);
  const double drift = std::hypot(c_now.x - com.x, c_now.y - com.y);
  EXPECT_BOUND("omega_relative_error", std::max(err_c, err_p), 3e-5);
  EXPECT_BOUND("center_of_mass_drift_m", drift, 2e-6);
}

// A body pivoted on the ground at its described centre of mass does not swing under gravity.
TEST_P(Conformance, BalancedOnItsCenterOfMass) {
  RobotDescription r;
  const Shape tri = scenes::polygon({{0.0, 0.0}, {0.6, 0.0}, {0.0, 0.3}});
  scenes::add_body(r, "triangle", tri, 1.0, {0.0, 2.0}, 0.0);
  const Vec2 com = to_world(r.bodies[0].mass.center, r.bodies[0].position, 0.0);
  scenes::add_joint(r, "pin", kGround, 0, com);
  start(r, WorldSettings{});
  double worst = 0.0;
  run(2.0, [&] {
    const State s = read();
    worst = std::max(worst, std::abs(s.bodies[0].angle));
  });
  // Pivoted 1 cm off the centre it would swing by radians within 2 s.
  EXPECT_BOUND("largest_swing_rad", worst, 1e-5);
}

// ---------------------------------------------------------------------------------------------
// Free fall and the pendulum.

TEST_P(Conformance, FreeFall) {
  const double y0 = 10.0;
  RobotDescription r;
  scenes::add_body(r, "ball", scenes::box(0.2, 0.2), 1.0, {0.0, y0});
  start(r, WorldSettings{});
  const double t = 1.0;
  run(t);
  const State s = read();
  const double drop = y0 - s.bodies[0].y, expected = 0.5 * kG * t * t;
  const double err = std::abs(drop - expected) / expected;
  const double err_v = std::abs(-s.bodies[0].vy - kG * t) / (kG * t);
  // Symplectic Euler drops g t^2 (1 + dt / t) / 2, 2.1e-3 too far: a systematic error, so
  // the engines' bounds are a little above it, not ten times; the specified bound is 1%.
  EXPECT_BOUND("drop_relative_error", err, 0.01);
  EXPECT_BOUND("speed_relative_error", err_v, 2e-5);
  EXPECT_BOUND("sideways_drift_m", std::abs(s.bodies[0].x), 1e-9);
}

// The period of the joint angle's oscillation about `center`, from its crossings of it over
// `seconds`.
double measure_period(PhysicsBackend& b, std::vector<double>& torques, double dt, double seconds,
                      double center = 0.0) {
  std::vector<JointState> j(1);
  double prev = 0.0, first = -1.0, last = -1.0;
  int crossings = 0;
  b.read_joints(j);
  prev = j[0].angle - center;
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 1; i <= n; ++i) {
    b.step(torques, dt);
    b.read_joints(j);
    const double a = j[0].angle - center;
    if ((prev < 0.0) != (a < 0.0)) {
      const double t = (i - 1 + prev / (prev - a)) * dt;  // linear interpolation
      if (first < 0.0) first = t;
      last = t;
      ++crossings;
    }
    prev = a;
  }
  if (crossings < 3) return std::numeric_limits<double>::quiet_NaN();
  return 2.0 * (last - first) / (crossings - 1);
}

// The period of a physical pendulum swinging `amplitude` rad each way: the small-swing period
// 2 pi sqrt(I / (m g d)) times the series 1 + a^2 / 16 + 11 a^4 / 3072 (the next term is
// a^6 / 10^4: 1.6e-12 at 0.05 rad), so that what remains is the engine's own error.
double pendulum_period(double i_pivot, double mass, double g, double d, double amplitude) {
  const double a2 = amplitude * amplitude;
  return 2.0 * std::numbers::pi * std::sqrt(i_pivot / (mass * g * d)) *
         (1.0 + a2 / 16.0 + 11.0 * a2 * a2 / 3072.0);
}

TEST_P(Conformance, PendulumPeriod) {
  const double length = 1.0, width = 0.05, mass = 2.0;
  RobotDescription r = scenes::pendulum_scene(length, width, mass, {0.0, 2.0});
  // Start 0.05 rad off the hanging pose; the joint's reference is the hanging pose, so the
  // joint angle oscillates about zero.
  const double a0 = 0.05;
  BodyState start_pose;
  const Vec2 p = Vec2{0.0, 2.0} + rotate({0.0, -0.5 * length}, a0);
  start_pose.x = p.x;
  start_pose.y = p.y;
  start_pose.angle = a0;
  const std::vector<BodyState> initial = {start_pose};
  start(r, WorldSettings{}, initial);
  const BodyDesc& rod = robot_.bodies[0];
  const double d = 0.5 * length;
  const double i_pivot = rod.mass.inertia + mass * d * d;
  const double expected = pendulum_period(i_pivot, mass, kG, d, a0);
  const double period = measure_period(*backend_, torques_, settings_.physics_dt(), 10.0);
  const double err = std::abs(period - expected) / expected;
  measured("period s", period);
  ASSERT_TRUE(std::isfinite(period)) << "the pendulum did not swing";
  EXPECT_BOUND("period_relative_error", err, 2e-3);
}

// The same from tests/data/pendulum.toml: its one joint's period for a small swing about the
// hanging pose, from the file's own geometry.
TEST_P(Conformance, PendulumFilePeriod) {
  RobotDescription r = load_robot(source_path("tests/data/pendulum.toml"));
  ASSERT_EQ(r.joints.size(), 1u);
  const JointDesc& j = r.joints[0];
  ASSERT_TRUE(j.parent == kGround || r.bodies[j.parent].fixed);
  const BodyDesc& bob = r.bodies[j.child];
  int dynamic = 0;
  for (const BodyDesc& b : r.bodies) dynamic += b.fixed ? 0 : 1;
  ASSERT_EQ(dynamic, 1) << "a pendulum of one swinging body";
  // Swing the bob about the pivot so that its centre of mass hangs 0.05 rad off straight down.
  const Vec2 pivot = j.anchor;
  const Vec2 com = to_world(bob.mass.center, bob.position, bob.angle);
  const double d = std::hypot(com.x - pivot.x, com.y - pivot.y);
  const double now = std::atan2(com.x - pivot.x, -(com.y - pivot.y));  // from straight down
  const double turn = 0.05 - now;
  std::vector<BodyState> initial(r.bodies.size());
  for (std::size_t i = 0; i < r.bodies.size(); ++i) {
    initial[i].x = r.bodies[i].position.x;
    initial[i].y = r.bodies[i].position.y;
    initial[i].angle = r.bodies[i].angle;
  }
  const Vec2 origin = pivot + rotate(bob.position - pivot, turn);
  initial[j.child] = BodyState{origin.x, origin.y, bob.angle + turn};
  WorldSettings settings = world_for(r);
  const double g = std::hypot(settings.gravity.x, settings.gravity.y);
  start(r, settings, initial);
  // The joint angle oscillates about the hanging pose's angle: measure crossings of that.
  const double hang = -now;  // joint angle at the hanging pose
  const double i_pivot = bob.mass.inertia + bob.mass.mass * d * d;
  const double expected = pendulum_period(i_pivot, bob.mass.mass, g, d, 0.05);
  const double period = measure_period(*backend_, torques_, settings_.physics_dt(), 10.0, hang);
  ASSERT_TRUE(std::isfinite(period)) << "the pendulum did not swing";
  const double err = std::abs(period - expected) / expected;
  measured("period s", period);
  EXPECT_BOUND("period_relative_error", err, 2e-3);
}

// ---------------------------------------------------------------------------------------------
// Joints.

// A torque ten times the joint's strength, one way then the other, against the limits.
TEST_P(Conformance, JointLimitsHold) {
  const double lower = -0.3, upper = 0.4;
  RobotDescription r = scenes::pendulum_scene(0.8, 0.05, 1.5, {0.0, 2.0}, lower, upper);
  r.joints[0].max_torque = 30.0;
  start(r, WorldSettings{});
  std::vector<JointState> j(1);
  double excess = 0.0, reached_upper = -1.0, reached_lower = 1.0;
  const auto track = [&] {
    backend_->read_joints(j);
    excess = std::max({excess, j[0].angle - upper, lower - j[0].angle});
    reached_upper = std::max(reached_upper, j[0].angle);
    reached_lower = std::min(reached_lower, j[0].angle);
  };
  torques_ = {10.0 * r.joints[0].max_torque};
  run(1.0, track);
  torques_ = {-10.0 * r.joints[0].max_torque};
  run(1.0, track);
  EXPECT_GT(reached_upper, upper - 0.01) << "the torque did not drive the joint to its limit";
  EXPECT_LT(reached_lower, lower + 0.01);
  // "A small tolerance" is taken as 0.02 rad (about 1 degree).
  EXPECT_BOUND("excess_rad", excess, 0.02);
}

// Held out for the limits' tuning on JointLimitsHold (Bullet's limit bias 1 and stop ERP 0.8,
// and the stops engaged a step early on ODE and Bullet): a limit between two moving bodies,
// a link below a swinging heavier one, other limits, torques of 6 and 10 times the strength,
// and a physics step twice as long (1/240 s). What a torque adds within one step past an
// engaged stop, torque dt^2 / I, is 4.8e-3 rad here at 10 times (4.1e-3 in JointLimitsHold).
TEST_P(Conformance, JointLimitsHoldHeldOut) {
  const double lower = -1.2, upper = 0.15;
  RobotDescription r = scenes::pendulum_scene(0.5, 0.06, 3.0, {0.0, 2.0});
  const int link = scenes::add_body(r, "link", scenes::box(0.04, 0.3), 1.2, {0.0, 1.35});
  const int knee = scenes::add_joint(r, "knee", 0, link, {0.0, 1.5});
  r.joints[knee].limited = true;
  r.joints[knee].lower = lower;
  r.joints[knee].upper = upper;
  r.joints[knee].max_torque = 1.0;
  WorldSettings settings;
  settings.substeps = 4;
  start(r, settings);
  std::vector<JointState> j(2);
  double excess = 0.0, reached_upper = -1.0, reached_lower = 1.0;
  const auto track = [&] {
    backend_->read_joints(j);
    excess = std::max({excess, j[1].angle - upper, lower - j[1].angle});
    reached_upper = std::max(reached_upper, j[1].angle);
    reached_lower = std::min(reached_lower, j[1].angle);
  };
  for (const double times : {10.0, -6.0, 6.0, -10.0}) {
    torques_ = {0.0, times * r.joints[knee].max_torque};
    run(0.5, track);
  }
  EXPECT_GT(reached_upper, upper - 0.01) << "the torque did not drive the joint to its limit";
  EXPECT_LT(reached_lower, lower + 0.01);
  EXPECT_BOUND("excess_rad", excess, 0.02);
}

// A positive torque makes the joint angle increase, and angle = child angle - parent angle -
// reference angle, rate = child omega - parent omega, at every step.
TEST_P(Conformance, JointAngleSignConvention) {
  RobotDescription r;
  const int p = scenes::add_body(r, "parent", scenes::box(0.4, 0.1), 2.0, {0.0, 3.0}, 0.3);
  const Vec2 tip = to_world({0.2, 0.0}, {0.0, 3.0}, 0.3);
  const Vec2 c_pos = tip + rotate({0.15, 0.0}, -0.4);
  const int c = scenes::add_body(r, "child", scenes::box(0.3, 0.08), 1.0, c_pos, -0.4);
  scenes::add_joint(r, "hinge", p, c, tip);
  ASSERT_NEAR(r.joints[0].reference_angle, -0.7, 1e-12);
  start(r, zero_gravity());
  torques_ = {0.5};
  double worst_angle = 0.0, worst_rate = 0.0;
  State s;
  run(0.5, [&] {
    backend_->read_state(s);
    const double expect_angle = s.bodies[c].angle - s.bodies[p].angle - r.joints[0].reference_angle;
    const double expect_rate = s.bodies[c].omega - s.bodies[p].omega;
    worst_angle = std::max(worst_angle, std::abs(s.joints[0].angle - expect_angle));
    worst_rate = std::max(worst_rate, std::abs(s.joints[0].rate - expect_rate));
  });
  measured("joint angle after +0.5 N m for 0.5 s", s.joints[0].angle);
  EXPECT_GT(s.joints[0].angle, 0.05);
  EXPECT_GT(s.joints[0].rate, 0.0);
  EXPECT_GT(s.bodies[c].omega, 0.0) << "the child turns counter-clockwise";
  EXPECT_LT(s.bodies[p].omega, 0.0) << "the parent gets the reaction";
  // joint angle minus (child - parent - reference), rate minus (child - parent omega).
  EXPECT_BOUND("angle_residual_rad", worst_angle, 1e-5);
  EXPECT_BOUND("rate_residual_rad_per_s", worst_rate, 1e-5);

  // The same with the ground as parent.
  RobotDescription g = scenes::pendulum_scene(0.5, 0.05, 1.0, {0.0, 2.0});
  start(g, zero_gravity());
  torques_ = {0.2};
  run(0.25);
  backend_->read_state(s);
  EXPECT_GT(s.joints[0].angle, 0.0);
  EXPECT_GT(s.bodies[0].omega, 0.0);
  EXPECT_BOUND("ground_parent_angle_residual_rad",
               std::abs(s.joints[0].angle - (s.bodies[0].angle - g.joints[0].reference_angle)),
               1e-5);
}

// ---------------------------------------------------------------------------------------------
// Prismatic joints: a mass on a sprung slide (the leg's shock absorber), its spring and damper
// computed by the engine-neutral Simulation at every substep and applied through each engine's
// own prismatic joint.

// A 2 kg box on a prismatic joint to the ground along a tilted axis (30 degrees), in zero
// gravity, with spring k and damper c; started `offset` m along the axis from the spring's rest.
struct SprungMass {
  RobotDescription robot;
  std::vector<BodyState> initial;
  double mass = 2.0, k = 200.0;
};
SprungMass sprung_mass(double damping, double offset, double lower = 0.0, double upper = 0.0) {
  SprungMass m;
  const Vec2 at{0.3, 1.5};
  scenes::add_body(m.robot, "mass", scenes::box(0.2, 0.1), m.mass, at, 0.4);
  const double tilt = std::numbers::pi / 6.0;
  scenes::add_prismatic_joint(m.robot, "slide", kGround, 0, at, {std::cos(tilt), std::sin(tilt)},
                              m.k, damping, lower, upper);
  m.robot.name = "sprung_mass";
  BodyState s;
  s.x = at.x + offset * std::cos(tilt);
  s.y = at.y + offset * std::sin(tilt);
  s.angle = 0.4;
  m.initial = {s};
  return m;
}

// The joint position at every control step of `seconds` of a Simulation over this backend.
std::vector<double> joint_positions(Simulation& sim, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / sim.settings().control_dt));
  std::vector<double> x;
  x.push_back(sim.state().joints[0].angle);
  for (int i = 0; i < n; ++i) {
    sim.step();
    x.push_back(sim.state().joints[0].angle);
  }
  return x;
}

// The zero crossings of a joint position sampled every dt (linearly interpolated): the first and
// last crossing times and their count; period() is two half-periods apart on average.
struct Oscillation {
  double first = -1.0, last = -1.0;
  int crossings = 0;
  double period() const { return 2.0 * (last - first) / (crossings - 1); }
};

Oscillation zero_crossings(const std::vector<double>& x, double dt) {
  Oscillation o;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if ((x[i - 1] < 0.0) == (x[i] < 0.0)) continue;
    const double t = (static_cast<double>(i) - 1.0 + x[i - 1] / (x[i - 1] - x[i])) * dt;
    if (o.first < 0.0) o.first = t;
    o.last = t;
    ++o.crossings;
  }
  return o;
}

// Undamped: the period is 2 pi sqrt(m / k) (0.628 s), measured from the zero crossings over 10 s.
TEST_P(Conformance, PrismaticSpringPeriod) {
  SprungMass m = sprung_mass(0.0, 0.05);
  Simulation sim(make_backend(backend_name()));
  sim.reset(m.robot, zero_gravity(), m.initial);
  const double dt = sim.settings().control_dt;
  const std::vector<double> x = joint_positions(sim, 10.0);
  const Oscillation o = zero_crossings(x, dt);
  ASSERT_GE(o.crossings, 3) << "the mass did not oscillate";
  const double period = o.period();
  const double expected = 2.0 * std::numbers::pi * std::sqrt(m.mass / m.k);
  measured("period s", period);
  EXPECT_BOUND("period_relative_error", std::abs(period - expected) / expected, 1e-3);
}

// Damped (damping ratio 0.05): successive peaks fall by the logarithmic decrement
// 2 pi z / sqrt(1 - z^2), each peak found by a parabola through its three samples.
TEST_P(Conformance, PrismaticDampingDecay) {
  const double zeta = 0.05;
  SprungMass probe = sprung_mass(0.0, 0.0);
  const double c = 2.0 * zeta * std::sqrt(probe.k * probe.mass);
  SprungMass m = sprung_mass(c, 0.05);
  Simulation sim(make_backend(backend_name()));
  sim.reset(m.robot, zero_gravity(), m.initial);
  const std::vector<double> x = joint_positions(sim, 6.0);
  std::vector<double> peaks;
  for (std::size_t i = 1; i + 1 < x.size(); ++i) {
    if (!(x[i] > x[i - 1] && x[i] >= x[i + 1] && x[i] > 0.0)) continue;
    const double a = 0.5 * (x[i - 1] + x[i + 1]) - x[i], b = 0.5 * (x[i + 1] - x[i - 1]);
    peaks.push_back(x[i] - b * b / (4.0 * a));
  }
  ASSERT_GE(peaks.size(), 5u) << "the mass did not oscillate";
  const double decrement =
      std::log(peaks.front() / peaks.back()) / static_cast<double>(peaks.size() - 1);
  const double expected = 2.0 * std::numbers::pi * zeta / std::sqrt(1.0 - zeta * zeta);
  measured("log decrement", decrement);
  EXPECT_BOUND("decrement_relative_error", std::abs(decrement - expected) / expected, 0.01);
}

// A force ten times the spring's at the limits, one way then the other: the slide stops at its
// limits, and the force's sign is the convention's (positive pushes the child along +axis).
TEST_P(Conformance, PrismaticLimitsHold) {
  const double lower = -0.04, upper = 0.02;
  SprungMass m = sprung_mass(0.0, 0.0, lower, upper);
  Simulation sim(make_backend(backend_name()));
  sim.reset(m.robot, zero_gravity(), m.initial);
  double excess = 0.0, reached_upper = -1.0, reached_lower = 1.0;
  const auto run_for = [&](double seconds) {
    for (int i = 0; i < static_cast<int>(std::lround(seconds / sim.settings().control_dt)); ++i) {
      sim.step();
      const double x = sim.state().joints[0].angle;
      excess = std::max({excess, x - upper, lower - x});
      reached_upper = std::max(reached_upper, x);
      reached_lower = std::min(reached_lower, x);
    }
  };
  const double force = 10.0 * m.k * std::max(-lower, upper);
  sim.extra_torques()[0] = force;
  run_for(1.0);
  sim.extra_torques()[0] = -force;
  run_for(1.0);
  EXPECT_GT(reached_upper, upper - 1e-3) << "the force did not drive the slide to its limit";
  EXPECT_LT(reached_lower, lower + 1e-3);
  measured("reached upper m", reached_upper);
  EXPECT_BOUND("excess_m", excess, 2e-3);
}

// Motion off the axis is blocked: under gravity across the tilted axis, a sideways push and the
// torque of both about the anchor (a corner of the box, not its centre of mass), the anchor
// stays on the axis's line and the box keeps its angle while it slides and bounces.
TEST_P(Conformance, PrismaticBlocksMotionOffTheAxis) {
  SprungMass m;
  const Vec2 at{0.3, 1.5}, corner{0.4, 1.55};
  scenes::add_body(m.robot, "mass", scenes::box(0.2, 0.1), m.mass, at, 0.0);
  const Vec2 axis{std::cos(std::numbers::pi / 6.0), std::sin(std::numbers::pi / 6.0)};
  scenes::add_prismatic_joint(m.robot, "slide", kGround, 0, corner, axis, m.k, 0.0);
  Simulation sim(make_backend(backend_name()));
  sim.reset(m.robot, WorldSettings{});
  sim.backend().set_external_force(0, {-15.0, 5.0});
  const Vec2 local = m.robot.joints[0].local_anchor_child;
  double off_axis = 0.0, turn = 0.0, travel = 0.0;
  for (int i = 0; i < 120; ++i) {
    sim.step();
    const BodyState& b = sim.state().bodies[0];
    const Vec2 d = to_world(local, {b.x, b.y}, b.angle) - corner;
    off_axis = std::max(off_axis, std::abs(-axis.y * d.x + axis.x * d.y));
    turn = std::max(turn, std::abs(b.angle));
    travel = std::max(travel, std::abs(sim.state().joints[0].angle));
  }
  EXPECT_GT(travel, 0.01) << "the slide did not move";
  EXPECT_BOUND("off_axis_m", off_axis, 1e-3);
  EXPECT_BOUND("turn_rad", turn, 1e-3);
}

// An actuated prismatic joint takes its spring from the controller (Simulation::springs, in
// N/m and m) and its damper from the description: a mass hanging on a vertical slide settles
// where the spring carries its weight, x = rest - m g / k, and the spring's force is clamped
// to max_force (here below the weight: the mass then rests on the lower limit).
TEST_P(Conformance, ActuatedPrismaticSpringCarriesTheWeight) {
  RobotDescription r;
  r.name = "actuated_slide";
  const double m = 2.0, k = 2000.0, rest = 0.01;
  scenes::add_body(r, "mass", scenes::box(0.2, 0.1), m, {0.0, 1.0});
  scenes::add_prismatic_joint(r, "slide", kGround, 0, {0.0, 1.0}, {0.0, 1.0}, 0.0, 60.0, -0.1,
                              0.05);
  JointDesc& j = r.joints[0];
  j.actuated = true;
  j.max_stiffness = 5000.0;
  j.max_torque = 1000.0;
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, WorldSettings{});
  sim.springs()[0] = {k, rest};
  for (int i = 0; i < 180; ++i) sim.step();
  const double expected = rest - m * kG / k;
  EXPECT_BOUND("rest_position_error_m", std::abs(sim.state().joints[0].angle - expected), 1e-4);
  // A force limit below the weight: the spring cannot hold it, the limit does.
  r.joints[0].max_torque = 0.5 * m * kG;
  sim.reset(r, WorldSettings{});
  sim.springs()[0] = {k, rest};
  for (int i = 0; i < 180; ++i) sim.step();
  EXPECT_BOUND("clamped_at_limit_error_m", std::abs(sim.state().joints[0].angle - (-0.1)), 2e-3);
}

// Two free bodies joined by a sprung slide (zero gravity) oscillate against each other with
// the period 2 pi sqrt(mu / k) of their reduced mass mu: the parent gets the reaction.
TEST_P(Conformance, PrismaticPairPeriod) {
  RobotDescription r;
  r.name = "sprung_pair";
  const double m1 = 3.0, m2 = 1.0, k = 300.0;
  // Both centres of mass on the axis's line, so that sliding gives the pair no spin.
  const Vec2 top{0.0, 2.0}, along = rotate({0.0, -1.0}, 0.2);
  const Vec2 bottom = top + 0.4 * along, shifted = bottom + 0.03 * along;
  scenes::add_body(r, "upper", scenes::box(0.1, 0.3), m1, top, 0.2);
  scenes::add_body(r, "lower", scenes::box(0.1, 0.3), m2, bottom, 0.2);
  scenes::add_prismatic_joint(r, "shock", 0, 1, top + 0.2 * along, {0.0, -1.0}, k, 0.0);
  std::vector<BodyState> initial(2);
  initial[0] = BodyState{top.x, top.y, 0.2};
  initial[1] = BodyState{shifted.x, shifted.y, 0.2};
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, zero_gravity(), initial);
  const double dt = sim.settings().control_dt;
  const std::vector<double> x = joint_positions(sim, 5.0);
  const Oscillation o = zero_crossings(x, dt);
  ASSERT_GE(o.crossings, 3) << "the pair did not oscillate";
  const double period = o.period();
  const double expected = 2.0 * std::numbers::pi * std::sqrt(m1 * m2 / (m1 + m2) / k);
  measured("period s", period);
  EXPECT_BOUND("period_relative_error", std::abs(period - expected) / expected, 1e-3);
  // The pair's centre of mass stays where it was: no net force from the joint.
  const State& s = sim.state();
  const Vec2 c1 = center_of_mass(r.bodies[0], s.bodies[0]),
             c2 = center_of_mass(r.bodies[1], s.bodies[1]);
  const Vec2 c0 = (1.0 / (m1 + m2)) * (m1 * top + m2 * shifted);
  const Vec2 c = (1.0 / (m1 + m2)) * (m1 * c1 + m2 * c2);
  EXPECT_BOUND("center_of_mass_drift_m", std::hypot(c.x - c0.x, c.y - c0.y), 1e-4);
}

// ---------------------------------------------------------------------------------------------
// Contact and friction.

// A box on flat ground with gravity tilted by a: stays put when tan a < mu, slides with
// acceleration g (sin a - mu cos a) when tan a > mu.
TEST_P(Conformance, FrictionOnTiltedGravity) {
  double worst_stick = 0.0, worst_slide = 0.0;
  for (const double mu : {0.3, 0.6, 1.0}) {
    for (const double ratio : {0.7, 1.5}) {
      for (const bool split : {false, true}) {
        SCOPED_TRACE("mu " + std::to_string(mu) + ", tan a / mu " + std::to_string(ratio) +
                     (split ? ", body and ground differ" : ""));
        const double a = std::atan(ratio * mu);
        WorldSettings settings;
        settings.gravity = {kG * std::sin(a), -kG * std::cos(a)};
        // Both sides mu, or ground 1.2 and body mu^2 / 1.2: either way mix_friction gives mu.
        settings.ground_friction = split ? 1.2 : mu;
        const double body_mu = split ? mu * mu / 1.2 : mu;
        ASSERT_NEAR(mix_friction(body_mu, settings.ground_friction), mu, 1e-12);
        start(scenes::box_scene(0.4, 0.2, 5.0, body_mu), settings);
        const double x0 = read().bodies[0].x;
        if (ratio < 1.0) {
          run(2.0);
          const double moved = std::abs(read().bodies[0].x - x0);
          worst_stick = std::max(worst_stick, moved);
        } else {
          run(0.5);
          const double v1 = read().bodies[0].vx;
          run(1.0);
          const double v2 = read().bodies[0].vx;
          const double expected = kG * (std::sin(a) - mu * std::cos(a));
          worst_slide = std::max(worst_slide, std::abs((v2 - v1) / 1.0 - expected) / expected);
        }
      }
    }
  }
  // The bounds are 1 mm and 5%.
  EXPECT_BOUND("creep_while_sticking_m", worst_stick, 4e-4);
  EXPECT_BOUND("sliding_acceleration_relative_error", worst_slide, 0.035);
}

// Infinite friction holds the box even on a slope steeper than any finite mu we test.
TEST_P(Conformance, InfiniteFrictionHolds) {
  const double a = std::atan(1.5);  // the 0.4 x 0.2 box tips only beyond tan a = 2
  WorldSettings settings;
  settings.gravity = {kG * std::sin(a), -kG * std::cos(a)};
  settings.ground_friction = std::numeric_limits<double>::infinity();
  start(scenes::box_scene(0.4, 0.2, 5.0, std::numeric_limits<double>::infinity()), settings);
  const double x0 = read().bodies[0].x;
  run(2.0);
  const State s = read();
  const double moved = std::abs(s.bodies[0].x - x0);
  ASSERT_TRUE(std::isfinite(s.bodies[0].x));
  EXPECT_BOUND("creep_m", moved, 5e-4);
}

// A box at rest on the ground: no drift, no sinking, touching (not floating on a skin), and
// the contacts carry its weight.
struct RestFigures {
  double drift = 0.0;         // largest |x - x0| or |angle - angle0|, m or rad
  double penetration = 0.0;   // deepest below the ground after settling (0.5 s), m
  double gap = 0.0;           // highest above it after settling, m
  double weight_error = 0.0;  // |normal force - weight| / weight at the end
};

RestFigures box_at_rest(PhysicsBackend& b, const RobotDescription& r, double seconds) {
  const double dt = 1.0 / 480.0;
  std::vector<double> none(r.joints.size(), 0.0);
  State s;
  b.read_state(s);
  const double x0 = s.bodies[0].x, a0 = s.bodies[0].angle;
  RestFigures f;
  const int n = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < n; ++i) {
    b.step(none, dt);
    if (i % 8 != 7) continue;
    b.read_state(s);
    const double low = lowest_point(r.bodies[0], s.bodies[0]).y;
    f.drift = std::max({f.drift, std::abs(s.bodies[0].x - x0), std::abs(s.bodies[0].angle - a0)});
    if (i * dt > 0.5) {  // after settling
      f.penetration = std::max(f.penetration, -low);
      f.gap = std::max(f.gap, low);
    }
  }
  const double weight = r.bodies[0].mass.mass * kG;
  f.weight_error = std::abs(s.normal_force(0) - weight) / weight;
  return f;
}

TEST_P(Conformance, BoxAtRest) {
  start(scenes::box_scene(0.5, 0.3, 10.0, 0.8), WorldSettings{});
  const RestFigures f = box_at_rest(*backend_, robot_, 5.0);
  // A collision skin would show as a gap of centimetres.
  EXPECT_BOUND("drift", f.drift, 1e-5);
  EXPECT_BOUND("penetration_m", f.penetration, 5e-3);
  EXPECT_BOUND("gap_m", f.gap, 1e-3);
  EXPECT_BOUND("normal_force_relative_error", f.weight_error, 1e-5);
}

// Held out for ODE's soft contact (ERP, CFM, surface layer), which BoxAtRest checks: boxes 8
// times heavier and 50 times lighter, wide and tall, other friction.
TEST_P(Conformance, BoxAtRestHeldOut) {
  struct Case {
    double width, height, mass, mu;
  };
  RestFigures worst;
  for (const Case& c :
       {Case{1.0, 0.2, 80.0, 0.8}, Case{0.1, 0.05, 0.2, 0.5}, Case{0.3, 0.6, 20.0, 1.0}}) {
    SCOPED_TRACE(std::to_string(c.width) + " x " + std::to_string(c.height) + " m, " +
                 std::to_string(c.mass) + " kg");
    start(scenes::box_scene(c.width, c.height, c.mass, c.mu), WorldSettings{});
    const RestFigures f = box_at_rest(*backend_, robot_, 3.0);
    worst.drift = std::max(worst.drift, f.drift);
    worst.penetration = std::max(worst.penetration, f.penetration);
    worst.gap = std::max(worst.gap, f.gap);
    worst.weight_error = std::max(worst.weight_error, f.weight_error);
  }
  EXPECT_BOUND("drift", worst.drift, 1e-5);
  EXPECT_BOUND("penetration_m", worst.penetration, 5e-3);
  EXPECT_BOUND("gap_m", worst.gap, 1e-3);
  EXPECT_BOUND("normal_force_relative_error", worst.weight_error, 1e-5);
}

TEST_P(Conformance, BoxFileAtRest) {
  RobotDescription r = load_robot(source_path("tests/data/box.toml"));
  ASSERT_EQ(r.bodies.size(), 1u);
  WorldSettings settings = world_for(r);
  settings.control_dt = 1.0 / 60.0;
  settings.substeps = 8;
  // Put the box on the ground, whatever height the file starts it at.
  BodyState pose{r.bodies[0].position.x, r.bodies[0].position.y, r.bodies[0].angle};
  pose.y -= lowest_point(r.bodies[0], pose).y - settings.ground_height;
  const std::vector<BodyState> initial = {pose};
  start(r, settings, initial);
  const RestFigures f = box_at_rest(*backend_, robot_, 5.0);
  EXPECT_BOUND("drift", f.drift, 1e-5);
  EXPECT_BOUND("penetration_m", f.penetration, 5e-3);
  EXPECT_BOUND("gap_m", f.gap, 1e-3);
}

// A shape of the rest tests: its lowest point is `bottom` below the body origin.
struct RestingShape {
  const char* name;
  Shape shape;
  double bottom;
  double mass = 2.0;
};

// Each shape, started with its lowest point on a ground at `ground_height`, rests there after
// 1 s, level and in place: the worst figures over the shapes against the engine's bounds.
void expect_resting_outlines(std::string_view backend, std::span<const RestingShape> shapes,
                             double ground_height) {
  double penetration = 0.0, gap = 0.0, tilt = 0.0, sideways = 0.0;
  for (const RestingShape& c : shapes) {
    RobotDescription r;
    WorldSettings settings;
    settings.ground_height = ground_height;
    scenes::add_body(r, c.name, c.shape, c.mass, {0.0, ground_height + c.bottom});
    auto b = make_backend(backend);
    b->reset(r, settings);
    std::vector<double> none;
    for (int i = 0; i < 480; ++i) b->step(none, settings.physics_dt());
    State s;
    b->read_state(s);
    const double low = lowest_point(r.bodies[0], s.bodies[0]).y - ground_height;
    std::cout << "[ measured ] " << backend << " " << c.name << ": lowest point " << low << " m\n";
    penetration = std::max(penetration, -low);
    gap = std::max(gap, low);
    tilt = std::max(tilt, std::abs(s.bodies[0].angle));
    sideways = std::max(sideways, std::abs(s.bodies[0].x));
  }
  // A skin or margin would show as a gap of centimetres.
  EXPECT_WITHIN_ENGINE_BOUND(backend, "penetration_m", penetration, 0.01);
  EXPECT_WITHIN_ENGINE_BOUND(backend, "gap_m", gap, 1e-3);
  EXPECT_WITHIN_ENGINE_BOUND(backend, "tilt_rad", tilt, 1e-3);
  EXPECT_WITHIN_ENGINE_BOUND(backend, "sideways_m", sideways, 1e-3);
}

// Every shape kind rests on the outline the description gives it (not on an engine's skin or
// margin): its lowest point ends at the ground surface.
TEST_P(Conformance, ShapesRestOnTheirOutline) {
  const RestingShape shapes[] = {
      {"box", scenes::box(0.3, 0.1), 0.05},
      {"triangle", scenes::polygon({{-0.2, -0.05}, {0.2, -0.05}, {0.0, 0.15}}), 0.05},
      {"hexagon",
       scenes::polygon(
           {{0.1, -0.08}, {0.16, 0.0}, {0.1, 0.08}, {-0.1, 0.08}, {-0.16, 0.0}, {-0.1, -0.08}}),
       0.08},
      {"thin box", scenes::box(0.3, 0.012), 0.006},
      {"small triangle", scenes::polygon({{-0.015, -0.01}, {0.015, -0.01}, {0.0, 0.02}}), 0.01},
      {"circle", scenes::circle(0.07), 0.07},
      {"capsule", scenes::capsule(0.3, 0.04), 0.04},
  };
  expect_resting_outlines(backend_name(), shapes, 0.25);  // not zero: a backend must honour it
}

// Held out for the skin and margin handling (Box2D's shrunk polygons and its thinner skin on
// small ones, Bullet's inset hulls and 2 mm margins), which ShapesRestOnTheirOutline's thin box
// and small triangle shaped: other sizes, aspect ratios, masses and a ground below zero.
TEST_P(Conformance, ShapesRestOnTheirOutlineHeldOut) {
  const RestingShape shapes[] = {
      {"long heavy plank", scenes::box(1.2, 0.03), 0.015, 20.0},
      {"upright slab", scenes::box(0.02, 0.3), 0.15, 1.0},
      {"pentagon",
       scenes::polygon({{-0.03, -0.04}, {0.03, -0.04}, {0.045, 0.01}, {0.0, 0.04}, {-0.045, 0.01}}),
       0.04, 0.5},
      {"flat sliver", scenes::polygon({{-0.05, -0.004}, {0.05, -0.004}, {0.0, 0.008}}), 0.004,
       0.05},
      {"small disc", scenes::circle(0.015), 0.015, 0.1},
      {"short capsule", scenes::capsule(0.05, 0.02), 0.02, 0.3},
  };
  expect_resting_outlines(backend_name(), shapes, -0.4);
}

// A disc under gravity tilted by a rolls without slipping with acceleration
// g sin a / (1 + I / (m r^2)) = (2/3) g sin a: the circle's inertia and friction together.
TEST_P(Conformance, DiscRollsWithoutSlipping) {
  const double a = 0.2, radius = 0.1;
  WorldSettings settings;
  settings.gravity = {kG * std::sin(a), -kG * std::cos(a)};
  RobotDescription r;
  scenes::add_body(r, "disc", scenes::circle(radius), 1.0, {0.0, radius}, 0.0, 1.0);
  start(r, settings);
  run(0.5);
  const double v1 = read().bodies[0].vx;
  run(1.0);
  const State s = read();
  const double accel = s.bodies[0].vx - v1;
  const double expected = kG * std::sin(a) * 2.0 / 3.0;
  const double err = std::abs(accel - expected) / expected;
  const double slip = std::abs(s.bodies[0].vx + s.bodies[0].omega * radius);
  EXPECT_BOUND("acceleration_relative_error", err, 2e-3);
  EXPECT_BOUND("slip_speed_mps", slip, 5e-3);
}

// A body of restitution `e` (the ground's is 0) dropped with its lowest point `drop` above the
// ground: the highest its lowest point rises after the first impact within `seconds`, or -1
// if it never stopped falling.
double rebound(std::string_view backend, const Shape& shape, double bottom, double mass, double e,
               double drop, double seconds) {
  WorldSettings settings;
  settings.ground_restitution = 0.0;
  RobotDescription r;
  scenes::add_body(r, "body", shape, mass, {0.0, bottom + drop}, 0.0, 0.8, e);
  auto b = make_backend(backend);
  b->reset(r, settings);
  const double dt = settings.physics_dt();
  std::vector<double> none;
  State s;
  double apex = -1.0;
  for (int i = 0; i < static_cast<int>(std::lround(seconds / dt)); ++i) {
    b->step(none, dt);
    b->read_state(s);
    if (apex < 0.0 && s.bodies[0].vy >= 0.0) apex = 0.0;  // the impact
    if (apex >= 0.0) apex = std::max(apex, lowest_point(r.bodies[0], s.bodies[0]).y);
  }
  return apex;
}

// Restitution mixes as the larger of the two (mix_restitution): a disc of restitution 0.5
// dropped on a ground of 0 rises to e^2 of its drop height; below the restitution threshold
// nothing bounces.
TEST_P(Conformance, RestitutionAndItsThreshold) {
  const double e = 0.5, drop = 1.0;
  const double apex = rebound(backend_name(), scenes::circle(0.1), 0.1, 1.0, e, drop, 1.2);
  measured("rebound height m", apex);
  ASSERT_GE(apex, 0.0) << "the ball never hit the ground";
  EXPECT_BOUND("rebound_relative_error", std::abs(apex - e * e * drop) / (e * e * drop), 0.05);
  // Dropped from 2 cm (impact 0.63 m/s, under the 1 m/s threshold): no bounce.
  const double below = rebound(backend_name(), scenes::circle(0.1), 0.1, 1.0, e, 0.02, 0.5);
  EXPECT_BOUND("rebound_below_threshold_m", below, 1e-3);
}

// Held out for Bullet's bounce without its speculative term, which was measured on the ball of
// RestitutionAndItsThreshold: a small light ball, a large heavy one and a flat box, other
// restitutions and heights.
TEST_P(Conformance, RestitutionHeldOut) {
  struct Case {
    const char* name;
    Shape shape;
    double bottom, mass, e, drop;
  };
  const Case cases[] = {{"small ball", scenes::circle(0.05), 0.05, 0.2, 0.8, 0.5},
                        {"large ball", scenes::circle(0.2), 0.2, 5.0, 0.3, 2.0},
                        {"box", scenes::box(0.3, 0.1), 0.05, 2.0, 0.6, 1.5}};
  double worst = 0.0;
  for (const Case& c : cases) {
    const double apex = rebound(backend_name(), c.shape, c.bottom, c.mass, c.e, c.drop, 1.2);
    const double expected = c.e * c.e * c.drop;
    measured(std::string(c.name) + " rebound height m", apex);
    EXPECT_GE(apex, 0.0) << c.name << " never hit the ground";
    worst = std::max(worst, std::abs(apex - expected) / expected);
  }
  EXPECT_BOUND("rebound_relative_error", worst, 0.05);
}

// A box dropped flat with its bottom `drop` above the ground, stepped `seconds`.
struct DropFigures {
  bool landed = false, in_contact = false;
  double bounce = 0.0;            // highest its bottom rises after the impact, m
  double creep = 0.0;             // largest |x - x0|, m
  double speed = 0.0;             // at the end, m/s
  double point_off_ground = 0.0;  // largest |y| of a contact point, m
};

DropFigures drop_box(std::string_view backend, double width, double height, double mass,
                     double drop, double seconds) {
  const RobotDescription r = scenes::box_scene(width, height, mass, 0.8, drop);
  const WorldSettings settings;
  auto b = make_backend(backend);
  b->reset(r, settings);
  const double dt = settings.physics_dt();
  std::vector<double> none;
  State s;
  b->read_state(s);
  const double x0 = s.bodies[0].x;
  DropFigures f;
  for (int i = 0; i < static_cast<int>(std::lround(seconds / dt)); ++i) {
    b->step(none, dt);
    b->read_state(s);
    // Landed: the first step on which the box has stopped falling (the impact), to 1 mm/s.
    if (!f.landed && s.bodies[0].vy > -1e-3) f.landed = true;
    if (f.landed) f.bounce = std::max(f.bounce, lowest_point(r.bodies[0], s.bodies[0]).y);
    f.creep = std::max(f.creep, std::abs(s.bodies[0].x - x0));
    for (const ContactPoint& c : s.contacts) {
      f.point_off_ground = std::max(f.point_off_ground, std::abs(c.point.y));
    }
  }
  f.speed = std::hypot(s.bodies[0].vx, s.bodies[0].vy);
  f.in_contact = s.in_contact(0);
  return f;
}

// Dropped from 0.3 m, a box comes to rest without bouncing higher than 1 cm and without
// creeping sideways; the contact points lie on the ground.
TEST_P(Conformance, DroppedBoxSettles) {
  const DropFigures f = drop_box(backend_name(), 0.4, 0.2, 5.0, 0.3, 3.0);
  EXPECT_TRUE(f.landed);
  EXPECT_TRUE(f.in_contact);
  EXPECT_BOUND("bounce_m", f.bounce, 0.01);
  EXPECT_BOUND("creep_m", f.creep, 1e-4);
  EXPECT_BOUND("final_speed_mps", f.speed, 1.5e-3);
  EXPECT_BOUND("contact_point_off_ground_m", f.point_off_ground, 0.01);
}

// Held out for Bullet's split impulse (threshold -1 mm, turn ERP 0), chosen on the box of
// DroppedBoxSettles and the standing humanoid: a light foot-sized box from 5 cm, a heavy wide
// one from 0.6 m (a deep first impact) and a cube from 1 m.
TEST_P(Conformance, DroppedBoxSettlesHeldOut) {
  struct Case {
    double width, height, mass, drop;
  };
  DropFigures worst;
  for (const Case& c :
       {Case{0.25, 0.06, 1.0, 0.05}, Case{0.8, 0.3, 40.0, 0.6}, Case{0.3, 0.3, 2.0, 1.0}}) {
    SCOPED_TRACE(std::to_string(c.width) + " x " + std::to_string(c.height) + " m from " +
                 std::to_string(c.drop) + " m");
    const DropFigures f = drop_box(backend_name(), c.width, c.height, c.mass, c.drop, 3.0);
    measured(std::to_string(c.mass) + " kg box bounce m", f.bounce);
    EXPECT_TRUE(f.landed);
    EXPECT_TRUE(f.in_contact);
    worst.bounce = std::max(worst.bounce, f.bounce);
    worst.creep = std::max(worst.creep, f.creep);
    worst.speed = std::max(worst.speed, f.speed);
    worst.point_off_ground = std::max(worst.point_off_ground, f.point_off_ground);
  }
  EXPECT_BOUND("bounce_m", worst.bounce, 0.01);
  EXPECT_BOUND("creep_m", worst.creep, 1e-4);
  EXPECT_BOUND("final_speed_mps", worst.speed, 1.5e-3);
  EXPECT_BOUND("contact_point_off_ground_m", worst.point_off_ground, 0.01);
}

// ---------------------------------------------------------------------------------------------
// Determinism.

// A busy episode: a chain dropped on the ground, driven by torques that change every step.
std::vector<double> episode_bits(std::string_view backend) {
  const RobotDescription r = scenes::chain_scene(4, 0.5);
  WorldSettings settings;
  auto b = make_backend(backend);
  b->reset(r, settings);
  std::vector<double> torques(r.joints.size());
  const double dt = settings.physics_dt();
  for (int i = 0; i < 2400; ++i) {
    for (std::size_t j = 0; j < torques.size(); ++j) {
      torques[j] = 3.0 * std::sin(0.01 * i * static_cast<double>(j + 1) + static_cast<double>(j));
    }
    b->step(torques, dt);
  }
  State s;
  b->read_state(s);
  std::vector<double> out;
  for (const BodyState& x : s.bodies) {
    out.insert(out.end(), {x.x, x.y, x.angle, x.vx, x.vy, x.omega, x.z, x.tilt});
  }
  for (const JointState& j : s.joints) out.insert(out.end(), {j.angle, j.rate});
  for (const ContactPoint& c : s.contacts) {
    out.insert(out.end(), {static_cast<double>(c.body), c.point.x, c.point.y, c.normal_force});
  }
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

TEST_P(Conformance, DeterministicInOneProcess) {
  const auto a = episode_bits(backend_name());
  const auto b = episode_bits(backend_name());
  EXPECT_TRUE(same_bits(a, b));
}

TEST_P(Conformance, DeterministicAcrossProcesses) {
  const std::string name(backend_name());
  const std::string theirs = ::gaitlab::testing::run_in_child([&] {
    const std::vector<double> bits = episode_bits(name);
    return std::string(reinterpret_cast<const char*>(bits.data()), bits.size() * sizeof(double));
  });
  const std::vector<double> mine = episode_bits(name);
  ASSERT_EQ(theirs.size(), mine.size() * sizeof(double)) << "a separate process got other sizes";
  EXPECT_EQ(std::memcmp(theirs.data(), mine.data(), theirs.size()), 0)
      << "a separate process got different bits";
}

TEST_P(Conformance, DeterministicAcrossThreads) {
  const auto alone = episode_bits(backend_name());
  std::vector<double> a, b;
  const std::string name(backend_name());
  std::thread ta([&] { a = episode_bits(name); });
  std::thread tb([&] { b = episode_bits(name); });
  ta.join();
  tb.join();
  EXPECT_TRUE(same_bits(alone, a));
  EXPECT_TRUE(same_bits(alone, b));
}

// A reset world forgets the previous episode.
TEST_P(Conformance, ResetGivesAFreshWorld) {
  const RobotDescription r = scenes::chain_scene(3, 0.4);
  auto b = make_backend(backend_name());
  std::vector<double> torques(r.joints.size(), 1.0);
  State first, second;
  for (State* s : {&first, &second}) {
    b->reset(r, WorldSettings{});
    for (int i = 0; i < 500; ++i) b->step(torques, 1.0 / 480.0);
    b->read_state(*s);
  }
  ASSERT_EQ(first.bodies.size(), second.bodies.size());
  for (std::size_t i = 0; i < first.bodies.size(); ++i) {
    EXPECT_EQ(first.bodies[i].x, second.bodies[i].x);
    EXPECT_EQ(first.bodies[i].angle, second.bodies[i].angle);
  }
}

// A reset starts the world's clock where it is asked (a take-over episode goes on at the time
// of the state it takes over); a start time that is not a time is refused, naming it.
TEST_P(Conformance, AResetStartsTheClockWhereAsked) {
  const RobotDescription r = scenes::chain_scene(3, 0.4);
  auto b = make_backend(backend_name());
  std::vector<double> torques(r.joints.size(), 0.0);
  b->reset(r, WorldSettings{}, {}, 2.5);
  State s;
  b->read_state(s);
  EXPECT_EQ(s.time, 2.5);
  for (int i = 0; i < 480; ++i) b->step(torques, 1.0 / 480.0);
  b->read_state(s);
  EXPECT_NEAR(s.time, 3.5, 1e-12);
  for (const double t :
       {-1.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      b->reset(r, WorldSettings{}, {}, t);
      ADD_FAILURE() << "no error for " << t;
    } catch (const SimulationError& e) {
      EXPECT_EQ(std::string(e.what()), "backend " + std::string(backend_name()) +
                                           ": reset: the start time " + format_double(t) +
                                           " s is not a time >= 0");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Planar: what leaks out of the plane.

TEST_P(Conformance, StaysInThePlane) {
  start(scenes::chain_scene(4, 0.5), WorldSettings{});
  double worst_z = 0.0, worst_tilt = 0.0;
  State s;
  int i = 0;
  run(5.0, [&] {
    ++i;
    for (std::size_t j = 0; j < torques_.size(); ++j) {
      torques_[j] = 5.0 * std::sin(0.013 * i * static_cast<double>(j + 1));
    }
    backend_->read_state(s);
    for (const BodyState& b : s.bodies) {
      worst_z = std::max(worst_z, std::abs(b.z));
      worst_tilt = std::max(worst_tilt, std::abs(b.tilt));
    }
  });
  EXPECT_BOUND("largest_z_m", worst_z, 1e-6);
  EXPECT_BOUND("largest_tilt_rad", worst_tilt, 1e-6);
}

// The per-substep path (read joints, apply torques, advance) and the per-control-step State
// read allocate nothing once the episode is running (counted through operator new and our
// own code's malloc; an engine library that calls malloc itself is not seen).
TEST_P(Conformance, SteppingDoesNotAllocate) {
  const RobotDescription r = scenes::chain_scene(4, 0.05);
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, WorldSettings{});
  for (std::size_t j = 0; j < r.joints.size(); ++j) sim.springs()[j] = {50.0, 0.0};
  for (int i = 0; i < 60; ++i) sim.step();  // settle: contacts made, buffers grown
  std::size_t allocations = 0;
  {
    const ::gaitlab::testing::AllocationCounter counter;
    for (int i = 0; i < 60; ++i) sim.step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u) << "allocations in 60 control steps";
}

// The same with sprung prismatic joints (the shock absorbers): the sprung humanoid standing
// on its revolute springs while its shocks work.
TEST_P(Conformance, SteppingWithPrismaticJointsDoesNotAllocate) {
  const RobotDescription r = load_robot(source_path("robots/models/humanoid-shocks.toml"));
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, world_for(r));
  for (std::size_t j = 0; j < r.joints.size(); ++j) sim.springs()[j] = {400.0, 0.0};
  for (int i = 0; i < 60; ++i) sim.step();
  std::size_t allocations = 0;
  {
    const ::gaitlab::testing::AllocationCounter counter;
    for (int i = 0; i < 60; ++i) sim.step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u) << "allocations in 60 control steps";
}

// ---------------------------------------------------------------------------------------------
// Simulation (the engine-neutral stepping loop) on this backend.

// A stiff spring far from its rest angle gives no more than the joint's max_torque.
TEST_P(Conformance, SpringTorqueIsClamped) {
  RobotDescription r = scenes::pendulum_scene(0.6, 0.05, 1.0, {0.0, 2.0});
  r.joints[0].max_torque = 2.0;
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, zero_gravity());
  sim.springs()[0] = {1000.0, 1.0};        // unclamped: 1000 N m at the start
  for (int i = 0; i < 3; ++i) sim.step();  // 0.05 s: the angle stays far below 1 rad
  const double t = sim.state().time;
  const BodyDesc& rod = r.bodies[0];
  const double i_pivot = rod.mass.inertia + rod.mass.mass * 0.3 * 0.3;
  const double expected = 2.0 * t / i_pivot;
  const double err = std::abs(sim.state().bodies[0].omega - expected) / expected;
  EXPECT_LT(sim.state().joints[0].angle, 0.5);
  EXPECT_BOUND("omega_relative_error", err, 1e-4);  // against the clamped torque
}

// A joint without limits (a wheel's axle) keeps turning under a spring whose rest angle, an
// orientation within [-pi, pi] as the controllers' outputs give it, stays ahead of it: the
// spring's error is taken the short way round (spring_error), so a flywheel on such a joint,
// its rest kept 1.5 rad ahead every control step, turns at the clamped torque's acceleration
// for seven turns. Measured against the error taken as it was, r - a: the flywheel stopped after
// half a turn.
TEST_P(Conformance, AnUnlimitedJointTurnsOnUnderItsSpring) {
  RobotDescription r;
  r.name = "flywheel";
  const int wheel = scenes::add_body(r, "wheel", scenes::circle(0.3), 2.0, {0.0, 2.0});
  scenes::add_joint(r, "axle", kGround, wheel, {0.0, 2.0});
  r.joints[0].max_torque = 2.0;
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, zero_gravity());
  const double lead = 1.5;
  while (sim.state().time < 2.0 - 1e-9) {
    const double angle = sim.state().joints[0].angle;
    sim.springs()[0] = {1000.0, std::remainder(angle + lead, 2.0 * std::numbers::pi)};
    sim.step();
  }
  const double t = sim.state().time;
  const double expected = 2.0 * t / r.bodies[0].mass.inertia;
  const double err = std::abs(sim.state().bodies[0].omega - expected) / expected;
  EXPECT_GT(sim.state().joints[0].angle, 6.0 * 2.0 * std::numbers::pi);
  EXPECT_BOUND("omega_relative_error", err, 1e-3);  // against the clamped torque
}

// Expects `f` to throw SimulationError whose message contains every one of `parts`.
void expect_simulation_error(const std::function<void()>& f,
                             const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no SimulationError";
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << msg << "' does not name '" << p << "'";
    }
  }
}

TEST_P(Conformance, NonFiniteTorqueOrStateIsAnError) {
  const RobotDescription r = scenes::chain_scene(3, 0.5);
  const std::string name(backend_name());
  {
    Simulation sim(make_backend(name));
    sim.reset(r, WorldSettings{});
    sim.step();
    sim.extra_torques()[1] = std::numeric_limits<double>::quiet_NaN();
    expect_simulation_error([&] { sim.step(); }, {name, "link2", "hinge2"});
  }
  {
    Simulation sim(make_backend(name));
    sim.reset(r, WorldSettings{});
    sim.springs()[0] = {100.0, std::numeric_limits<double>::quiet_NaN()};
    expect_simulation_error([&] { sim.step(); }, {name, "link1"});
  }
  {
    std::vector<BodyState> initial(r.bodies.size());
    for (std::size_t i = 0; i < r.bodies.size(); ++i) {
      initial[i] = BodyState{r.bodies[i].position.x, r.bodies[i].position.y, 0.0};
    }
    initial[2].vy = std::numeric_limits<double>::infinity();
    Simulation sim(make_backend(name));
    expect_simulation_error([&] { sim.reset(r, WorldSettings{}, initial); }, {name, "link2"});
  }
}

// ---------------------------------------------------------------------------------------------
// The humanoid, held in its standing pose by joint springs.

struct StandResult {
  bool stood = false;
  double lowest_head_fraction = 0.0;  // lowest head height / start height
  double foot_slip = 0.0;             // largest horizontal travel of a foot, m
  double seconds = 0.0;               // how long it stayed standing
  double steps_per_s = 0.0;           // physics substeps per wall-clock second
};

StandResult stand(std::string_view backend, const RobotDescription& r, WorldSettings settings,
                  double seconds) {
  Simulation sim(make_backend(backend));
  sim.reset(r, settings);
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    const double k = r.joints[j].max_stiffness > 0.0 ? r.joints[j].max_stiffness : 800.0;
    sim.springs()[j] = {k, 0.0};
  }
  const int head = r.body_with_role(BodyRole::kHead);
  const int feet[] = {r.body_with_role(BodyRole::kLeftFoot),
                      r.body_with_role(BodyRole::kRightFoot)};
  const double head0 = sim.state().bodies[head].y;
  double foot0[2];
  for (int f = 0; f < 2; ++f) foot0[f] = sim.state().bodies[feet[f]].x;
  StandResult out;
  out.lowest_head_fraction = 1.0;
  out.stood = true;
  const int steps = static_cast<int>(std::lround(seconds / settings.control_dt));
  const auto wall0 = std::chrono::steady_clock::now();
  int done = 0;
  try {
    for (int i = 0; i < steps; ++i) {
      sim.step();
      const State& s = sim.state();
      out.lowest_head_fraction = std::min(out.lowest_head_fraction, s.bodies[head].y / head0);
      for (int f = 0; f < 2; ++f) {
        out.foot_slip = std::max(out.foot_slip, std::abs(s.bodies[feet[f]].x - foot0[f]));
      }
      if (out.lowest_head_fraction < 0.9) {
        out.stood = false;
        break;
      }
      out.seconds = s.time;
      ++done;
    }
  } catch (const SimulationError&) {
    out.stood = false;  // blown apart
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  out.steps_per_s = wall > 0.0 ? done * settings.substeps / wall : 0.0;
  return out;
}

const RobotDescription& humanoid() {
  static const RobotDescription robot = load_robot(source_path("robots/models/humanoid.toml"));
  return robot;
}

TEST_P(Conformance, HumanoidStands) {
  const RobotDescription& r = humanoid();
  ASSERT_GE(r.body_with_role(BodyRole::kHead), 0);
  const WorldSettings settings = world_for(r);
  const StandResult s = stand(backend_name(), r, settings, 10.0);
  measured("substeps", settings.substeps);
  measured("lowest head height / start", s.lowest_head_fraction);
  measured("seconds standing", s.seconds);
  measured("physics steps per second (Simulation, springs, one core)", s.steps_per_s);
  EXPECT_TRUE(s.stood) << "the head fell below 90% of its start height after " << s.seconds << " s";
  // The issue allows "a few mm".
  EXPECT_BOUND("foot_slip_m", s.foot_slip, 5e-4);
}

// The stability limit: the smallest number of substeps (of the robot's control step) at which
// the default springs hold the humanoid standing for 10 s. Reported, and checked against the
// default: the default must be at or above the limit.
TEST_P(Conformance, HumanoidStabilityLimit) {
  const RobotDescription& r = humanoid();
  const WorldSettings defaults = world_for(r);
  int limit = -1;
  for (int substeps = 1; substeps <= 16; ++substeps) {
    WorldSettings settings = defaults;
    settings.substeps = substeps;
    const StandResult s = stand(backend_name(), r, settings, 10.0);
    std::cout << "[ measured ] " << backend_name() << " substeps " << substeps << ": "
              << (s.stood ? "stands" : "falls") << ", head " << s.lowest_head_fraction
              << ", foot slip " << s.foot_slip << " m, " << s.seconds << " s\n";
    if (s.stood) {
      limit = substeps;
      break;
    }
  }
  // A count: the engine's bound is the measured limit itself (17: none up to 16 stands).
  EXPECT_BOUND("smallest_substeps_that_stand", limit < 0 ? 17.0 : static_cast<double>(limit),
               static_cast<double>(defaults.substeps));
}

// ---------------------------------------------------------------------------------------------
// Foot anchoring (Simulation + FootAnchoring + the backend's joint). Each test runs on every
// backend with the capability; the others skip.

#define REQUIRE_FOOT_ANCHORING()                                                    \
  do {                                                                              \
    if (!make_backend(backend_name())->capabilities().foot_anchoring) {             \
      GTEST_SKIP() << "backend " << backend_name() << " has no foot anchoring yet"; \
    }                                                                               \
  } while (false)

// A box foot (role left_foot, 1 kg, 25 x 6 cm) standing on the ground, friction 0.4 in every
// engine (0.4 on the foot and on the ground: the mix is 0.4).
constexpr double kFootMass = 1.0, kFootLength = 0.25, kFootThick = 0.06, kFootMu = 0.4;

RobotDescription foot_scene(double gap = 0.0) {
  RobotDescription r = scenes::box_scene(kFootLength, kFootThick, kFootMass, kFootMu, gap);
  r.name = "foot";
  r.bodies[0].name = "foot";
  r.bodies[0].role = BodyRole::kLeftFoot;
  return r;
}

WorldSettings anchoring(bool on) {
  WorldSettings s;
  s.ground_friction = kFootMu;
  s.anchoring.enabled = on;
  return s;
}

// The foot pushed sideways at its centre of mass by half its weight, 1.25 times what friction
// holds: free, it accelerates at (0.5 - 0.4) g; anchored, it must not move.
struct PushResult {
  double travel = 0.0;          // |x - x0| of the foot at the end, m
  bool always_anchored = true;  // State::anchors named the foot at every control step
};

PushResult push_foot(std::string_view backend, const RobotDescription& r, WorldSettings settings,
                     double seconds) {
  Simulation sim(make_backend(backend));
  sim.reset(r, settings);
  for (int i = 0; i < 30; ++i) sim.step();  // settle on the ground first
  const double x0 = sim.state().bodies[0].x;
  sim.backend().set_external_force(0, {0.5 * kFootMass * kG, 0.0});
  PushResult out;
  const int steps = static_cast<int>(std::lround(seconds / settings.control_dt));
  for (int i = 0; i < steps; ++i) {
    sim.step();
    const State& s = sim.state();
    if (s.anchors.size() != 1 || s.anchor_bodies.size() != 1 || s.anchor_bodies[0] != 0) {
      out.always_anchored = false;
    }
  }
  out.travel = std::abs(sim.state().bodies[0].x - x0);
  return out;
}

TEST_P(Conformance, AnchorHoldsAPushedFoot) {
  REQUIRE_FOOT_ANCHORING();
  const RobotDescription r = foot_scene();
  const PushResult off = push_foot(backend_name(), r, anchoring(false), 2.0);
  const PushResult on = push_foot(backend_name(), r, anchoring(true), 10.0);
  measured("free foot travel in 2 s m", off.travel);
  measured("anchored foot travel in 10 s m", on.travel);
  // Free: 0.5 (0.5 - 0.4) g t^2 = 1.96 m in 2 s; friction alone must not hold it.
  EXPECT_GT(off.travel, 0.5) << "the push must make a free foot slide, or the test proves nothing";
  EXPECT_TRUE(on.always_anchored);
  EXPECT_BOUND("anchored_travel_m", on.travel, 1e-3);
}

// With a finite max_force the anchor holds up to it and gives way beyond: friction 0.4 W plus
// an anchor of 0.05 W against a push of 0.5 W leaves 0.05 W to accelerate the foot.
TEST_P(Conformance, AnchorForceIsLimited) {
  REQUIRE_FOOT_ANCHORING();
  const RobotDescription r = foot_scene();
  const double weight = kFootMass * kG;
  WorldSettings weak = anchoring(true);
  weak.anchoring.max_force = 0.05 * weight;
  WorldSettings strong = anchoring(true);
  strong.anchoring.max_force = 0.3 * weight;
  const double t = 2.0;
  const PushResult slides = push_foot(backend_name(), r, weak, t);
  const PushResult holds = push_foot(backend_name(), r, strong, t);
  const double expected = 0.5 * 0.05 * kG * t * t;  // 0.98 m
  measured("travel with max_force 0.05 W m", slides.travel);
  measured("travel with max_force 0.3 W m", holds.travel);
  EXPECT_BOUND("travel_relative_error", std::abs(slides.travel - expected) / expected, 0.15);
  EXPECT_BOUND("held_travel_m", holds.travel, 1e-3);
}

// State::anchor_forces: on a frictionless ground only the anchor holds a foot pushed sideways,
// so the force it reports is the push, opposed; a bounded anchor that gives way under a larger
// push reports its bound. The median over the second half second of the push: a bounded
// anchor is moved each time the foot slid past the release distance, and a State right after
// a move lists the new anchor with force 0 (no step has run with it).
double median_anchor_force(std::string_view backend, double max_force, double push) {
  RobotDescription r = scenes::box_scene(kFootLength, kFootThick, kFootMass, 0.0);
  r.bodies[0].role = BodyRole::kLeftFoot;
  WorldSettings settings;
  settings.ground_friction = 0.0;
  settings.anchoring.enabled = true;
  settings.anchoring.max_force = max_force;
  Simulation sim(make_backend(backend));
  sim.reset(r, settings);
  for (int i = 0; i < 30; ++i) sim.step();
  sim.backend().set_external_force(0, {push, 0.0});
  std::vector<double> forces;
  for (int i = 0; i < 60; ++i) {
    sim.step();
    if (i < 30) continue;
    const State& s = sim.state();
    EXPECT_EQ(s.anchor_forces.size(), s.anchors.size());
    forces.push_back(s.anchor_forces.empty() ? 0.0 : s.anchor_forces[0]);
  }
  std::nth_element(forces.begin(), forces.begin() + 15, forces.end());
  return forces[15];
}

TEST_P(Conformance, AnchorForceIsWhatHoldsTheFoot) {
  REQUIRE_FOOT_ANCHORING();
  const double weight = kFootMass * kG;
  const double held =
      median_anchor_force(backend_name(), std::numeric_limits<double>::infinity(), 0.3 * weight);
  const double bounded = median_anchor_force(backend_name(), 0.1 * weight, 0.12 * weight);
  measured("firm anchor force N", held);
  measured("bounded anchor force N", bounded);
  EXPECT_BOUND("firm_force_relative_error", std::abs(held + 0.3 * weight) / (0.3 * weight), 0.05);
  EXPECT_BOUND("bounded_force_relative_error", std::abs(bounded + 0.1 * weight) / (0.1 * weight),
               0.05);
}

// A foot pushed up by `lift` times its weight: its sole height at every control step while the
// anchor is on and off, and whether each State listed an anchor.
struct LiftTrace {
  std::vector<double> height;
  std::vector<bool> anchored;
};

LiftTrace lift_foot(std::string_view backend, bool on, double lift, double seconds) {
  const RobotDescription r = foot_scene();
  WorldSettings settings = anchoring(on);
  Simulation sim(make_backend(backend));
  sim.reset(r, settings);
  for (int i = 0; i < 30; ++i) sim.step();
  sim.backend().set_external_force(0, {0.0, lift * kFootMass * kG});
  LiftTrace out;
  const int steps = static_cast<int>(std::lround(seconds / settings.control_dt));
  for (int i = 0; i < steps; ++i) {
    sim.step();
    const State& s = sim.state();
    out.height.push_back(lowest_point(r.bodies[0], s.bodies[0]).y);
    out.anchored.push_back(!s.anchors.empty());
  }
  return out;
}

// A raised foot is released: once its sole is past the release distance no anchor is listed;
// and the anchor leaves the vertical motion free: a small net upward force (2% of the weight)
// lifts the anchored foot as it lifts the free one.
TEST_P(Conformance, AnchorReleasesALiftedFootAndLeavesItFreeToRise) {
  REQUIRE_FOOT_ANCHORING();
  const double release = AnchoringSettings{}.release_distance;
  const double t = 1.0;
  const LiftTrace on = lift_foot(backend_name(), true, 1.02, t);
  const LiftTrace off = lift_foot(backend_name(), false, 1.02, t);
  ASSERT_FALSE(on.anchored.empty());
  EXPECT_TRUE(on.anchored.front()) << "the foot starts anchored";
  double worst = 0.0, held_above = 0.0;
  for (std::size_t i = 0; i < on.height.size(); ++i) {
    worst = std::max(worst, std::abs(on.height[i] - off.height[i]));
    if (on.anchored[i]) held_above = std::max(held_above, on.height[i]);
  }
  measured("sole height at 1 s, anchored m", on.height.back());
  measured("sole height at 1 s, free m", off.height.back());
  measured("highest sole still anchored m", held_above);
  // 0.5 * 0.02 g t^2 = 98 mm in 1 s.
  EXPECT_GT(off.height.back(), 0.05);
  EXPECT_FALSE(on.anchored.back()) << "released after rising past the release distance";
  EXPECT_LE(held_above, release) << "an anchor held a foot above the release distance";
  EXPECT_BOUND("height_difference_m", worst, 1e-3);  // anchored against free
}

// Anchoring never holds a foot that is not near the ground: a foot 5 cm up, in zero gravity and
// moving sideways, is never anchored and moves as a free body.
TEST_P(Conformance, AnchorNeverHoldsAFootAboveTheGround) {
  REQUIRE_FOOT_ANCHORING();
  const RobotDescription r = foot_scene(0.05);
  WorldSettings settings = anchoring(true);
  settings.gravity = {0.0, 0.0};
  std::vector<BodyState> initial(1);
  initial[0] = BodyState{0.0, r.bodies[0].position.y, 0.0, 0.3, 0.0, 0.0};
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, settings, initial);
  EXPECT_TRUE(sim.state().anchors.empty());
  std::size_t anchored_steps = 0;
  for (int i = 0; i < 60; ++i) {
    sim.step();
    anchored_steps += sim.state().anchors.size();
  }
  EXPECT_EQ(anchored_steps, 0u);
  EXPECT_BOUND("free_travel_error_m", std::abs(sim.state().bodies[0].x - 0.3), 1e-4);
  // With gravity the same foot falls, lands and is anchored only then.
  Simulation drop(make_backend(backend_name()));
  drop.reset(r, anchoring(true));
  double highest_anchored = -1.0;
  for (int i = 0; i < 60; ++i) {
    const double before = lowest_point(r.bodies[0], drop.state().bodies[0]).y;
    drop.step();
    if (!drop.state().anchors.empty() && highest_anchored < 0.0) highest_anchored = before;
  }
  measured("sole height when first anchored m", highest_anchored);
  EXPECT_GE(highest_anchored, -0.01) << "it was anchored after it landed";
  EXPECT_FALSE(drop.state().anchors.empty());
  EXPECT_LE(drop.state().anchors.front().y, 1e-12);
}

// A foot with a flywheel: a disc (2 kg, radius 10 cm, 0.01 kg m^2) held by an axle 20 cm above
// the foot's centre, clear of the ground. A joint torque on the flywheel turns the foot the
// other way: a pure torque on the foot, with the flywheel's weight on the axle.
RobotDescription foot_with_flywheel() {
  RobotDescription r = foot_scene();
  r.bodies[0].friction = 1.0;
  const Vec2 axle = r.bodies[0].position + Vec2{0.0, 0.2};
  scenes::add_body(r, "flywheel", scenes::circle(0.1), 2.0, axle, 0.0, 1.0);
  scenes::add_joint(r, "axle", 0, 1, axle);
  r.joints[0].max_torque = 100.0;
  return r;
}

// Rotation stays free while anchored: a torque tipping the foot up onto its heel turns it as it
// turns the free foot, and the anchor moves to the heel once the pinned middle of the sole has
// risen past the release distance.
TEST_P(Conformance, AnchorLeavesRotationFree) {
  REQUIRE_FOOT_ANCHORING();
  const RobotDescription r = foot_with_flywheel();
  // Tipping about the heel takes 3 kg g 0.125 m = 3.7 N m.
  const double torque = 4.5, until = 0.4;  // rad of the free foot
  std::vector<double> angle[2];
  Vec2 last_anchor{1e9, 1e9};
  std::size_t moves = 0;
  for (int on = 0; on < 2; ++on) {
    WorldSettings settings = anchoring(on == 1);
    settings.ground_friction = 1.0;
    settings.spring_damping = 0.0;  // the spinning flywheel would be braked by the damper
    Simulation sim(make_backend(backend_name()));
    sim.reset(r, settings);
    for (int i = 0; i < 30; ++i) sim.step();
    sim.extra_torques()[0] = -torque;  // the flywheel clockwise, the foot counter-clockwise
    Vec2 anchor = sim.state().anchors.empty() ? Vec2{} : sim.state().anchors.front();
    for (int i = 0; i < 120; ++i) {
      if (on == 1 && i >= static_cast<int>(angle[0].size())) break;
      sim.step();
      angle[on].push_back(sim.state().bodies[0].angle);
      if (on == 0 && angle[0].back() > until) break;
      if (on == 1 && !sim.state().anchors.empty()) {
        if (!(sim.state().anchors.front() == anchor)) ++moves;
        anchor = sim.state().anchors.front();
      }
    }
    if (on == 1) last_anchor = anchor;
  }
  ASSERT_EQ(angle[0].size(), angle[1].size());
  double worst = 0.0;
  for (std::size_t i = 0; i < angle[0].size(); ++i) {
    worst = std::max(worst, std::abs(angle[1][i] - angle[0][i]));
  }
  measured("seconds to tip the free foot 0.4 rad", static_cast<double>(angle[0].size()) / 60.0);
  measured("foot angle then, free rad", angle[0].back());
  measured("foot angle then, anchored rad", angle[1].back());
  measured("anchor moves", static_cast<double>(moves));
  measured("anchor x at the end m", last_anchor.x);
  EXPECT_GT(angle[0].back(), until) << "the torque must tip the free foot";
  // The anchored foot lags a little, since its pin at the middle of the sole must move 1.6 mm
  // sideways as the foot turns about its heel, until the pin has risen 2 cm and the anchor
  // moves to the heel.
  EXPECT_BOUND("angle_difference_rad", worst, 0.15 * until);
  // The pin at the middle of the sole rises past the release distance only once the foot has
  // turned asin(release / half the foot) about its heel; an engine whose anchored foot lags
  // more than that (a shortfall of angle_difference_rad) never gets there.
  const double turn_to_release =
      std::asin(AnchoringSettings{}.release_distance / (0.5 * kFootLength));
  if (angle[1].back() > turn_to_release) {
    EXPECT_NEAR(last_anchor.x, -0.5 * kFootLength, 0.01) << "the anchor moved to the heel";
  }
}

// A foot on the ground turned back and forth by a torque well below the one that tips it
// (2 N m at 3 Hz; tipping about the heel takes 3.7 N m) does not slide: the contact forces
// shift along the sole and friction holds. Held out for what was tuned on the standing
// humanoid (HumanoidStands), Bullet's torques as impulses and its split impulse (threshold
// -1 mm, turn ERP 0): a foot alone under an ankle-like torque, no anchoring.
TEST_P(Conformance, FootUnderAnAnkleTorqueHeldOut) {
  WorldSettings settings = anchoring(false);
  settings.ground_friction = 1.0;
  settings.spring_damping = 0.0;
  start(foot_with_flywheel(), settings);
  const double x0 = read().bodies[0].x;
  double slide = 0.0, turn = 0.0;
  int i = 0;
  run(2.0, [&] {
    ++i;
    torques_[0] = 2.0 * std::sin(2.0 * std::numbers::pi * 3.0 * i * settings_.physics_dt());
    const State s = read();
    slide = std::max(slide, std::abs(s.bodies[0].x - x0));
    turn = std::max(turn, std::abs(s.bodies[0].angle));
  });
  EXPECT_BOUND("slide_m", slide, 1e-4);
  EXPECT_BOUND("turn_rad", turn, 1e-3);
}

// The humanoid standing 10 s: anchoring takes foot slip down to a tenth (or both under 0.1 mm).
TEST_P(Conformance, HumanoidStandsAnchored) {
  REQUIRE_FOOT_ANCHORING();
  const RobotDescription& r = humanoid();
  WorldSettings settings = world_for(r);
  const StandResult off = stand(backend_name(), r, settings, 10.0);
  settings.anchoring.enabled = true;
  const StandResult on = stand(backend_name(), r, settings, 10.0);
  measured("foot slip off m", off.foot_slip);
  measured("steps per second off", off.steps_per_s);
  measured("steps per second on", on.steps_per_s);
  EXPECT_TRUE(on.stood) << "fell after " << on.seconds << " s";
  // A tenth of the slip without anchoring, or both under 0.1 mm.
  EXPECT_BOUND("foot_slip_anchored_m", on.foot_slip, std::max(0.1 * off.foot_slip, 1e-4));
}

// ---------------------------------------------------------------------------------------------
// Collisions between bodies (physics/engine_rules.h, BodyCollisions): bodies of different
// articulations or collision groups collide, a robot's own parts and bodies joined by a joint
// do not.

// Scene helpers: a box of `mass` (or fixed) with its bottom at `bottom`, centred on x.
int add_box(RobotDescription& r, std::string name, double width, double height, double mass,
            double x, double bottom) {
  return scenes::add_body(r, std::move(name), scenes::box(width, height), mass,
                          {x, bottom + 0.5 * height});
}

int add_fixed_box(RobotDescription& r, std::string name, double width, double height, double x,
                  double bottom) {
  const int b = add_box(r, std::move(name), width, height, 1.0, x, bottom);
  r.bodies[static_cast<std::size_t>(b)].fixed = true;
  return b;
}

// Every contact between bodies in `s` is between `a` and `b` (a < b) and pushes (>= 0).
::testing::AssertionResult only_contacts_between(const State& s, int a, int b) {
  if (s.body_contacts.empty()) return ::testing::AssertionFailure() << "no contact between bodies";
  for (const BodyContact& c : s.body_contacts) {
    if (c.body_a != a || c.body_b != b || !(c.normal_force >= 0.0)) {
      return ::testing::AssertionFailure()
             << "contact between " << c.body_a << " and " << c.body_b << " with normal force "
             << c.normal_force << "; expected only " << a << " and " << b << ", pushing";
    }
  }
  return ::testing::AssertionSuccess();
}

// A box dropped onto one that rests on the ground lands on it and rests there: at the lower
// box's top plus its own half height, pressing on it with its weight, the pair reported.
TEST_P(Conformance, BoxLandsOnABox) {
  RobotDescription r;
  const int bottom = add_box(r, "bottom", 0.6, 0.2, 8.0, 0.0, 0.0);
  const int top = add_box(r, "top", 0.3, 0.2, 2.0, 0.05, 0.25);  // 5 cm above it
  start(r, WorldSettings{});
  run(3.0);
  const State s = read();
  const double rests_at = s.bodies[bottom].y + 0.1 + 0.1;
  EXPECT_BOUND("height_error_m", std::abs(s.bodies[top].y - rests_at), 5e-3);
  const double weight = robot_.bodies[top].mass.mass * kG;
  EXPECT_BOUND("normal_force_relative_error",
               std::abs(s.normal_force_between(bottom, top) - weight) / weight, 0.01);
  EXPECT_TRUE(only_contacts_between(s, bottom, top));
  for (const BodyContact& c : s.body_contacts) {
    EXPECT_NEAR(c.point.y, s.bodies[bottom].y + 0.1, 0.01) << "a contact off the boxes' faces";
  }
  EXPECT_FALSE(s.in_contact(top)) << "the top box touches the ground";
  // The ground carries both.
  const double both = weight + robot_.bodies[bottom].mass.mass * kG;
  EXPECT_BOUND("ground_force_relative_error", std::abs(s.normal_force(bottom) - both) / both, 0.01);
}

// A stack of four boxes of different masses and widths, built touching, rests for 5 s: the
// top box sinks little and does not drift sideways.
TEST_P(Conformance, StackRests) {
  RobotDescription r;
  const double widths[] = {0.5, 0.4, 0.35, 0.3}, masses[] = {6.0, 4.0, 2.0, 1.0};
  for (int i = 0; i < 4; ++i) {
    add_box(r, "box" + std::to_string(i), widths[i], 0.2, masses[i], 0.0, 0.2 * i);
  }
  start(r, WorldSettings{});
  const double x0 = read().bodies[3].x, y0 = read().bodies[3].y;
  double sink = 0.0, drift = 0.0;
  run(5.0, [&] {
    const State s = read();
    sink = std::max(sink, y0 - s.bodies[3].y);
    drift = std::max(drift, std::abs(s.bodies[3].x - x0));
  });
  const State s = read();
  for (int i = 0; i < 3; ++i) {  // each box carries the weight of those above it
    double above = 0.0;
    for (int k = i + 1; k < 4; ++k) above += masses[k] * kG;
    EXPECT_NEAR(s.normal_force_between(i, i + 1), above, 0.05 * above)
        << "between box " << i << " and box " << i + 1;
  }
  EXPECT_BOUND("top_sink_m", sink, 0.01);
  EXPECT_BOUND("top_drift_m", drift, 1e-3);
}

// The scene of BoxLandsOnABox as a robot file, both boxes in one collision group: the top box
// passes through the lower one and lands on the ground; without the group it lands on the box.
TEST_P(Conformance, SameCollisionGroupPassesThrough) {
  const auto scene = [](const std::string& group) {
    return "[robot]\nname = \"ghosts\"\n"
           "[[body]]\nname = \"bottom\"\nshape = \"box\"\nsize = [0.6, 0.2]\n"
           "position = [0.0, 0.1]\nmass = 8.0\n" +
           group +
           "[[body]]\nname = \"top\"\nshape = \"box\"\nsize = [0.3, 0.2]\n"
           "position = [0.05, 0.35]\nmass = 2.0\n" +
           group;
  };
  start(parse_robot(scene("collision_group = \"ghosts\"\n"), "ghosts.toml"), WorldSettings{});
  std::size_t contacts = 0;
  run(3.0, [&] { contacts += read().body_contacts.size(); });
  const State s = read();
  EXPECT_EQ(contacts, 0u) << "contacts between the boxes of one group";
  EXPECT_BOUND("landing_height_error_m", std::abs(s.bodies[1].y - 0.1), 5e-3);
  EXPECT_TRUE(s.in_contact(1)) << "the top box does not stand on the ground";

  start(parse_robot(scene(""), "solid.toml"), WorldSettings{});
  run(3.0);
  EXPECT_GT(read().bodies[1].y, 0.25) << "without the group the top box fell through";
}

// Two boxes that overlap at a hinge, each in a collision group of its own, lie on the ground:
// joined directly, they never collide (they would be thrown apart) and stay as they lie (the
// largest speed is that of the first step, g dt = 0.02 m/s, before the ground's contacts hold).
TEST_P(Conformance, JoinedBodiesDoNotCollide) {
  RobotDescription r;
  const int a = add_box(r, "left", 0.4, 0.1, 2.0, 0.0, 0.0);
  const int b = add_box(r, "right", 0.4, 0.1, 2.0, 0.3, 0.0);  // 0.1 m of overlap
  scenes::add_joint(r, "hinge", a, b, {0.15, 0.05});
  r.bodies[static_cast<std::size_t>(a)].collision_group = "left";
  r.bodies[static_cast<std::size_t>(b)].collision_group = "right";
  ASSERT_TRUE(BodyCollisions(r).pairs().empty());
  start(r, WorldSettings{});
  std::size_t contacts = 0;
  double turn = 0.0, speed = 0.0;
  run(2.0, [&] {
    const State s = read();
    contacts += s.body_contacts.size();
    turn = std::max(turn, std::abs(s.joints[0].angle));
    for (const BodyState& x : s.bodies) speed = std::max(speed, std::hypot(x.vx, x.vy));
  });
  EXPECT_EQ(contacts, 0u) << "contacts between bodies joined by a joint";
  EXPECT_BOUND("joint_turn_rad", turn, 1e-3);
  EXPECT_BOUND("largest_speed_mps", speed, 0.05);
}

// The humanoid's parts share its default group: standing, no two of them ever touch.
TEST_P(Conformance, HumanoidPartsNeverCollide) {
  const RobotDescription& r = humanoid();
  ASSERT_TRUE(BodyCollisions(r).pairs().empty());
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, world_for(r));
  for (std::size_t j = 0; j < r.joints.size(); ++j) {
    const double k = r.joints[j].max_stiffness > 0.0 ? r.joints[j].max_stiffness : 800.0;
    sim.springs()[j] = {k, 0.0};  // as HumanoidStands holds it
  }
  std::size_t contacts = 0;
  for (int i = 0; i < 120; ++i) {
    sim.step();
    contacts += sim.state().body_contacts.size();
  }
  EXPECT_EQ(contacts, 0u);
  EXPECT_FALSE(sim.state().contacts.empty()) << "the feet left the ground";
}

// A box dropped onto a fixed shelf above the ground lands on it and rests there.
TEST_P(Conformance, BoxLandsOnAFixedBody) {
  RobotDescription r;
  const int shelf = add_fixed_box(r, "shelf", 1.0, 0.1, 0.0, 0.5);
  const int box = add_box(r, "box", 0.3, 0.2, 2.0, 0.1, 0.7);  // 10 cm above it
  start(r, WorldSettings{});
  run(3.0);
  const State s = read();
  EXPECT_BOUND("height_error_m", std::abs(s.bodies[box].y - (0.6 + 0.1)), 5e-3);
  const double weight = robot_.bodies[box].mass.mass * kG;
  EXPECT_BOUND("normal_force_relative_error",
               std::abs(s.normal_force_between(shelf, box) - weight) / weight, 0.01);
  EXPECT_TRUE(only_contacts_between(s, shelf, box));
  EXPECT_TRUE(s.contacts.empty()) << "a contact with the ground";
  EXPECT_NEAR(s.bodies[shelf].y, 0.55, 1e-6) << "the shelf moved";
}

// A fixed body of every shape, turned, is where the description puts it: a ball dropped 2 cm
// onto its top rests there (box and capsule stood on end, a trapezoid upside down, a circle;
// on the round tops the ball balances for far longer than the 0.25 s it is watched).
TEST_P(Conformance, BallRestsOnFixedShapes) {
  struct Case {
    const char* name;
    Shape shape;
    double angle, top;  // the shape's top above its origin when turned by angle
  };
  const double pi = std::numbers::pi;
  const Case cases[] = {
      {"box", scenes::box(0.4, 0.1), 0.5 * pi, 0.2},
      {"trapezoid", scenes::polygon({{-0.2, -0.1}, {0.2, -0.1}, {0.1, 0.1}, {-0.1, 0.1}}), pi, 0.1},
      {"circle", scenes::circle(0.1), 0.0, 0.1},
      {"capsule", scenes::capsule(0.3, 0.05), 0.5 * pi, 0.2}};
  double worst = 0.0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    RobotDescription r;
    const int fixed = scenes::add_body(r, "fixed", c.shape, 1.0, {0.0, 0.5}, c.angle);
    r.bodies[static_cast<std::size_t>(fixed)].fixed = true;
    const double top = 0.5 + c.top;
    const int ball =
        scenes::add_body(r, "ball", scenes::circle(0.05), 0.5, {0.0, top + 0.02 + 0.05});
    start(r, WorldSettings{});
    run(0.25);
    const State s = read();
    const double rests_at = lowest_point(robot_.bodies[ball], s.bodies[ball]).y;
    EXPECT_TRUE(only_contacts_between(s, fixed, ball));
    measured(std::string(c.name) + " rest height error m", rests_at - top);
    worst = std::max(worst, std::abs(rests_at - top));
  }
  EXPECT_BOUND("rest_height_error_m", worst, 5e-3);
}

// A ball of restitution `e` dropped `drop` onto a fixed box (restitution 0) high above the
// ground: the highest its lowest point rises above the box after the first impact, or -1.
double rebound_off_a_body(std::string_view backend, double e, double drop) {
  RobotDescription r;
  add_fixed_box(r, "shelf", 1.0, 0.1, 0.0, 0.9);
  const int ball =
      scenes::add_body(r, "ball", scenes::circle(0.1), 1.0, {0.0, 1.1 + drop}, 0.0, 0.8, e);
  auto b = make_backend(backend);
  const WorldSettings settings;
  b->reset(r, settings);
  const double dt = settings.physics_dt();
  const std::vector<double> none;
  State s;
  double apex = -1.0;
  for (int i = 0; i < static_cast<int>(std::lround(1.2 / dt)); ++i) {
    b->step(none, dt);
    b->read_state(s);
    if (apex < 0.0 && s.bodies[ball].vy >= 0.0) apex = 0.0;  // the impact
    if (apex >= 0.0) apex = std::max(apex, s.bodies[ball].y - 0.1 - 1.0);
  }
  return apex;
}

// Restitution between bodies mixes as with the ground (the larger of the two), and the
// restitution threshold holds: a ball of 0.5 rises to e^2 of its drop off a fixed box, and
// does not bounce from 2 cm.
TEST_P(Conformance, RestitutionBetweenBodies) {
  const double e = 0.5, drop = 1.0;
  const double apex = rebound_off_a_body(backend_name(), e, drop);
  measured("rebound height m", apex);
  ASSERT_GE(apex, 0.0) << "the ball never hit the box";
  EXPECT_BOUND("rebound_relative_error", std::abs(apex - e * e * drop) / (e * e * drop), 0.05);
  EXPECT_BOUND("rebound_below_threshold_m", rebound_off_a_body(backend_name(), e, 0.02), 1e-3);
}

// Friction between bodies mixes as with the ground (the geometric mean): under tilted gravity a
// box on a fixed shelf sticks when tan a < mu and slides at g (sin a - mu cos a) beyond.
TEST_P(Conformance, FrictionBetweenBodies) {
  const double shelf_mu = 1.2, box_mu = 0.3, mu = std::sqrt(shelf_mu * box_mu);
  double stick = 0.0, slide = 0.0;
  for (const double ratio : {0.7, 1.5}) {
    const double a = std::atan(ratio * mu);
    WorldSettings settings;
    settings.gravity = {kG * std::sin(a), -kG * std::cos(a)};
    RobotDescription r;
    const int shelf = add_fixed_box(r, "shelf", 20.0, 0.1, 0.0, 0.5);
    r.bodies[static_cast<std::size_t>(shelf)].friction = shelf_mu;
    const int box = add_box(r, "box", 0.4, 0.2, 5.0, 0.0, 0.6);
    r.bodies[static_cast<std::size_t>(box)].friction = box_mu;
    start(r, settings);
    const double x0 = read().bodies[box].x;
    run(0.5);
    const double v1 = read().bodies[box].vx;
    run(1.0);
    const State s = read();
    if (ratio < 1.0) {
      stick = std::abs(s.bodies[box].x - x0);
    } else {
      const double expected = kG * (std::sin(a) - mu * std::cos(a));
      slide = std::abs((s.bodies[box].vx - v1) - expected) / expected;
    }
  }
  EXPECT_BOUND("creep_while_sticking_m", stick, 1e-3);
  EXPECT_BOUND("sliding_acceleration_relative_error", slide, 0.05);
}

// A busy scene of colliding bodies (a tilted box and a ball dropped onto a box, all of them on
// a fixed shelf) gives the same bits, contacts between bodies included, from two fresh worlds
// and after a reset.
std::vector<double> collision_bits(PhysicsBackend& b, const RobotDescription& r) {
  const WorldSettings settings;
  b.reset(r, settings);
  const std::vector<double> none;
  for (int i = 0; i < 1200; ++i) b.step(none, settings.physics_dt());
  State s;
  b.read_state(s);
  std::vector<double> out;
  for (const BodyState& x : s.bodies) out.insert(out.end(), {x.x, x.y, x.angle, x.vx, x.vy});
  for (const BodyContact& c : s.body_contacts) {
    out.insert(out.end(), {static_cast<double>(c.body_a), static_cast<double>(c.body_b), c.point.x,
                           c.point.y, c.normal_force});
  }
  return out;
}

TEST_P(Conformance, BodyContactsAreDeterministic) {
  RobotDescription r;
  add_fixed_box(r, "shelf", 2.0, 0.1, 0.0, 0.3);
  add_box(r, "base", 0.5, 0.2, 3.0, 0.1, 0.4);
  const int tilted = add_box(r, "tilted", 0.3, 0.15, 1.0, 0.2, 0.9);
  r.bodies[static_cast<std::size_t>(tilted)].angle = 0.3;
  scenes::add_body(r, "ball", scenes::circle(0.08), 0.5, {-0.05, 1.4}, 0.0, 0.6, 0.3);
  auto first = make_backend(backend_name());
  const std::vector<double> a = collision_bits(*first, r);
  const std::vector<double> again = collision_bits(*first, r);
  const std::vector<double> fresh = collision_bits(*make_backend(backend_name()), r);
  ASSERT_GT(a.size(), 4u * 5u) << "no contact between bodies at the end";
  EXPECT_TRUE(same_bits(a, fresh));
  EXPECT_TRUE(same_bits(a, again));
}

// Stepping a scene whose bodies collide allocates nothing either (the contact pools between
// bodies are preallocated).
TEST_P(Conformance, SteppingWithBodyContactsDoesNotAllocate) {
  RobotDescription r;
  for (int i = 0; i < 3; ++i) add_box(r, "box" + std::to_string(i), 0.4, 0.2, 2.0, 0.0, 0.2 * i);
  Simulation sim(make_backend(backend_name()));
  sim.reset(r, WorldSettings{});
  for (int i = 0; i < 60; ++i) sim.step();
  ASSERT_FALSE(sim.state().body_contacts.empty());
  std::size_t allocations = 0;
  {
    const ::gaitlab::testing::AllocationCounter counter;
    for (int i = 0; i < 60; ++i) sim.step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0u) << "allocations in 60 control steps";
}

INSTANTIATE_TEST_SUITE_P(Backends, Conformance, ::testing::ValuesIn(backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace gaitlab
