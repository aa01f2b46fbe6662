// Bullet-only tests: what only the Bullet backend has (its options, its conventions checked
// against Bullet's own, the causes of the foot skating). The physics every backend must get
// right is in conformance_test.cc; the option studies (skating variants, the anchor's rows,
// speed) are printed by benchmarks/bullet_study. Figures printed with [bullet] are the
// measurements quoted in the backend's report; each bound is about ten times the measured
// residual given beside it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "benchmarks/bullet_humanoid.h"
#include "physics/bullet/bullet_backend.h"
#include "physics/bullet/bullet_options.h"
#include "physics/engine_messages.h"
#include "physics/error.h"
#include "physics/registry.h"
#include "physics/simulation.h"
#include "physics/world.h"
#include "tests/physics/scenes.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

constexpr double kG = 9.81;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

WorldSettings settings_480() {
  WorldSettings s;
  s.control_dt = 1.0 / 60.0;
  s.substeps = 8;
  return s;
}

// Steps a backend with zero torques and returns the State after `steps` physics steps.
State run_passive(PhysicsBackend& backend, int steps, double dt) {
  std::vector<double> zero(static_cast<std::size_t>(backend.joint_count()), 0.0);
  for (int i = 0; i < steps; ++i) backend.step(zero, dt);
  State s;
  backend.read_state(s);
  return s;
}

TEST(Bullet, IsRegisteredAndThreeDimensional) {
  auto backend = make_backend("bullet");
  EXPECT_EQ(backend->name(), "bullet");
  EXPECT_TRUE(backend->capabilities().three_dimensional);
  EXPECT_TRUE(backend->capabilities().foot_anchoring);
}

// stepSimulation(dt, 0, dt) must take exactly one internal step of dt per call: after n calls a
// free body's velocity is exactly n g dt and its drop g dt^2 n (n + 1) / 2 (semi-implicit
// Euler), to round-off.
TEST(Bullet, FreeFallOneInternalStepPerCall) {
  const RobotDescription robot = scenes::box_scene(0.2, 0.2, 2.0, 0.8, 20.0);
  const WorldSettings settings = settings_480();
  const double dt = settings.physics_dt();
  auto backend = make_bullet_backend();
  backend->reset(robot, settings);
  const int n = 480;
  const State s = run_passive(*backend, n, dt);
  EXPECT_NEAR(s.bodies[0].vy, -kG * n * dt, 4e-13);  // measured 3.7e-14 m/s
  const double t = n * dt;
  const double y0 = robot.bodies[0].position.y;
  const double drop = y0 - s.bodies[0].y;
  const double euler = kG * dt * dt * n * (n + 1) / 2.0;
  EXPECT_NEAR(drop, euler, 1e-12);
  std::printf("[bullet] free fall 1 s: drop %.6f m, semi-implicit Euler %.6f m, analytic %.6f m\n",
              drop, euler, 0.5 * kG * t * t);
}

// The joint angle convention against the bodies: a positive torque turns the child
// counter-clockwise and the joint angle (child - parent - reference) grows; read_joints and the
// body angles agree; the hinge's limits (asymmetric) hold the angle in [lower, upper] under 10x
// the torque that would hold the rod horizontal.
TEST(Bullet, JointSignAndAsymmetricLimits) {
  const double lower = -0.3, upper = 0.8;
  RobotDescription robot = scenes::pendulum_scene(0.5, 0.05, 1.0, {0.0, 1.0}, lower, upper);
  robot.bodies[0].angle = 0.0;
  const WorldSettings settings = settings_480();
  const double dt = settings.physics_dt();
  const double hold = 1.0 * kG * 0.25;  // m g d: the torque of gravity on the horizontal rod
  for (double sign : {1.0, -1.0}) {
    auto backend = make_bullet_backend();
    backend->reset(robot, settings);
    const std::vector<double> torque{sign * 10.0 * hold};
    double extreme = 0.0;
    State s;
    for (int i = 0; i < 2 * 480; ++i) {
      backend->step(torque, dt);
      backend->read_state(s);
      extreme =
          sign > 0 ? std::max(extreme, s.joints[0].angle) : std::min(extreme, s.joints[0].angle);
      ASSERT_NEAR(s.joints[0].angle, s.bodies[0].angle - robot.joints[0].reference_angle, 1e-12);
      ASSERT_NEAR(s.joints[0].rate, s.bodies[0].omega, 1e-12);
    }
    // Measured: the angle ends 5.1e-12 rad from the limit; the extreme is 1.2e-3 rad past it.
    const double limit = sign > 0 ? upper : lower;
    EXPECT_NEAR(s.joints[0].angle, limit, 1e-10) << "torque sign " << sign;
    EXPECT_LT(std::abs(extreme - limit), 0.013) << "overshoot past the limit, sign " << sign;
    std::printf("[bullet] limit %+.2f under 10x torque: final %+.5f, extreme %+.5f rad\n", limit,
                s.joints[0].angle, extreme);
  }
}

