// MuJoCo-only tests: what only the MuJoCo backend has (its kinematic tree, the restitution
// mapping, MuJoCo's warnings as errors, anchors only on feet). The physics every backend must
// get right is in conformance_test.cc, with MuJoCo's bounds in physics/mujoco/conformance.toml.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "physics/engine_messages.h"
#include "physics/error.h"
#include "physics/mujoco/mujoco_backend.h"
#include "physics/mujoco/mujoco_model.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "tests/physics/scenes.h"
#include "tests/support/expect_error.h"

namespace gaitlab {
namespace {

// At damping ratio 1 the contact's penetration is r = v t exp(-t / T) (T its time constant): it
// lets go when its force 2 r' / T + r / T^2 = 0, at t = 2 T, leaving at v exp(-2). So the
// mapping must give 1 for e = exp(-2), and fall as e rises.
TEST(MujocoRestitution, DampingRatioMatchesTheCriticallyDampedContact) {
  EXPECT_NEAR(dampratio_for_restitution(std::exp(-2.0)), 1.0, 1e-3);
  double previous = 1e9;
  for (double e : {0.05, 0.2, 0.5, 0.8, 0.95}) {
    const double z = dampratio_for_restitution(e);
    EXPECT_GT(z, 0.0) << e;
    EXPECT_LT(z, previous) << e;
    previous = z;
  }
  EXPECT_EQ(dampratio_for_restitution(0.0), 0.0);
}

// Joints that close a loop cannot be MuJoCo joints (its joints build a tree): the error names
// the joint and the robot.
TEST(MujocoTree, ALoopOfJointsIsRefused) {
  RobotDescription r;
  r.name = "triangle";
  scenes::add_body(r, "a", scenes::box(0.3, 0.05), 1.0, {0.0, 1.0});
  scenes::add_body(r, "b", scenes::box(0.3, 0.05), 1.0, {0.3, 1.0});
  scenes::add_body(r, "c", scenes::box(0.3, 0.05), 1.0, {0.15, 1.2});
  scenes::add_joint(r, "ab", 0, 1, {0.15, 1.0});
  scenes::add_joint(r, "bc", 1, 2, {0.3, 1.1});
  scenes::add_joint(r, "ca", 2, 0, {0.0, 1.1});
  auto backend = make_backend("mujoco");
  EXPECT_THROW_MESSAGE(backend->reset(r, WorldSettings{}), SimulationError,
                       "' of robot 'triangle' closes a loop; MuJoCo's joints build a tree");
}

// A body that is the child of two joints: MuJoCo's tree hangs one of its parents from it, with
// the hinge turned round. Its joint angle and rate must still follow gaitlab's convention
// (child - parent - reference, from the bodies' angles), and a positive torque must still turn
// the child counter-clockwise relative to the parent.
TEST(MujocoTree, AJointTurnedRoundKeepsTheConvention) {
  RobotDescription r;
  r.name = "vee";
  scenes::add_body(r, "left", scenes::box(0.3, 0.05), 1.0, {-0.3, 1.0});
  scenes::add_body(r, "middle", scenes::box(0.3, 0.05), 2.0, {0.0, 1.0});
  scenes::add_body(r, "right", scenes::box(0.3, 0.05), 1.5, {0.3, 1.0}, 0.2);
  scenes::add_joint(r, "left_middle", 0, 1, {-0.15, 1.0});
  scenes::add_joint(r, "right_middle", 2, 1, {0.15, 1.0});
  WorldSettings settings;
  settings.gravity = {0.0, 0.0};
  auto b = make_backend("mujoco");
  b->reset(r, settings);
  const double dt = settings.physics_dt();
  const std::vector<double> torques = {0.0, 0.5};
  std::vector<JointState> joints(2);
  State s;
  for (int i = 0; i < 120; ++i) b->step(torques, dt);
  b->read_state(s);
  b->read_joints(joints);
  const JointDesc& j = r.joints[1];
  const BodyState& child = s.bodies[static_cast<std::size_t>(j.child)];
  const BodyState& parent = s.bodies[static_cast<std::size_t>(j.parent)];
  EXPECT_NEAR(joints[1].angle, child.angle - parent.angle - j.reference_angle, 1e-12);
  EXPECT_NEAR(joints[1].rate, child.omega - parent.omega, 1e-12);
  EXPECT_GT(joints[1].angle, 0.01) << "a positive torque turns the child counter-clockwise";
  EXPECT_GT(joints[1].rate, 0.0);
}

// MuJoCo's warnings end the episode as a SimulationError, as a non-finite value does on the
// other engines: a torque so large that the acceleration overflows (MuJoCo warns "bad number in
// qacc" and resets its data).
TEST(MujocoWarnings, AnOverflowingAccelerationIsASimulationError) {
  const RobotDescription r = scenes::pendulum_scene(0.5, 0.05, 1.0, {0.0, 1.0});
  auto b = make_backend("mujoco");
  const WorldSettings settings;
  b->reset(r, settings);
  const std::vector<double> torques = {1e308};
  EXPECT_THROW_MESSAGE(b->step(torques, settings.physics_dt()), SimulationError,
                       "backend mujoco: robot 'pendulum' at t = ");
  b->reset(r, settings);
  EXPECT_THROW_MESSAGE(b->step(torques, settings.physics_dt()), SimulationError,
                       "MuJoCo warns: bad number in q");
}

// Anchors are MuJoCo tendons made for the feet only (a body of role left or right foot).
// MuJoCo's errors (mju_error) exit the process by default; with a MuJoCo backend made, one
// raised deep inside MuJoCo (its stack allocator out of room) reaches the caller as a
// SimulationError, and the process goes on.
TEST(MujocoErrors, AnErrorInsideMujocoIsASimulationError) {
  const auto backend = make_backend("mujoco");
  const std::filesystem::path xml = std::filesystem::temp_directory_path() /
                                    ("gaitlab_mujoco_" + std::to_string(::getpid()) + ".xml");
  std::ofstream(xml) << "<mujoco><worldbody><body><freejoint/><geom size='0.1'/></body>"
                        "</worldbody></mujoco>";
  char error[256] = "";
  mjModel* m = mj_loadXML(xml.c_str(), nullptr, error, sizeof error);
  std::filesystem::remove(xml);
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  try {
    mj_stackAlloc(d, 1 << 30);
    ADD_FAILURE() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_STREQ(e.what(), "backend mujoco: MuJoCo error: Stack overflow");
  }
  mj_deleteData(d);
  mj_deleteModel(m);
}

TEST(MujocoAnchors, OnlyFeetCanBeAnchored) {
  RobotDescription r = scenes::box_scene(0.25, 0.06, 1.0, 0.4);
  auto b = make_backend("mujoco");
  b->reset(r, WorldSettings{});
  EXPECT_THROW_MESSAGE(b->add_anchor(0, {0.0, 0.0}), SimulationError,
                       "body 'box' of robot 'box' is not a foot");
  r.bodies[0].role = BodyRole::kLeftFoot;
  b->reset(r, WorldSettings{});
  b->add_anchor(0, {0.0, 0.0});
  EXPECT_TRUE(b->has_anchor(0));
}

// Every mujoco.KEY option reaches MuJoCo: a box dropped onto the ground and pushed sideways,
// under each option set to something else than its default, ends somewhere else than under the
// defaults (MuJoCo is deterministic, so any difference is the option's).
TEST(MujocoOptions, EveryOptionChangesTheRun) {
  RobotDescription r = scenes::box_scene(0.4, 0.2, 5.0, 0.5, 0.05);
  auto run = [&](const WorldSettings& settings) {
    auto b = make_backend("mujoco");
    b->reset(r, settings);
    b->set_external_force(0, {20.0, 0.0});
    const std::vector<double> none;
    for (int i = 0; i < 480; ++i) b->step(none, settings.physics_dt());
    State s;
    b->read_state(s);
    return s.bodies[0];
  };
  const BodyState base = run(WorldSettings{});
  const struct {
    const char* key;
    Value value;
  } options[] = {{"mujoco.integrator", Value{std::string("rk4")}},
                 {"mujoco.integrator", Value{std::string("implicit")}},
                 {"mujoco.solver", Value{std::string("pgs")}},
                 {"mujoco.solver", Value{std::string("cg")}},
                 {"mujoco.iterations", Value{std::int64_t{2}}},
                 {"mujoco.tolerance", Value{0.1}},
                 {"mujoco.noslip_iterations", Value{std::int64_t{0}}},
                 {"mujoco.cone", Value{std::string("pyramidal")}},
                 {"mujoco.contact_timeconst", Value{0.03}},
                 {"mujoco.contact_dampratio", Value{0.5}},
                 {"mujoco.contact_dmin", Value{0.5}},
                 {"mujoco.contact_dmax", Value{0.99}},
                 {"mujoco.contact_width", Value{0.01}},
                 {"mujoco.impratio", Value{5.0}}};
  for (const auto& o : options) {
    WorldSettings settings;
    set_engine_option(settings, o.key, o.value);
    const BodyState s = run(settings);
    EXPECT_TRUE(s.x != base.x || s.y != base.y || s.angle != base.angle)
        << o.key << " = " << to_toml_text(o.value) << " changed nothing";
  }
  // A bouncing contact's time constant: the same box with restitution, dropped from higher.
  r = scenes::box_scene(0.4, 0.2, 5.0, 0.5, 0.5, 0.5);
  const BodyState bouncing = run(WorldSettings{});
  WorldSettings settings;
  set_engine_option(settings, "mujoco.restitution_timeconst", Value{0.03});
  const BodyState s = run(settings);
  EXPECT_TRUE(s.x != bouncing.x || s.y != bouncing.y) << "restitution_timeconst changed nothing";
}

// MuJoCo's warnings (mju_warning, which writes MUJOCO_LOG.TXT and stdout by default) are counted
// in the episode's engine messages instead.
TEST(MujocoMessages, AreCountedNotPrinted) {
  auto backend = make_backend("mujoco");
  const RobotDescription box = scenes::box_scene(0.2, 0.2, 1.0, 0.5);
  backend->reset(box, WorldSettings{});  // installs the handlers
  EngineMessages log;
  testing::internal::CaptureStdout();
  {
    EngineMessageScope scope(log);
    mju_warning_i("Nan, Inf or huge value in QACC at DOF %d. The simulation is unstable.", 2);
  }
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
  EXPECT_EQ(log.count, 1);
  EXPECT_EQ(log.first,
            "MuJoCo: Nan, Inf or huge value in QACC at DOF 2. The simulation is unstable.");
}

// Found by fuzz_engine_step: 16 free bodies (120 colliding pairs) asked MuJoCo 2.2 for room
// for 7880 constraint rows, and it allocates njmax^2 doubles (2.5 GB); the room is capped, and
// such a scene still builds and steps.
TEST(MujocoBackend, ManyFreeBodiesAskForBoundedMemory) {
  RobotDescription r;
  r.name = "sixteen_boxes";
  for (int i = 0; i < 16; ++i) {
    scenes::add_body(r, "box" + std::to_string(i), scenes::box(0.2, 0.2), 1.0,
                     {0.3 * i, 0.1 + 0.3 * i});
  }
  const std::string xml = mujoco_xml(r, WorldSettings{}, MujocoOptions{});
  EXPECT_NE(xml.find("<size nconmax=\"600\" njmax=\"2400\"/>"), std::string::npos);
  auto b = make_backend("mujoco");
  b->reset(r, WorldSettings{});
  const std::vector<double> none;
  for (int i = 0; i < 8; ++i) b->step(none, 1.0 / 480.0);
}

}  // namespace
}  // namespace gaitlab
