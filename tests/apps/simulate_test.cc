// The simulate program as a user runs it: its JSON contract, its errors, its files.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "physics/geometry.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::run_program;

const std::string kSimulate = GAITLAB_SIMULATE;
const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";

std::string one_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

class SimulateOnBackend : public ::testing::TestWithParam<std::string> {};

// --json lists the last step's contacts: a 1 kg box resting on a 4 kg box is pushed up by its
// weight, 9.81 N, at the contacts between them, and the ground carries both, 49.05 N (to 1e-6
// of the weight on every engine).
TEST_P(SimulateOnBackend, JsonListsContactsWithTheGroundAndBetweenBodies) {
  const auto r = run_program({kSimulate, "--robot",
                              std::string(GAITLAB_SOURCE_DIR) + "/tests/data/box_on_box.toml",
                              "--backend", GetParam(), "--seconds", "1", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  double between = 0.0, ground = 0.0;
  for (const nlohmann::json& c : j["body_contacts"]) {
    EXPECT_EQ(c["body_a"], "bottom");
    EXPECT_EQ(c["body_b"], "top");
    EXPECT_NEAR(c["y"].get<double>(), 0.2, 1e-3);
    between += c["normal_force"].get<double>();
  }
  for (const nlohmann::json& c : j["contacts"]) {
    EXPECT_EQ(c["body"], "bottom");
    ground += c["normal_force"].get<double>();
  }
  EXPECT_NEAR(between, 9.81, 1e-5);
  EXPECT_NEAR(ground, 5.0 * 9.81, 5e-5);
  // The engine said nothing about itself (and nothing reached the terminal but the JSON).
  EXPECT_EQ(j["engine_messages"], nlohmann::json({{"count", 0}}));
  EXPECT_EQ(r.err, "");
}

// A blow-up is an error exit naming the body and the time, not a table of numbers: here a
// box dropped 0.2 m against a speed bound of 1 m/s, passed at 0.116 s (v = g t = 1.14 m/s).
TEST_P(SimulateOnBackend, ABlowUpIsAnError) {
  const std::filesystem::path robot =
      std::filesystem::temp_directory_path() / ("gaitlab_blow_up_" + GetParam() + ".toml");
  {
    std::ofstream out(robot);
    out << "[robot]\nname = \"box\"\n[[body]]\nname = \"box\"\nshape = \"box\"\n"
           "size = [0.2, 0.2]\nposition = [0.0, 0.3]\nmass = 1.0\n"
           "[world]\nexplosion_speed = 1.0\n";
  }
  const auto r = run_program(
      {kSimulate, "--robot", robot.string(), "--backend", GetParam(), "--seconds", "1", "--json"});
  std::filesystem::remove(robot);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(r.err.starts_with("simulate: backend " + GetParam() + ": body 'box' moves at 1.1"))
      << r.err;
  EXPECT_TRUE(
      r.err.ends_with(" m/s, beyond explosion_speed (1 m/s) at t = 0.11666666666666682 s: "
                      "the simulation blew up\n"))
      << r.err;
}

// A passive humanoid for 5 s collapses onto the ground, every value finite,
// no body more than 2 cm below the ground, none faster than 0.5 m/s at the end.
TEST_P(SimulateOnBackend, PassiveHumanoidCollapsesOntoTheGround) {
  const auto r = run_program(
      {kSimulate, "--robot", kHumanoid, "--backend", GetParam(), "--seconds", "5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["backend"], GetParam());
  EXPECT_NEAR(j["seconds"].get<double>(), 5.0, 1e-9);
  EXPECT_EQ(j["steps"].get<int>(), 300);
  EXPECT_GE(j["wall_s"].get<double>(), 0.0);
  const RobotDescription robot = load_robot(kHumanoid);
  ASSERT_EQ(j["bodies"].size(), 14u);
  double head_y = 0.0;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const nlohmann::json& b = j["bodies"][i];
    EXPECT_EQ(b["name"], robot.bodies[i].name);
    BodyState s;
    s.x = b["x"];
    s.y = b["y"];
    s.angle = b["angle"];
    s.vx = b["vx"];
    s.vy = b["vy"];
    s.omega = b["omega"];
    for (double v : {s.x, s.y, s.angle, s.vx, s.vy, s.omega}) EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(lowest_point(robot.bodies[i], s).y, -0.02) << robot.bodies[i].name;
    EXPECT_LT(std::hypot(s.vx, s.vy), 0.5) << robot.bodies[i].name;
    if (robot.bodies[i].role == BodyRole::kHead) head_y = s.y;
  }
  // Collapsed: the head of a 1.75 m standing adult ends up near the ground.
  EXPECT_LT(head_y, 0.6);
}

// The sprung humanoid (robots/models/humanoid-shocks.toml) for 5 s, passive: it collapses and
// comes to rest like the plain one, every value finite, no body more than 2 cm below the
// ground or faster than 0.05 m/s at the end, and each shock absorber at rest within its limits
// (a slide that blew up or came apart would not be), at a rate under 1 mm/s.
TEST_P(SimulateOnBackend, PassiveSprungHumanoidComesToRest) {
  const std::string robot_file =
      std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid-shocks.toml";
  const auto r = run_program(
      {kSimulate, "--robot", robot_file, "--backend", GetParam(), "--seconds", "5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["substeps"].get<int>(), 16);  // the robot's own [world]
  const RobotDescription robot = load_robot(robot_file);
  ASSERT_EQ(j["bodies"].size(), robot.bodies.size());
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const nlohmann::json& b = j["bodies"][i];
    const BodyState s{b["x"], b["y"], b["angle"], b["vx"], b["vy"], b["omega"]};
    for (double v : {s.x, s.y, s.angle, s.vx, s.vy, s.omega}) EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(lowest_point(robot.bodies[i], s).y, -0.02) << robot.bodies[i].name;
    EXPECT_LT(std::hypot(s.vx, s.vy), 0.05) << robot.bodies[i].name;
  }
  ASSERT_EQ(j["joints"].size(), robot.joints.size());
  int shocks = 0;
  for (std::size_t k = 0; k < robot.joints.size(); ++k) {
    const JointDesc& d = robot.joints[k];
    const nlohmann::json& q = j["joints"][k];
    EXPECT_EQ(q["name"], d.name);
    EXPECT_EQ(q["type"], d.prismatic() ? "prismatic" : "revolute");
    if (!d.prismatic()) continue;
    ++shocks;
    EXPECT_GE(q["position"].get<double>(), d.lower - 1e-3) << d.name;
    EXPECT_LE(q["position"].get<double>(), d.upper + 1e-3) << d.name;
    EXPECT_LT(std::abs(q["rate"].get<double>()), 1e-3) << d.name;
  }
  EXPECT_EQ(shocks, 2);
}

// On a terrain: the passive humanoid collapses onto the bumpy ground, not into it (no body
// more than 2 cm below the profile), the same ground on every backend.
TEST_P(SimulateOnBackend, PassiveHumanoidCollapsesOntoATerrain) {
  const auto r = run_program({kSimulate, "--robot", kHumanoid, "--backend", GetParam(), "--seconds",
                              "4", "--json", "--terrain-amplitude", "0.05", "--terrain-seed", "3"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["terrain_amplitude"].get<double>(), 0.05);
  EXPECT_EQ(j["terrain_seed"].get<int>(), 3);
  WorldSettings settings;
  TerrainParams p;
  p.seed = 3;
  p.amplitude = 0.05;
  settings.terrain = generate_terrain(p);
  const RobotDescription robot = load_robot(kHumanoid);
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const nlohmann::json& b = j["bodies"][i];
    const BodyState s{b["x"], b["y"], b["angle"]};
    EXPECT_LT(ground_penetration(robot.bodies[i], s, settings), 0.02) << robot.bodies[i].name;
  }
}

TEST(Simulate, NegativeTerrainAmplitudeIsAUsageError) {
  const auto r = run_program({kSimulate, "--robot", kHumanoid, "--backend", "box2d", "--seconds",
                              "1", "--terrain-amplitude", "-0.1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(one_line(r.err).find("--terrain-amplitude"), std::string::npos) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Backends, SimulateOnBackend, ::testing::ValuesIn(backend_names()),
                         [](const auto& p) { return p.param; });

TEST(Simulate, WritesTheTrajectoryOfEveryControlStep) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "gaitlab_simulate_trajectory.csv";
  std::filesystem::remove(out);
  const auto r = run_program({kSimulate, "--robot", kHumanoid, "--backend", "box2d", "--seconds",
                              "0.5", "--trajectory", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(out);
  // apps/TRAJECTORY.md: what the episode was, then the columns.
  std::string info, header;
  std::getline(in, info);
  EXPECT_EQ(info.rfind("# gaitlab trajectory 1 robot=" + kHumanoid + " hash=0x", 0), 0u) << info;
  EXPECT_NE(info.find(" backend=box2d control_dt="), std::string::npos) << info;
  EXPECT_NE(info.find(" anchoring=off"), std::string::npos) << info;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("t,foot_l.x,", 0), 0u);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), 14 * 6 + 2);  // + contacts, anchors
  EXPECT_TRUE(header.ends_with(",contacts,anchors")) << header;
  int rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, 31);  // the initial state and 30 control steps of 1/60 s
  std::filesystem::remove(out);
}

TEST(Simulate, MalformedRobotFileIsOneLineNamingFileAndLine) {
  const std::filesystem::path bad =
      std::filesystem::temp_directory_path() / "gaitlab_bad_robot.toml";
  std::ofstream(bad) << "[robot]\nname = \"x\"\n[[body]]\nname = 3\n";
  const auto r =
      run_program({kSimulate, "--robot", bad.string(), "--backend", "box2d", "--seconds", "1"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(r.out.empty());
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find(bad.string() + ":4:"), std::string::npos) << r.err;
  std::filesystem::remove(bad);
}

// --seconds nan ran 0 steps and printed "steps": -9223372036854775808, 1e300 the same, and 1e12
// never ended: an episode is at most 1e6 s, and finite.
TEST(Simulate, SecondsOutOfRangeAreAUsageError) {
  for (const char* seconds : {"nan", "1e300", "1e12", "inf", "0", "-1"}) {
    const auto r =
        run_program({kSimulate, "--robot", kHumanoid, "--backend", "box2d", "--seconds", seconds});
    EXPECT_EQ(r.exit_code, 2) << seconds;
    EXPECT_EQ(r.err, std::string("simulate: --seconds: expected a number > 0 and at most 1e+06, "
                                 "got ") +
                         seconds + " (see --help)\n");
    EXPECT_EQ(r.out, "");
  }
}

// A robot "file" that is a device or a FIFO is refused at once, not read until memory runs out
// (/dev/zero) or waited on forever (a FIFO nobody writes).
TEST(Simulate, ARobotThatIsNotARegularFileIsRefusedAtOnce) {
  const fs::path fifo = fs::temp_directory_path() / ("gaitlab_fifo_" + std::to_string(::getpid()));
  fs::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  for (const std::string& robot : {std::string("/dev/zero"), fifo.string()}) {
    const auto start = std::chrono::steady_clock::now();
    const auto r =
        run_program({kSimulate, "--robot", robot, "--backend", "box2d", "--seconds", "1"});
    EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(10));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "simulate: " + robot +
                         ":1:1: file: is not a regular file (a device, a FIFO or a socket); "
                         "expected a robot file (.toml)\n");
  }
  fs::remove(fifo);
}

// An episode shorter than one control step ran none (exit 0, 0 steps), or one longer than asked.
TEST(Simulate, AnEpisodeShorterThanAControlStepIsRefused) {
  const fs::path robot =
      fs::temp_directory_path() / ("gaitlab_slow_box_" + std::to_string(::getpid()) + ".toml");
  std::ofstream(robot) << testing::read(std::string(GAITLAB_SOURCE_DIR) + "/tests/data/box.toml")
                       << "\n[world]\ncontrol_dt = 1.0\nsubsteps = 10\n";
  auto r =
      run_program({kSimulate, "--robot", robot.string(), "--backend", "box2d", "--seconds", "0.5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "simulate: an episode of 0.5 s is shorter than one control step (control_dt 1 s)\n");
  // Not a multiple: the nearest whole number of control steps.
  r = run_program(
      {kSimulate, "--robot", robot.string(), "--backend", "box2d", "--seconds", "2.4", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["steps"].get<int>(), 2);
  fs::remove(robot);
}

// An output that cannot be written is a usage error before the episode runs, and leaves the
// place as it was.
TEST(Simulate, AnUnwritableTrajectoryIsRefusedBeforeTheEpisode) {
  const fs::path file = fs::temp_directory_path() / ("gaitlab_plain_" + std::to_string(::getpid()));
  std::ofstream(file) << "x";
  const fs::path inside = file / "t.csv";
  auto r = run_program({kSimulate, "--robot", kHumanoid, "--backend", "box2d", "--seconds", "1",
                        "--trajectory", inside.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "simulate: --trajectory: " + inside.string() + ": folder '" + file.string() +
                       "' is not a folder (see --help)\n");
  const fs::path dir = fs::temp_directory_path();
  r = run_program({kSimulate, "--robot", kHumanoid, "--backend", "box2d", "--seconds", "1",
                   "--trajectory", dir.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err,
            "simulate: --trajectory: " + dir.string() + ": is a folder, not a file (see --help)\n");
  EXPECT_EQ(testing::read(file), "x");
  fs::remove(file);
}

TEST(Simulate, UnknownBackendIsAUsageError) {
  const auto r =
      run_program({kSimulate, "--robot", kHumanoid, "--backend", "havok", "--seconds", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(one_line(r.err).find("--backend"), std::string::npos) << r.err;
}

TEST(Simulate, MissingRequiredFlagIsAUsageError) {
  const auto r = run_program({kSimulate, "--backend", "box2d", "--seconds", "1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--robot is required"), std::string::npos) << r.err;
}

TEST(Simulate, HelpExplainsEveryOption) {
  const auto r = run_program({kSimulate, "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* flag :
       {"--robot", "--backend", "--seconds", "--controller", "--switch", "--anchoring",
        "--trajectory", "--json", "--terrain-amplitude", "--terrain-seed", "--list-backends"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
}

// Scripts take the engine list from here: exactly the registry's names, in its order, and
// nothing else on either stream; no robot, backend or time is needed.
TEST(Simulate, ListBackendsPrintsTheRegistryOnePerLine) {
  const auto r = run_program({kSimulate, "--list-backends"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  std::string expected;
  for (const std::string& name : backend_names()) expected += name + "\n";
  EXPECT_EQ(r.out, expected);
  EXPECT_EQ(r.err, "");
  // The flag lifts only the requirements: a bad flag beside it is still a usage error.
  const auto bad = run_program({kSimulate, "--list-backends", "--seconds", "-1"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_EQ(bad.out, "");
}

TEST(Simulate, SameCommandGivesSameBits) {
  const std::vector<std::string> cmd = {kSimulate, "--robot",   kHumanoid, "--backend",
                                        "box2d",   "--seconds", "2",       "--json"};
  auto a = nlohmann::json::parse(run_program(cmd).out);
  auto b = nlohmann::json::parse(run_program(cmd).out);
  a.erase("wall_s");
  b.erase("wall_s");
  EXPECT_EQ(a, b);
}

std::vector<std::string> trajectory_rows(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> rows;
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with("#") && !line.starts_with("t,")) rows.push_back(line);
  }
  return rows;
}

const std::string kWalkers = std::string(GAITLAB_SOURCE_DIR) + "/robots/controllers/humanoid/";

// --switch hands control over at the control step nearest its time: the trajectory is the
// first walker's up to the switch (1 s: step 60, row 60 the state it acts on) and then another.
TEST_P(SimulateOnBackend, ASwitchHandsOverAtItsControlStep) {
  const fs::path dir = fs::temp_directory_path() / ("gaitlab_switch_" + GetParam());
  fs::create_directories(dir);
  const std::vector<std::string> base = {kSimulate,  "--robot",   kHumanoid, "--backend",
                                         GetParam(), "--seconds", "1.5"};
  std::vector<std::string> alone = base;
  alone.insert(alone.end(), {"--controller", kWalkers + "walker-1.controller.toml", "--trajectory",
                             (dir / "alone.csv").string()});
  ASSERT_EQ(run_program(alone).exit_code, 0);
  std::vector<std::string> switched = base;
  switched.insert(switched.end(),
                  {"--controller", "walk=" + kWalkers + "walker-1.controller.toml", "--controller",
                   "other=" + kWalkers + "walker-4.controller.toml", "--switch", "0:walk,1:other",
                   "--trajectory", (dir / "switched.csv").string()});
  const auto r = run_program(switched);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> a = trajectory_rows(dir / "alone.csv");
  const std::vector<std::string> b = trajectory_rows(dir / "switched.csv");
  ASSERT_EQ(a.size(), 91u);
  ASSERT_EQ(b.size(), 91u);
  for (std::size_t i = 0; i <= 60; ++i) EXPECT_EQ(a[i], b[i]) << "row " << i;
  EXPECT_NE(a[61], b[61]);
  fs::remove_all(dir);
}

TEST(Simulate, SwitchErrorsNameTheEntryAndTheControllers) {
  const std::vector<std::string> base = {kSimulate, "--robot",   kHumanoid, "--backend",
                                         "box2d",   "--seconds", "1"};
  const auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> cmd = base;
    cmd.insert(cmd.end(), extra.begin(), extra.end());
    return run_program(cmd);
  };
  const std::string walk = "walk=" + kWalkers + "walker-1.controller.toml";
  auto r = with({"--controller", walk, "--switch", "0:walk,0.5:jump"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "simulate: --switch: '0.5:jump': no controller is called 'jump' (the "
            "controllers: walk)\n");
  r = with({"--switch", "0:walk"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "simulate: --switch needs --controller NAME=FILE\n");
  r = with({"--controller", "w.controller.toml", "--controller", walk});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "simulate: --controller: 'w.controller.toml': with more than one controller, "
            "each is NAME=FILE\n");
  r = with({"--controller", walk, "--controller", walk});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "simulate: --controller: two controllers are called 'walk'\n");
  r = with({"--controller", "walk=" + kWalkers + "missing.controller.toml"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "simulate: " + kWalkers +
                       "missing.controller.toml:1:1: file: cannot open (No such file or "
                       "directory); expected a controller file (.controller.toml)\n");
  EXPECT_EQ(r.out, "");
}

}  // namespace
}  // namespace gaitlab