// Friction is mix_friction(body, ground), not Bullet's clamped product: a box of friction 0.09
// on a ground of 1.0 (mixed 0.3; Bullet's product would be 0.09) under gravity tilted by 20 deg
// (tan = 0.364) slides with g (sin a - 0.3 cos a).
TEST(Bullet, FrictionIsTheMixedValue) {
  const double a = 20.0 * std::numbers::pi / 180.0;
  const RobotDescription robot = scenes::box_scene(0.4, 0.2, 5.0, 0.09);
  WorldSettings settings = settings_480();
  settings.ground_friction = 1.0;
  settings.gravity = {kG * std::sin(a), -kG * std::cos(a)};
  auto backend = make_bullet_backend();
  backend->reset(robot, settings);
  const State s = run_passive(*backend, 480, settings.physics_dt());
  const double mu = mix_friction(0.09, 1.0);
  const double expected = kG * (std::sin(a) - mu * std::cos(a));
  // Measured 2.7e-15 m/s^2; Bullet's product of the frictions would be 1.0 m/s^2 faster.
  EXPECT_NEAR(s.bodies[0].vx / 1.0, expected, 3e-14);
}

// A chain under random torques: everything Bullet lets leak out of the plane is exactly 0.
TEST(Bullet, PlanarFactorsHoldZAndTiltAtZero) {
  const RobotDescription robot = scenes::chain_scene(5, 0.5);
  const WorldSettings settings = settings_480();
  auto backend = make_bullet_backend();
  backend->reset(robot, settings);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-30.0, 30.0);
  std::vector<double> torques(robot.joints.size());
  double z = 0.0, tilt = 0.0;
  State s;
  for (int i = 0; i < 10 * 480; ++i) {
    if (i % 8 == 0) {
      for (double& t : torques) t = u(rng);
    }
    backend->step(torques, settings.physics_dt());
    if (i % 8 == 7) {
      backend->read_state(s);
      for (const BodyState& b : s.bodies) {
        z = std::max(z, std::abs(b.z));
        tilt = std::max(tilt, std::abs(b.tilt));
      }
    }
  }
  EXPECT_EQ(z, 0.0);
  EXPECT_EQ(tilt, 0.0);
  std::printf("[bullet] chain, 10 s of random torques: max |z| %.3e m, max tilt %.3e rad\n", z,
              tilt);
}

// ---------------------------------------------------------------------------- humanoid

// The humanoid holding its initial pose with springs of 800 N m/rad on every joint, 10 s.
TEST(BulletHumanoid, StandsTenSecondsUnderItsSprings) {
  const bench::HumanoidRun r = bench::run_bullet_humanoid({}, {.stiffness = 800.0});
  std::printf(
      "[bullet] humanoid k=800, 10 s: head min %.4f of start, foot travel %.3e m, "
      "probe slip %.3e m, penetration %.3e m, joint separation %.3e m\n",
      r.head_min_fraction, r.foot_travel, r.foot_slip, r.max_penetration, r.joint_separation);
  // Measured 0.9996, 1.36e-5 m (foot travel), 1.03e-4 m (penetration).
  EXPECT_GT(r.head_min_fraction, 0.99);
  EXPECT_LT(r.foot_travel, 1.4e-4);
  EXPECT_LT(r.max_penetration, 1.1e-3);
}

