// Tests of what only the ODE backend has: the signs of ODE's hinges in each way a hinge is
// attached, the Plane2D correction and what it reports, the 3D shapes' resting heights, the
// quickstep random-seed guard, reproducibility across threads, and the foot anchor's contact-joint
// row (both steppers, not a ground contact, no pull-back after giving way). The physics every
// backend must get right is in conformance_test.cc.
#include <gtest/gtest.h>
#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <thread>
#include <vector>

#include "physics/engine_messages.h"
#include "physics/error.h"
#include "physics/ode/ode_backend.h"
#include "physics/ode/ode_options.h"
#include "physics/ode/ode_testing.h"
#include "physics/registry.h"
#include "physics/simulation.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "scenes.h"
#include "tests/support/expect_error.h"

namespace gaitlab {
namespace {

constexpr double kDt = 1.0 / 480.0;

WorldSettings zero_gravity() {
  WorldSettings s;
  s.gravity = {0.0, 0.0};
  return s;
}

// Steps `steps` times with constant torques.
void run(PhysicsBackend& b, std::span<const double> torques, int steps, double dt = kDt) {
  for (int i = 0; i < steps; ++i) b.step(torques, dt);
}

std::uint64_t hash_state(const State& s) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  };
  for (const BodyState& b : s.bodies) {
    for (double v : {b.x, b.y, b.angle, b.vx, b.vy, b.omega, b.z, b.tilt}) mix(v);
  }
  for (const JointState& j : s.joints) {
    mix(j.angle);
    mix(j.rate);
  }
  for (const ContactPoint& c : s.contacts) {
    mix(c.point.x);
    mix(c.point.y);
    mix(c.normal_force);
  }
  return h;
}

// Two bodies and a fixed one: a ground pivot, a body-body hinge, and a hinge whose child is
// fixed, the three ways the backend attaches an ODE hinge.
RobotDescription three_hinges() {
  RobotDescription r;
  r.name = "three_hinges";
  const int a = scenes::add_body(r, "a", scenes::box(0.4, 0.05), 1.0, {0.2, 1.0}, 0.1);
  const int b = scenes::add_body(r, "b", scenes::box(0.4, 0.05), 2.0, {0.6, 1.0}, -0.2);
  const int f = scenes::add_body(r, "f", scenes::box(0.1, 0.1), 1.0, {-1.0, 1.0}, 0.3);
  r.bodies[f].fixed = true;
  const int c = scenes::add_body(r, "c", scenes::box(0.3, 0.05), 1.5, {-1.15, 1.0}, 0.4);
  scenes::add_joint(r, "ground_a", kGround, a, {0.0, 1.0});
  scenes::add_joint(r, "a_b", a, b, {0.4, 1.0});
  scenes::add_joint(r, "c_f", c, f, {-1.0, 1.0});  // parent moves, child is fixed
  return r;
}

TEST(OdeBackend, IsRegistered) {
  auto b = make_backend("ode");
  EXPECT_EQ(b->name(), "ode");
  EXPECT_TRUE(b->capabilities().three_dimensional);
  EXPECT_TRUE(b->capabilities().foot_anchoring);
}

// gaitlab reads joint angles from the bodies' unwrapped angles; ODE enforces the stops on its
// own hinge angle. The two must agree, in every way a hinge is attached.
TEST(OdeBackend, JointAngleAgreesWithOdeHingeAngle) {
  const RobotDescription robot = three_hinges();
  auto b = make_ode_backend();
  WorldSettings s;
  b->reset(robot, s);
  std::vector<JointState> joints(3);
  const std::vector<double> torques = {0.5, -0.3, 0.2};
  for (int step = 0; step < 200; ++step) {
    b->step(torques, kDt);
    b->read_joints(joints);
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(joints[j].angle, ode_testing::hinge_angle(*b, j), 1e-14)  // measured 8.9e-16
          << robot.joints[j].name << " at step " << step;
    }
  }
  b->read_joints(joints);
  for (int j = 0; j < 3; ++j) EXPECT_GT(std::abs(joints[j].angle), 0.01) << "did not move";
}

