// The one definition of the world: a robot file's [world] and [world.ENGINE], the engines'
// option blocks, their checks and messages, and that an engine option reaches its engine.
#include "physics/world.h"

#include <gtest/gtest.h>

#include "physics/box2d/box2d_options.h"
#include "physics/bullet/bullet_options.h"
#include "physics/ode/ode_options.h"
#include "physics/registry.h"
#include "physics/simulation.h"
#include "robots/loader.h"
#include "tests/support/expect_error.h"

namespace gaitlab {
namespace {

constexpr const char* kBox = R"(
[robot]
name = "box"

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0
)";

RobotDescription robot_with(const std::string& world) {
  return parse_robot(std::string(kBox) + world, "t.toml");
}

TEST(World, RobotFileSetsTheWorldAndEngineOptions) {
  const WorldSettings w = world_for(robot_with(R"(
[world]
substeps = 4
restitution_threshold = 0.5
anchoring = true
[world.ode]
solver = "quickstep"
quickstep_iterations = 40
[world.box2d]
velocity_iterations = 12
)"));
  EXPECT_EQ(w.substeps, 4);
  EXPECT_EQ(w.restitution_threshold, 0.5);
  EXPECT_TRUE(w.anchoring.enabled);
  const OdeOptions ode = engine_options(ode_option_schema(), w);
  EXPECT_EQ(ode.solver, OdeStepper::kQuickStep);
  EXPECT_EQ(ode.quickstep_iterations, 40);
  EXPECT_EQ(ode.contact_erp, OdeOptions{}.contact_erp);
  EXPECT_EQ(engine_options(box2d_option_schema(), w).velocity_iterations, 12);
  EXPECT_EQ(engine_options(bullet_option_schema(), w).solver_iterations,
            BulletOptions{}.solver_iterations);
}

TEST(World, BadWorldValuesNameFileLineAndKey) {
  const auto error = [](const std::string& world) {
    try {
      world_for(robot_with(world));
    } catch (const LoadError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error("[world]\nsubsteps = 0\n"),
            "t.toml:12:12: world: substeps: expected an integer from 1 to 10000, got 0");
  EXPECT_EQ(error("[world]\nsubstep = 8\n"),
            "t.toml:12:11: world: substep: unknown key (did you mean 'substeps'?)");
  EXPECT_EQ(error("[world.odee]\nsolver = \"quickstep\"\n"),
            "t.toml:12:10: world: odee.solver: unknown engine 'odee' (did you mean 'ode'?); "
            "known: box2d, ode, bullet, mujoco");
  EXPECT_EQ(error("[world.bullet]\nsolver = \"pgs\"\n"),
            "t.toml:12:10: world.bullet: solver: expected one of \"sequential_impulse\", "
            "\"nncg\" or \"dantzig\", got \"pgs\"");
  EXPECT_EQ(error("[world]\nanchor_release_distance = 0.001\n"),
            "t.toml:12:27: world: anchor_release_distance: must be greater than "
            "anchor_capture_distance, so that an anchor cannot flicker on and off");
  EXPECT_EQ(error("[world]\nground_friction = -1\n"),
            "t.toml:12:19: world: ground_friction: expected a number from 0 to 1000 (inf allowed), "
            "got -1");
}

// The hash of a robot file covers its [world], engine options included; the five keys [world]
// had first are hashed as they always were (a robot without [world] keeps its old hash).
TEST(World, RobotHashCoversTheWorld) {
  const std::uint64_t plain = robot_with("").hash;
  EXPECT_NE(robot_with("[world]\nground_friction = 0.5\n").hash, plain);
  EXPECT_NE(robot_with("[world.box2d]\nvelocity_iterations = 12\n").hash, plain);
  EXPECT_EQ(robot_with("[world]\nsubsteps = 4\nslab_depth = 0.3\n").hash,
            robot_with("[world]\nslab_depth = 0.3\nsubsteps = 4\n").hash);
}

TEST(World, EngineOptionArgumentsAreChecked) {
  WorldSettings w;
  set_engine_option(w, "ode.solver", Value{std::string("quickstep")});
  EXPECT_EQ(engine_options(ode_option_schema(), w).solver, OdeStepper::kQuickStep);
  const Setting s = engine_option_argument("box2d.velocity_iterations=3", "--engine-option");
  EXPECT_EQ(s.key, "box2d.velocity_iterations");
  EXPECT_EQ(s.value, Value{std::int64_t{3}});
  EXPECT_EQ(engine_option_argument("ode.solver=quickstep", "").value,
            Value{std::string("quickstep")});
  EXPECT_THROW_MESSAGE(engine_option_argument("solver=quickstep", "--engine-option"), SettingError,
                       "--engine-option solver=quickstep: expected ENGINE.KEY=VALUE, e.g. "
                       "ode.solver=quickstep");
  EXPECT_THROW_MESSAGE(set_engine_option(w, "ode.quickstep_iterations", Value{std::int64_t{0}}),
                       SettingError,
                       "ode: quickstep_iterations: expected an integer from 1 to 100000, got 0");
}

// Every engine's options are documented with their defaults.
TEST(World, EveryEngineOptionIsDocumented) {
  const std::string doc = describe_engine_options();
  for (const std::string& name : backend_names()) {
    const SchemaBase* schema = engine_option_schema(name);
    ASSERT_NE(schema, nullptr) << name;
    for (const FieldSpec& f : schema->fields()) {
      EXPECT_NE(doc.find(name + "." + f.key + " = "), std::string::npos) << name << "." << f.key;
      EXPECT_FALSE(f.doc.empty()) << name << "." << f.key;
    }
  }
}

// The humanoid's pose after 0.5 s, passive: an engine option that changes the solver changes
// it; the same options give the same bits.
std::vector<BodyState> passive(const std::string& backend, const WorldSettings& world) {
  const RobotDescription robot =
      load_robot(std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml");
  Simulation sim(make_backend(backend));
  sim.reset(robot, world);
  for (int i = 0; i < 30; ++i) sim.step();
  return sim.state().bodies;
}

bool same(const std::vector<BodyState>& a, const std::vector<BodyState>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].angle != b[i].angle) return false;
  }
  return true;
}

TEST(World, EngineOptionsReachTheirEngine) {
  const std::pair<const char*, std::pair<const char*, Value>> changes[] = {
      {"box2d", {"box2d.velocity_iterations", Value{std::int64_t{1}}}},
      {"ode", {"ode.solver", Value{std::string("quickstep")}}},
      {"bullet", {"bullet.solver_iterations", Value{std::int64_t{2}}}},
  };
  for (const auto& [backend, option] : changes) {
    WorldSettings changed;
    set_engine_option(changed, option.first, option.second);
    const std::vector<BodyState> base = passive(backend, WorldSettings{});
    EXPECT_FALSE(same(passive(backend, changed), base)) << option.first;
    EXPECT_TRUE(same(passive(backend, changed), passive(backend, changed))) << option.first;
    // Another engine's options are carried along and ignored.
    WorldSettings other;
    set_engine_option(
        other, std::string(backend) == "box2d" ? "ode.solver" : "box2d.continuous",
        std::string(backend) == "box2d" ? Value{std::string("quickstep")} : Value{true});
    EXPECT_TRUE(same(passive(backend, other), base)) << backend;
  }
}

}  // namespace
}  // namespace gaitlab