// The cause of the skating, isolated: a box resting on the ground under a torque well below the
// one that would tip it (m g w / 2 = 19.6 N m) must not move: the normal forces shift towards
// one edge and friction holds. With btRigidBody::applyTorque Bullet's friction rows do not see
// the velocity the torque gives the box, which turns about its centre of mass and slides; with
// the torque as an impulse (the backend's default) it stays put.
double resting_box_slide_under_torque(bool torques_as_impulses) {
  RobotDescription r = scenes::box_scene(0.4, 0.2, 10.0, 1.0);
  // A 5 kg disc pivoted at the box's centre (it never reaches the ground); the joint's torque
  // acts on the box and its reaction on the disc, so the box gets a pure torque.
  const int disc = scenes::add_body(r, "disc", scenes::circle(0.09), 5.0, {0.0, 0.1});
  scenes::add_joint(r, "axle", disc, 0, {0.0, 0.1});
  BulletOptions o;
  o.torques_as_impulses = torques_as_impulses;
  auto backend = make_bullet_backend(o);
  const WorldSettings settings = settings_480();
  backend->reset(r, settings);
  const double dt = settings.physics_dt();
  double slide = 0.0;
  State s;
  for (int i = 0; i < 2 * 480; ++i) {
    const double t = i * dt;
    const std::vector<double> torque = {5.0 * std::sin(2.0 * std::numbers::pi * 2.0 * t)};
    backend->step(torque, dt);
    backend->read_state(s);
    slide = std::max(slide, std::abs(s.bodies[0].x));
  }
  return slide;
}

TEST(Bullet, TorqueOnARestingBoxDoesNotSlideIt) {
  const double as_impulses = resting_box_slide_under_torque(true);
  const double apply_torque = resting_box_slide_under_torque(false);
  std::printf(
      "[bullet] resting box, 5 N m at 2 Hz for 2 s: slides %.3e m with torque impulses, "
      "%.3e m with applyTorque\n",
      as_impulses, apply_torque);
  EXPECT_LT(as_impulses, 4.1e-7);  // measured 4.0e-8 m
  // Bullet's behaviour, kept as evidence of the cause: if a Bullet release fixes its friction
  // rows this starts failing, and the impulses can go.
  EXPECT_GT(apply_torque, 1e-4);
}

// Localises the skating: with both feet made static bodies (welded to the world) the same
// springs hold the rest of the humanoid up at Bullet's default 10 iterations, so the hinges,
// the springs and the planar factors are sound; the fault is in the foot-ground contacts (their
// friction rows, blind to applyTorque: see TorqueOnARestingBoxDoesNotSlideIt).
TEST(BulletHumanoid, StandsWithFeetWelded) {
  RobotDescription robot = bench::bullet_study_humanoid();
  robot.bodies[static_cast<std::size_t>(robot.body_with_role(BodyRole::kLeftFoot))].fixed = true;
  robot.bodies[static_cast<std::size_t>(robot.body_with_role(BodyRole::kRightFoot))].fixed = true;
  const WorldSettings settings = world_for(robot);
  Simulation sim(make_bullet_backend());
  sim.reset(robot, settings);
  for (SpringCommand& s : sim.springs()) s = {800.0, 0.0};
  const int head = robot.body_with_role(BodyRole::kHead);
  const double head0 = sim.state().bodies[static_cast<std::size_t>(head)].y;
  double lowest = 1.0;
  for (int i = 0; i < 600; ++i) {
    sim.step();
    lowest = std::min(lowest, sim.state().bodies[static_cast<std::size_t>(head)].y / head0);
  }
  std::printf("[bullet] humanoid with welded feet, k=800, 10 s: head min %.4f of start\n", lowest);
  EXPECT_GT(lowest, 0.99);
}

// ---------------------------------------------------------------------------- foot anchoring

// A 1 kg box foot (25 x 6 cm, friction 0.4) resting on the ground, role left foot.
RobotDescription anchor_foot() {
  RobotDescription r = scenes::box_scene(0.25, 0.06, 1.0, 0.4);
  r.bodies[0].role = BodyRole::kLeftFoot;
  return r;
}

WorldSettings anchor_settings(double max_force = std::numeric_limits<double>::infinity()) {
  WorldSettings s = settings_480();
  s.ground_friction = 0.4;
  s.anchoring.max_force = max_force;
  return s;
}