// A positive torque accelerates the child counter-clockwise relative to the parent, in each
// way a hinge is attached (no gravity, from rest).
TEST(OdeBackend, PositiveTorqueOpensEveryHingePositively) {
  const RobotDescription robot = three_hinges();
  for (int j = 0; j < 3; ++j) {
    auto b = make_ode_backend();
    b->reset(robot, zero_gravity());
    std::vector<double> torques(3, 0.0);
    torques[j] = 1.0;
    run(*b, torques, 48);
    std::vector<JointState> joints(3);
    b->read_joints(joints);
    EXPECT_GT(joints[j].angle, 1e-4) << robot.joints[j].name;
    EXPECT_GT(joints[j].rate, 1e-3) << robot.joints[j].name;
  }
}

// The stops hold against 10x a joint's torque in both directions, however it is attached.
TEST(OdeBackend, StopsHoldInEveryAttachment) {
  RobotDescription robot = three_hinges();
  for (JointDesc& j : robot.joints) {
    j.limited = true;
    j.lower = -0.3;
    j.upper = 0.5;
  }
  for (int j = 0; j < 3; ++j) {
    for (double sign : {1.0, -1.0}) {
      auto b = make_ode_backend();
      b->reset(robot, zero_gravity());
      std::vector<double> torques(3, 0.0);
      torques[j] = sign * 10.0 * robot.joints[j].max_torque;
      run(*b, torques, 480);
      std::vector<JointState> joints(3);
      b->read_joints(joints);
      const double limit = sign > 0 ? 0.5 : -0.3;
      // Measured 1.0e-9 rad: the stop holds the angle at the limit.
      EXPECT_NEAR(joints[j].angle, limit, 1e-8) << robot.joints[j].name << " sign " << sign;
    }
  }
}

// The initial pose replaces the description's, in body-origin terms, and the joint angle is
// still measured from the description's pose (child - parent - reference).
TEST(OdeBackend, InitialPoseIsReadBackExactly) {
  RobotDescription robot = scenes::chain_scene(2, 1.0);
  // A body whose centre of mass is far from its origin: the conversion must be exact.
  robot.bodies[1].shape = scenes::polygon({{0.0, 0.0}, {0.4, 0.0}, {0.0, 0.3}});
  robot.bodies[1].mass = compute_mass_properties(robot.bodies[1].shape, 1.0);
  std::vector<BodyState> initial(2);
  initial[0] = {.x = 0.1, .y = 1.2, .angle = 0.3, .vx = 0.5, .vy = -0.25, .omega = 1.5};
  initial[1] = {.x = 0.4, .y = 1.3, .angle = -0.6, .vx = -0.1, .vy = 0.2, .omega = -2.0};
  auto b = make_ode_backend();
  b->reset(robot, WorldSettings{}, initial);
  State state;
  b->read_state(state);
  for (int i = 0; i < 2; ++i) {
    const BodyState& got = state.bodies[i];
    const BodyState& want = initial[i];
    EXPECT_NEAR(got.x, want.x, 1e-12);
    EXPECT_NEAR(got.y, want.y, 1e-12);
    EXPECT_NEAR(got.angle, want.angle, 1e-12);
    EXPECT_NEAR(got.vx, want.vx, 1e-12);
    EXPECT_NEAR(got.vy, want.vy, 1e-12);
    EXPECT_NEAR(got.omega, want.omega, 1e-12);
  }
  EXPECT_NEAR(state.joints[0].angle, -0.6 - 0.3 - robot.joints[0].reference_angle, 1e-12);
  EXPECT_NEAR(state.joints[0].rate, -2.0 - 1.5, 1e-12);
}

// The body origin's velocity read out is the time derivative of the body origin's position
// read out, for a body spinning about a centre of mass away from its origin.
TEST(OdeBackend, OriginVelocityIsTheDerivativeOfOriginPosition) {
  RobotDescription robot;
  scenes::add_body(robot, "tri", scenes::polygon({{0.0, 0.0}, {0.5, 0.0}, {0.0, 0.4}}), 2.0,
                   {0.0, 5.0});
  std::vector<BodyState> initial = {{.x = 0.0, .y = 5.0, .vx = 0.3, .omega = 4.0}};
  auto b = make_ode_backend();
  b->reset(robot, zero_gravity(), initial);
  State s0, s1, s2;
  const double dt = 1e-4;
  b->read_state(s0);
  b->step({}, dt);
  b->read_state(s1);
  b->step({}, dt);
  b->read_state(s2);
  // Measured 1.4e-8 and 1.8e-8 m/s (the central difference's own error, omega^2 r dt^2 / 6 on
  // the rotating offset), 8.9e-16 rad/s.
  EXPECT_NEAR((s2.bodies[0].x - s0.bodies[0].x) / (2 * dt), s1.bodies[0].vx, 2e-7);
  EXPECT_NEAR((s2.bodies[0].y - s0.bodies[0].y) / (2 * dt), s1.bodies[0].vy, 2e-7);
  EXPECT_NEAR((s2.bodies[0].angle - s0.bodies[0].angle) / (2 * dt), s1.bodies[0].omega, 1e-14);
}

// Body angles are unwrapped, as Box2D's are: a body spinning for several turns reports the
// whole angle.
TEST(OdeBackend, BodyAngleIsUnwrapped) {
  RobotDescription robot;
  scenes::add_body(robot, "wheel", scenes::circle(0.1), 1.0, {0.0, 3.0});
  std::vector<BodyState> initial = {{.x = 0.0, .y = 3.0, .omega = 10.0}};
  auto b = make_ode_backend();
  b->reset(robot, zero_gravity(), initial);
  run(*b, {}, 960);  // 2 s: 20 rad, three turns
  State s;
  b->read_state(s);
  EXPECT_NEAR(s.bodies[0].angle, 20.0, 3e-12);  // measured 2.7e-13
}

// Each 2D shape rests at its 2D height on the ground: the 3D extrusions (box, convex prism,
// sphere, capsule along x) touch the ground plane where the 2D shape does.
TEST(OdeBackend, ShapesRestAtTheir2DHeight) {
  struct Case {
    const char* name;
    Shape shape;
    double angle;
    double origin_y;  // height of the body origin at rest on y = 0
  };
  const std::vector<Case> cases = {
      {"box", scenes::box(0.3, 0.1), 0.0, 0.05},
      {"circle", scenes::circle(0.12), 0.0, 0.12},
      {"capsule", scenes::capsule(0.4, 0.05), 0.0, 0.05},
      {"triangle", scenes::polygon({{0.0, 0.0}, {0.5, 0.0}, {0.0, 0.2}}), 0.0, 0.0},
      {"hexagon",
       scenes::polygon({{0.2, 0.0},
                        {0.1, 0.17320508075688773},
                        {-0.1, 0.17320508075688773},
                        {-0.2, 0.0},
                        {-0.1, -0.17320508075688773},
                        {0.1, -0.17320508075688773}}),
       0.0, 0.17320508075688773},
  };
  for (const Case& c : cases) {
    RobotDescription robot;
    scenes::add_body(robot, c.name, c.shape, 3.0, {0.0, c.origin_y + 0.002}, c.angle);
    auto b = make_ode_backend();
    b->reset(robot, WorldSettings{});
    run(*b, {}, 960);
    State s;
    b->read_state(s);
    const BodyState& body = s.bodies[0];
    // Measured (the worst shape): 1.03e-4 m below (ODE's 1e-4 m surface layer), x 1.4e-13 m,
    // angle 1.0e-6 rad, vy 6.1e-15 m/s, normal force 2.1e-14 of the weight (the triangle, its
    // geom centred on its vertices' mean; 2.4e-16 when it was centred on the body origin),
    // z 1.6e-19 m, tilt 5.8e-20 rad; bounds about ten times that.
    EXPECT_NEAR(body.y, c.origin_y, 1e-3) << c.name;
    EXPECT_NEAR(body.x, 0.0, 2e-12) << c.name;
    EXPECT_NEAR(body.angle, c.angle, 1e-5) << c.name;
    EXPECT_LT(std::abs(body.vy), 1e-13) << c.name;
    EXPECT_NEAR(s.normal_force(0), 3.0 * 9.81, 2.2e-13 * 3.0 * 9.81) << c.name;
    EXPECT_LT(std::abs(body.z), 2e-18) << c.name;
    EXPECT_LT(body.tilt, 6e-19) << c.name;
  }
}