// The anchor's frame is at the anchor point, not at the centre of mass: a foot whose centre of
// mass is off its middle, spinning in zero gravity and anchored at a point 5 mm below its sole
// off to one side, keeps that point's x while it turns; y and rotation stay free.
TEST(BulletAnchoring, PinsThePointNotTheCentreOfMass) {
  RobotDescription r = anchor_foot();
  r.bodies[0].mass.center = {0.06, 0.01};
  WorldSettings settings = anchor_settings();
  settings.gravity = {0.0, 0.0};
  const double y0 = r.bodies[0].position.y;
  std::vector<BodyState> initial(1);
  initial[0] = BodyState{0.0, y0 + 0.05, 0.0, 0.0, 0.4, 3.0};  // rising and turning
  auto backend = make_bullet_backend();
  backend->reset(r, settings, initial);
  const Vec2 p{-0.1, y0 + 0.05 - 0.03 - 0.005};
  backend->add_anchor(0, p);
  // The pinned point in the foot's frame (origin = the body origin of the description).
  const Vec2 local = rotate(p - Vec2{0.0, y0 + 0.05}, 0.0);
  const double dt = settings.physics_dt();
  double worst = 0.0;
  State s;
  for (int i = 0; i < 480; ++i) {
    backend->step(std::vector<double>{}, dt);
    backend->read_state(s);
    const Vec2 pin = to_world(local, {s.bodies[0].x, s.bodies[0].y}, s.bodies[0].angle);
    worst = std::max(worst, std::abs(pin.x - p.x));
  }
  std::printf("[bullet] anchored spinning foot, 1 s: pin x error %.3e m, turned %.3f rad\n", worst,
              s.bodies[0].angle);
  EXPECT_LT(worst, 9e-5);  // measured 8.4e-6 m
  EXPECT_GT(s.bodies[0].angle, 1.0) << "rotation must stay free";
  EXPECT_GT(s.bodies[0].y, y0 + 0.05 + 0.2) << "vertical motion must stay free";
}

// A force-limited anchor that gave way does not pull the foot back: pushed past its limit for
// 0.5 s, then let go, the foot slows under friction and stops where it is; x never decreases.
// Made directly on the backend (no FootAnchoring, which would re-anchor the sliding foot).
TEST(BulletAnchoring, ASlidFootIsNotPulledBack) {
  const RobotDescription r = anchor_foot();
  const WorldSettings settings = anchor_settings(0.05 * kG);
  auto backend = make_bullet_backend();
  backend->reset(r, settings);
  const double dt = settings.physics_dt();
  State s;
  run_passive(*backend, 60, dt);
  backend->read_state(s);
  backend->add_anchor(0, {s.bodies[0].x, 0.0});
  const double x0 = s.bodies[0].x;
  backend->set_external_force(0, {0.5 * kG, 0.0});
  double back = 0.0, last = x0;
  for (int i = 0; i < 480; ++i) {
    if (i == 240) backend->set_external_force(0, {0.0, 0.0});
    backend->step(std::vector<double>{}, dt);
    backend->read_state(s);
    back = std::max(back, last - s.bodies[0].x);
    last = s.bodies[0].x;
  }
  // 0.5 s at (0.5 - 0.4 - 0.05) g: 0.061 m, then it stops within 0.06 s at 0.45 g.
  const double slid = last - x0;
  std::printf("[bullet] limited anchor, pushed 0.5 s then let go: slid %.4f m, moved back %.3e m\n",
              slid, back);
  EXPECT_NEAR(slid, 0.5 * 0.05 * kG * 0.25 * (1.0 + 0.05 / 0.45), 2.2e-5);  // measured 2.1e-6 m
  EXPECT_LT(back, 2.5e-12);                                                 // measured 2.5e-13 m
  EXPECT_TRUE(backend->has_anchor(0));
}

// reset() drops the anchors with the old world: the foot of the new episode slides freely.
// Removing and re-making an anchor (the same Bullet constraint, reused) holds again.
TEST(BulletAnchoring, ResetDropsAnchorsAndReAnchoringHolds) {
  const RobotDescription r = anchor_foot();
  const WorldSettings settings = anchor_settings();
  const double dt = settings.physics_dt();
  auto backend = make_bullet_backend();
  auto push_for = [&](double seconds) {
    State s;
    backend->read_state(s);
    const double x0 = s.bodies[0].x;
    backend->set_external_force(0, {0.5 * kG, 0.0});
    s = run_passive(*backend, static_cast<int>(std::lround(seconds / dt)), dt);
    backend->set_external_force(0, {0.0, 0.0});
    return s.bodies[0].x - x0;
  };
  backend->reset(r, settings);
  run_passive(*backend, 60, dt);
  backend->add_anchor(0, {0.0, 0.0});
  const double held = push_for(0.5);
  backend->remove_anchor(0);
  const double freed = push_for(0.5);
  State s;
  backend->read_state(s);
  backend->add_anchor(0, {s.bodies[0].x, 0.0});
  const double held_again = push_for(0.5);
  backend->reset(r, settings);
  EXPECT_FALSE(backend->has_anchor(0));
  run_passive(*backend, 60, dt);
  const double after_reset = push_for(0.5);
  std::printf("[bullet] anchor held %.2e m, freed %.4f m, re-made %.2e m, after reset %.4f m\n",
              held, freed, held_again, after_reset);
  EXPECT_LT(std::abs(held), 5e-12);       // measured 4.4e-13 m
  EXPECT_LT(std::abs(held_again), 1e-6);  // measured 4.0e-7 m
  // From rest at 0.1 g for 240 steps of semi-implicit Euler: 0.1 g dt^2 240 241 / 2 = 0.12314 m
  // (0.5 a t^2 = 0.12263); freed, the foot starts at rest too. Measured within 4.4e-6 m.
  const double euler = 0.1 * kG * dt * dt * 240.0 * 241.0 / 2.0;
  EXPECT_NEAR(freed, euler, 5e-5);
  EXPECT_NEAR(after_reset, euler, 5e-5);
}