// ODE's dWorldStep draws no random numbers, so worlds stepped in several threads at once do
// not disturb each other through ODE's process-global seed.
TEST(OdeBackend, WorldStepLeavesTheGlobalRandomSeedAlone) {
  const RobotDescription robot = scenes::chain_scene(4, 0.03);
  auto b = make_ode_backend();
  b->reset(robot, WorldSettings{});
  ode_testing::set_global_random_seed(12345);
  std::vector<double> torques = {5.0, -5.0, 3.0};
  run(*b, torques, 480);
  State s;
  b->read_state(s);
  EXPECT_FALSE(s.contacts.empty());
  EXPECT_EQ(ode_testing::global_random_seed(), 12345u);
}

// A random-torque chain on the ground: the scene for the reproducibility tests.
std::uint64_t chain_episode(const WorldSettings& settings, unsigned seed, int steps = 960) {
  const RobotDescription robot = scenes::chain_scene(5, 0.03);
  auto b = make_ode_backend();
  b->reset(robot, settings);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> torque(-20.0, 20.0);
  std::vector<double> torques(robot.joints.size());
  for (int i = 0; i < steps; ++i) {
    if (i % 8 == 0) {
      for (double& t : torques) t = torque(rng);
    }
    b->step(torques, kDt);
  }
  State s;
  b->read_state(s);
  return hash_state(s);
}

void use_stepper(WorldSettings& s, OdeStepper stepper) {
  set_engine_option(
      s, "ode.solver",
      Value{std::string(stepper == OdeStepper::kQuickStep ? "quickstep" : "worldstep")});
}

WorldSettings quickstep() {
  WorldSettings s;
  use_stepper(s, OdeStepper::kQuickStep);
  return s;
}

// QuickStep reorders constraints with ODE's global seed. Each world keeps its own seed, reset
// per episode, so what others have done to the global seed does not change an episode.
TEST(OdeBackend, QuickStepEpisodeDoesNotDependOnTheGlobalSeed) {
  ode_testing::set_global_random_seed(0);
  const std::uint64_t first = chain_episode(quickstep(), 7);
  ode_testing::set_global_random_seed(987654321);
  const std::uint64_t second = chain_episode(quickstep(), 7);
  EXPECT_EQ(first, second);
}

// Several threads, each stepping its own episodes at the same time, get the same bits as one
// thread, with either stepper.
TEST(OdeBackend, ParallelEpisodesAreReproducible) {
  for (const WorldSettings& settings : {WorldSettings{}, quickstep()}) {
    std::vector<std::uint64_t> alone;
    for (unsigned seed = 0; seed < 4; ++seed) alone.push_back(chain_episode(settings, seed));
    std::vector<std::uint64_t> together(4);
    std::vector<std::thread> threads;
    for (unsigned seed = 0; seed < 4; ++seed) {
      threads.emplace_back([&, seed] { together[seed] = chain_episode(settings, seed); });
    }
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(alone, together) << (engine_options(ode_option_schema(), settings).solver ==
                                           OdeStepper::kQuickStep
                                       ? "quickstep"
                                       : "worldstep");
  }
}

// The Plane2D correction: with dWorldStep a thrashing chain stays in the plane; the tilt
// reported is what ODE produced before the correction, so it is small but measured.
TEST(OdeBackend, Plane2DHoldsTheChainInThePlane) {
  const RobotDescription robot = scenes::chain_scene(5, 0.03);
  auto b = make_ode_backend();
  b->reset(robot, WorldSettings{});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> torque(-20.0, 20.0);
  std::vector<double> torques(robot.joints.size());
  double max_z = 0.0, max_tilt = 0.0;
  State s;
  for (int i = 0; i < 4800; ++i) {
    if (i % 8 == 0) {
      for (double& t : torques) t = torque(rng);
    }
    b->step(torques, kDt);
    b->read_state(s);
    for (const BodyState& body : s.bodies) {
      max_z = std::max(max_z, std::abs(body.z));
      max_tilt = std::max(max_tilt, body.tilt);
    }
  }
  RecordProperty("max_z_m", std::to_string(max_z));
  RecordProperty("max_tilt_rad", std::to_string(max_tilt));
  EXPECT_LT(max_z, 7e-13);     // measured 6.6e-14 m
  EXPECT_LT(max_tilt, 2e-11);  // measured 1.7e-12 rad
}