// The humanoid under its stiffest springs (each joint's max_stiffness), standing 10 s anchored:
// both feet stay anchored and do not move. (bullet_study prints the same with anchoring off,
// pushed, and with the anchor's redundant rows.)
TEST(BulletHumanoid, StandsAnchored) {
  const bench::HumanoidRun on = bench::run_bullet_humanoid({}, {.anchoring = true});
  std::printf("[bullet] humanoid standing 10 s anchored: head min %.4f, foot travel %.3e m\n",
              on.head_min_fraction, on.foot_travel);
  EXPECT_GT(on.head_min_fraction, 0.99);
  EXPECT_GT(on.anchored_fraction, 0.99) << "both feet stand anchored";
  EXPECT_LT(on.foot_travel, 1.3e-4);  // measured 1.29e-5 m
}

// ---------------------------------------------------------------------------- determinism

// A hash of the bits of every body's state after 2 s of seeded random spring torques.
std::uint64_t humanoid_hash(int seconds = 2) {
  const RobotDescription& robot = bench::bullet_study_humanoid();
  const WorldSettings settings = world_for(robot);
  Simulation sim(make_bullet_backend());
  sim.reset(robot, settings);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> k(0.0, 800.0), r(-0.5, 0.5);
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&](double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    h = (h ^ bits) * 1099511628211ull;
  };
  for (int i = 0; i < seconds * 60; ++i) {
    for (SpringCommand& s : sim.springs()) s = {k(rng), r(rng)};
    sim.step();
    for (const BodyState& b : sim.state().bodies) {
      for (double v : {b.x, b.y, b.angle, b.vx, b.vy, b.omega}) mix(v);
    }
  }
  return h;
}

TEST(BulletDeterminism, TwiceInOneProcessAndInTwoThreads) {
  const std::uint64_t a = humanoid_hash();
  const std::uint64_t b = humanoid_hash();
  EXPECT_EQ(a, b);
  std::uint64_t t1 = 0, t2 = 0;
  std::thread x([&] { t1 = humanoid_hash(); });
  std::thread y([&] { t2 = humanoid_hash(); });
  x.join();
  y.join();
  EXPECT_EQ(t1, a);
  EXPECT_EQ(t2, a);
}

TEST(BulletDeterminism, TwoProcesses) {
  const std::string theirs = testing::run_in_child([] { return std::to_string(humanoid_hash()); });
  EXPECT_EQ(theirs, std::to_string(humanoid_hash()));
}

// Bullet's warning of a bounding box over 1e6 m across reaches the episode's engine messages;
// the blow-up bounds (off here) would have ended the episode first.
TEST(BulletMessages, AnOverflowingBoundingBoxIsCounted) {
  const RobotDescription r = scenes::box_scene(0.2, 0.2, 1.0, 0.5);
  WorldSettings settings;
  settings.explosion = {kInfinity, kInfinity, kInfinity, kInfinity};
  BodyState s;
  s.y = 1.0;
  s.vx = 1e9;  // 2e6 m in one step of 1/480 s
  Simulation sim(make_backend("bullet"));
  sim.reset(r, settings, std::vector<BodyState>{s});
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  sim.step();
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  const EngineMessages& m = sim.backend().engine_messages();
  EXPECT_GE(m.count, 1);
  EXPECT_EQ(m.first, "Bullet: Overflow in AABB, object removed from simulation");
}

}  // namespace
}  // namespace gaitlab