std::filesystem::path humanoid_file() {
  return std::filesystem::path(GAITLAB_SOURCE_DIR) / "robots/models/humanoid.toml";
}

// The humanoid, passive springs holding its initial pose at full stiffness, 10 s on
// dWorldStep: it stands, in the plane.
TEST(OdeBackend, HumanoidStandsOnItsSprings) {
  const RobotDescription robot = load_robot(humanoid_file());
  Simulation sim(make_ode_backend());
  sim.reset(robot, world_for(robot));
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    sim.springs()[j] = {robot.joints[j].max_stiffness, 0.0};
  }
  const int head = robot.body_with_role(BodyRole::kHead);
  ASSERT_GE(head, 0);
  const double head_y0 = sim.state().bodies[head].y;
  double max_z = 0.0, max_tilt = 0.0;
  for (int i = 0; i < 600; ++i) {
    sim.step();
    for (const BodyState& body : sim.state().bodies) {
      max_z = std::max(max_z, std::abs(body.z));
      max_tilt = std::max(max_tilt, body.tilt);
    }
  }
  EXPECT_GT(sim.state().bodies[head].y, 0.9 * head_y0);
  EXPECT_LT(max_z, 3e-13);     // measured 2.8e-14 m
  EXPECT_LT(max_tilt, 6e-16);  // measured 5.2e-17 rad
}

// QuickStep's iterations leave Plane2D's rows unconverged: the humanoid still stands, and what
// leaks out of the plane is reported in z and tilt, not hidden by the correction.
TEST(OdeBackend, QuickStepHumanoidStandsAndItsLeakIsReported) {
  const RobotDescription robot = load_robot(humanoid_file());
  Simulation sim(make_ode_backend());
  WorldSettings settings = world_for(robot);
  use_stepper(settings, OdeStepper::kQuickStep);
  sim.reset(robot, settings);
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    sim.springs()[j] = {robot.joints[j].max_stiffness, 0.0};
  }
  const int head = robot.body_with_role(BodyRole::kHead);
  const double head_y0 = sim.state().bodies[head].y;
  double max_z = 0.0, max_tilt = 0.0;
  for (int i = 0; i < 600; ++i) {
    sim.step();
    for (const BodyState& body : sim.state().bodies) {
      max_z = std::max(max_z, std::abs(body.z));
      max_tilt = std::max(max_tilt, body.tilt);
    }
  }
  std::printf(
      "[ measured ] ode quickstep humanoid standing 10 s: largest |z| m = %g, tilt rad = %g, "
      "head / start = %g\n",
      max_z, max_tilt, sim.state().bodies[head].y / head_y0);
  EXPECT_GT(sim.state().bodies[head].y, 0.9 * head_y0);
  EXPECT_GT(max_tilt, 0.0) << "quickstep's tilt is reported";
  // Measured 4.3e-5 m and 7.5e-4 rad; bounds about ten times that.
  EXPECT_LT(max_z, 5e-4);
  EXPECT_LT(max_tilt, 1e-2);
}

// Foot anchors. The ODE anchor is one friction row of a contact joint made every step (see
// ode_backend.cc); these check what follows from that and is not in the conformance suite.

// A 1 kg box foot, 25 x 6 cm, role left_foot, on the ground with friction `mu`.
RobotDescription anchor_foot(double mu) {
  RobotDescription r = scenes::box_scene(0.25, 0.06, 1.0, mu);
  r.bodies[0].role = BodyRole::kLeftFoot;
  return r;
}

WorldSettings anchor_settings(double mu, OdeStepper stepper, double max_force) {
  WorldSettings s;
  s.ground_friction = mu;
  use_stepper(s, stepper);
  s.anchoring.enabled = true;
  s.anchoring.max_force = max_force;
  return s;
}

struct AnchorPush {
  double travel = 0.0;  // m
  double worst_z = 0.0, worst_tilt = 0.0;
  bool always_anchored = true;
};

// The foot settles for 0.5 s, then is pushed sideways by half its weight for `seconds`.
AnchorPush push_anchored_foot(OdeStepper stepper, double max_force, double seconds) {
  const RobotDescription r = anchor_foot(0.4);
  const WorldSettings settings = anchor_settings(0.4, stepper, max_force);
  Simulation sim(make_ode_backend());
  sim.reset(r, settings);
  for (int i = 0; i < 30; ++i) sim.step();
  const double x0 = sim.state().bodies[0].x;
  sim.backend().set_external_force(0, {0.5 * 9.81, 0.0});
  AnchorPush out;
  const int steps = static_cast<int>(std::lround(seconds / settings.control_dt));
  for (int i = 0; i < steps; ++i) {
    sim.step();
    const BodyState& b = sim.state().bodies[0];
    out.worst_z = std::max(out.worst_z, std::abs(b.z));
    out.worst_tilt = std::max(out.worst_tilt, b.tilt);
    if (sim.state().anchors.size() != 1) out.always_anchored = false;
  }
  out.travel = std::abs(sim.state().bodies[0].x - x0);
  return out;
}

// The anchor's row is an ordinary constraint row for both of ODE's solvers: it holds (and gives
// way at max_force) with quickstep's iterations as with dWorldStep's exact LCP, and it does not
// fight the Plane2D rows (no leak out of the plane).
TEST(OdeBackend, AnchorHoldsAndGivesWayWithBothSteppers) {
  const double inf = std::numeric_limits<double>::infinity();
  const double expected = 0.5 * 0.05 * 9.81 * 2.0 * 2.0;  // 0.98 m in 2 s at 0.05 g
  for (const OdeStepper stepper : {OdeStepper::kWorldStep, OdeStepper::kQuickStep}) {
    const char* name = stepper == OdeStepper::kWorldStep ? "worldstep" : "quickstep";
    const AnchorPush held = push_anchored_foot(stepper, inf, 5.0);
    const AnchorPush slid = push_anchored_foot(stepper, 0.05 * 9.81, 2.0);
    std::printf(
        "[ measured ] ode %s anchor: held travel in 5 s m = %g, slid travel in 2 s m = %g "
        "(expected %g), largest |z| m = %g, tilt rad = %g\n",
        name, held.travel, slid.travel, expected, std::max(held.worst_z, slid.worst_z),
        std::max(held.worst_tilt, slid.worst_tilt));
    // Measured (the worse stepper): held 4.8e-8 m, slid 1.0e-3 m from the expected 0.98 m,
    // z 2.7e-8 m and tilt 2.3e-7 rad (quickstep); bounds about ten times that.
    EXPECT_TRUE(held.always_anchored) << name;
    EXPECT_LT(held.travel, 5e-7) << name;
    EXPECT_NEAR(slid.travel, expected, 0.011 * expected) << name;
    EXPECT_LT(std::max(held.worst_z, slid.worst_z), 2.7e-7) << name;
    EXPECT_LT(std::max(held.worst_tilt, slid.worst_tilt), 2.3e-6) << name;
  }
}

// The anchor's contact joint is not a ground contact: State::contacts and the load they carry
// are the same with the anchor on and off (its normal row is inert).
TEST(OdeBackend, AnchorIsNotAGroundContact) {
  const RobotDescription r = anchor_foot(0.4);
  std::size_t count[2] = {0, 0};
  double load[2] = {0.0, 0.0};
  for (int on = 0; on < 2; ++on) {
    WorldSettings settings =
        anchor_settings(0.4, OdeStepper::kWorldStep, std::numeric_limits<double>::infinity());
    settings.anchoring.enabled = on == 1;
    Simulation sim(make_ode_backend());
    sim.reset(r, settings);
    for (int i = 0; i < 60; ++i) sim.step();
    EXPECT_EQ(sim.state().anchors.size(), static_cast<std::size_t>(on));
    count[on] = sim.state().contacts.size();
    for (const ContactPoint& c : sim.state().contacts) load[on] += c.normal_force;
  }
  EXPECT_EQ(count[0], count[1]);
  EXPECT_GT(load[0], 0.0);
  // Measured: 1.8e-15 N apart (the anchor is made after the first step, which the solver's
  // warm start of the next steps sees); the same bits when it was made before the first.
  EXPECT_NEAR(load[1], load[0], 1e-12);
  EXPECT_NEAR(load[1], 9.81, 1e-12);
}

// A force-limited anchor that gave way holds the foot where it came to rest; it does not pull
// it back to the first anchor point. On a frictionless ground only the anchor holds the foot:
// pushed by 0.1 W for 0.1 s against a 0.05 W anchor, it slides about 5 mm (under the release
// distance, so the anchor is never moved) and is stopped by the anchor alone.
TEST(OdeBackend, AForceLimitedAnchorThatGaveWayDoesNotPullTheFootBack) {
  const RobotDescription r = anchor_foot(0.0);
  const WorldSettings settings = anchor_settings(0.0, OdeStepper::kWorldStep, 0.05 * 9.81);
  Simulation sim(make_ode_backend());
  sim.reset(r, settings);
  for (int i = 0; i < 30; ++i) sim.step();
  ASSERT_EQ(sim.state().anchors.size(), 1u);
  const Vec2 anchor = sim.state().anchors.front();
  const double x0 = sim.state().bodies[0].x;
  sim.backend().set_external_force(0, {0.1 * 9.81, 0.0});
  for (int i = 0; i < 6; ++i) sim.step();
  sim.backend().set_external_force(0, {0.0, 0.0});
  for (int i = 0; i < 12; ++i) sim.step();  // 0.1 s to stop, and some more
  const double stopped = sim.state().bodies[0].x;
  for (int i = 0; i < 60; ++i) sim.step();
  const double later = sim.state().bodies[0].x;
  std::printf("[ measured ] ode anchor gave way: slid m = %g, moved after stopping m = %g\n",
              stopped - x0, later - stopped);
  EXPECT_GT(stopped - x0, 0.003);
  EXPECT_LT(stopped - x0, 0.01);
  ASSERT_EQ(sim.state().anchors.size(), 1u);
  EXPECT_TRUE(sim.state().anchors.front() == anchor) << "the anchor was never moved";
  EXPECT_LT(std::abs(later - stopped), 4e-12);  // measured 3.8e-13 m
}

// A body ODE cannot simulate is refused by name; the backend is left with no world (the
// interface's rule) and can be reset again.
TEST(OdeBackend, MasslessBodyIsRefusedByName) {
  auto b = make_ode_backend();
  const RobotDescription good = scenes::box_scene(0.2, 0.2, 1.0, 0.8);
  b->reset(good, WorldSettings{});
  RobotDescription bad = good;
  bad.bodies[0].name = "ghost";
  bad.bodies[0].mass.mass = 0.0;
  try {
    b->reset(bad, WorldSettings{});
    FAIL() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(),
                 "backend ode: reset: body 'ghost': mass: expected a mass from 1e-06 to 1e+06 kg, "
                 "got 0");
  }
  EXPECT_THROW_MESSAGE(run(*b, {}, 1), SimulationError,
                       "backend ode: step: no world (call reset first)");
  b->reset(good, WorldSettings{});
  run(*b, {}, 10);
  State s;
  b->read_state(s);
  EXPECT_EQ(s.bodies.size(), 1u);
}

// ODE's messages (dMessage: "LCP internal error") are counted in the episode's engine messages,
// not written to stderr; its errors and internal assertions (dError, dDebug), which end the
// process once their handler returns, throw SimulationError instead.
TEST(OdeMessages, AreCountedNotPrinted) {
  auto backend = make_backend("ode");
  const RobotDescription box = scenes::box_scene(0.2, 0.2, 1.0, 0.5);
  backend->reset(box, WorldSettings{});  // installs the handlers
  EngineMessages log;
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  {
    EngineMessageScope scope(log);
    dMessage(3, "LCP internal error, s <= 0 (s=%.4e)", -std::numeric_limits<double>::infinity());
    dMessage(3, "and\na second\x1b[31m one");
  }
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(log.count, 2);
  EXPECT_EQ(log.first, "ODE: message 3: LCP internal error, s <= 0 (s=-inf)");
  EXPECT_EQ(one_line_message("ODE", "and\na second\x1b[31m one"), "ODE: and a second [31m one");
  EXPECT_EQ(backend->engine_messages().count, 0) << "another log, the backend's, was not in scope";
}

TEST(OdeMessages, ErrorsThrowInsteadOfEndingTheProcess) {
  auto backend = make_backend("ode");
  const RobotDescription box = scenes::box_scene(0.2, 0.2, 1.0, 0.5);
  backend->reset(box, WorldSettings{});
  EXPECT_THROW_MESSAGE(dError(2, "bad %s", "argument"), SimulationError,
                       "backend ode: ODE error 2: bad argument");
  EXPECT_THROW_MESSAGE(dDebug(1, "assertion \"%s\" failed", "x > 0"), SimulationError,
                       "backend ode: ODE internal error 1: assertion \"x > 0\" failed");
}

// Found by fuzz_engine_step: a humanoid of 1e-6 kg parts with its shins pulled 1 m and 5 m
// away from their knees. The joints' impulses make a quaternion non-finite in the first step,
// ODE's dNormalize4 asserts half-way through dWorldStep, and the world's threading object is
// left with jobs queued, on which ODE's destroy functions assert in their turn (a std::terminate
// from the destructor before the fix). Now: the step's error, the world put aside, and the
// backend resets, fails again the same way and goes away.
TEST(OdeMessages, AnAssertionHalfWayThroughAStepEndsTheEpisodeAndTheWorldGoesAway) {
  const RobotDescription robot =
      load_robot(std::filesystem::path(GAITLAB_SOURCE_DIR) /
                 "tests/fuzz/corpus/robot/crash_ode_assertion_mid_step.toml");
  const std::string error =
      "backend ode: ODE internal error 1: assertion \"!bSafeNormalize4Fault\" failed in "
      "dxNormalize4() [odemath.h:53]";
  {
    Simulation sim(make_backend("ode"));
    for (int episode = 0; episode < 2; ++episode) {
      sim.reset(robot, world_for(robot));
      EXPECT_THROW_MESSAGE(sim.step(), SimulationError, error);
    }
  }
  // The bare backend (no springs) gets there within a few steps; after it, no step runs.
  std::unique_ptr<PhysicsBackend> backend = make_backend("ode");
  backend->reset(robot, world_for(robot), {});
  const std::vector<double> torques(robot.joints.size(), 0.0);
  int steps = 0;
  try {
    for (; steps < 100; ++steps) backend->step(torques, 1.0 / 480.0);
  } catch (const SimulationError& e) {
    EXPECT_EQ(e.what(), error);
  }
  EXPECT_LT(steps, 100);
  EXPECT_THROW_MESSAGE(backend->step(torques, 1.0 / 480.0), SimulationError,
                       "backend ode: an ODE error ended the last step; reset the world first");
}

TEST(OdeMessages, APolygonWhoseBodyOriginIsOutsideItSaysNothing) {
  // ODE's convex shape says "Plane 2 does not contain the origin" on stdout when its origin is
  // outside the prism; the backend centres the geom on the polygon.
  RobotDescription r;
  scenes::add_body(r, "wedge", scenes::polygon({{0.5, 0.0}, {0.9, 0.0}, {0.7, 0.3}}), 1.0,
                   {0.0, 0.0});
  testing::internal::CaptureStdout();
  Simulation sim(make_backend("ode"));
  sim.reset(r, WorldSettings{});
  for (int i = 0; i < 60; ++i) sim.step();
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  // It rests on its flat side: its vertices' y still 0, within the contact's depth.
  EXPECT_NEAR(sim.state().bodies[0].y, 0.0, 2e-3);
  EXPECT_NEAR(sim.state().bodies[0].x, 0.0, 1e-6);
}

}  // namespace
}  // namespace gaitlab
