// The evaluate program as a user runs it: one row per engine, anchoring on and off, its errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <tuple>

#include "control/controller_file.h"
#include "evolution/config.h"
#include "evolution/fitness.h"
#include "evolution/score.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::run_program;

const std::string kEvaluate = GAITLAB_EVALUATE;
const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";

class EvaluateProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gaitlab_evaluate_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // All weights zero: every output 0.5, the start pose held at half stiffness.
    const RobotDescription robot = load_robot(kHumanoid);
    Controller controller(robot, ControllerSpec{});
    controller.set_parameters(std::vector<double>(controller.parameter_count(), 0.0));
    save_controller(controller_path(), make_controller_file(controller, robot));
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string controller_path() const { return (dir_ / "still.controller.toml").string(); }

  fs::path dir_;
};

TEST_F(EvaluateProgram, OneRowPerEngineWithAll) {
  const auto r = run_program({kEvaluate, "--robot", kHumanoid, "--backend", "all", "--controller",
                              controller_path(), "--seconds", "3", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json rows = nlohmann::json::parse(r.out);
  ASSERT_EQ(rows.size(), backend_names().size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const nlohmann::json& row = rows[i];
    EXPECT_EQ(row["backend"], backend_names()[i]);
    EXPECT_FALSE(row["anchoring"].get<bool>());
    EXPECT_FALSE(row["failed"].get<bool>());
    EXPECT_NEAR(row["seconds"].get<double>(), 3.0, 1e-9);
    // It stands still: upright all the time, no step, its feet where they were.
    EXPECT_NEAR(row["upright_s"].get<double>(), 3.0, 1e-9) << row;
    EXPECT_NEAR(row["head_high_s"].get<double>(), 3.0, 1e-9) << row;
    EXPECT_EQ(row["foot_changes"], 0) << row;
    EXPECT_EQ(row["steps"], 0) << row;
    EXPECT_LT(std::abs(row["distance_m"].get<double>()), 0.02) << row;
    EXPECT_LT(row["foot_slip_m"].get<double>(), 0.01) << row;
    EXPECT_EQ(row["airborne_s"].get<double>(), 0.0) << row;
    EXPECT_GT(row["energy_j"].get<double>(), 0.0) << row;
  }
}

// A robot without a head or feet (the wheel robot) is scored by its distance: no upright or
// head-high time (null in JSON, "-" in the table), no foot changes.
TEST_F(EvaluateProgram, TheWheelIsScoredByItsDistance) {
  const std::string wheel_robot = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/wheel.toml";
  const RobotDescription robot = load_robot(wheel_robot);
  ControllerSpec spec;
  spec.features = FeatureSet::kBodies;
  spec.hidden = {4};
  Controller controller(robot, spec);
  controller.set_parameters(std::vector<double>(controller.parameter_count(), 0.1));
  const std::string file = (dir_ / "wheel.controller.toml").string();
  save_controller(file, make_controller_file(controller, robot));
  const auto r = run_program({kEvaluate, "--robot", wheel_robot, "--backend", "box2d",
                              "--controller", file, "--seconds", "2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json row = nlohmann::json::parse(r.out)[0];
  EXPECT_TRUE(row["upright_s"].is_null()) << row;
  EXPECT_TRUE(row["head_high_s"].is_null()) << row;
  EXPECT_EQ(row["foot_changes"], 0);
  EXPECT_TRUE(std::isfinite(row["distance_m"].get<double>()));
  const auto table = run_program({kEvaluate, "--robot", wheel_robot, "--backend", "box2d",
                                  "--controller", file, "--seconds", "2"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_NE(table.out.find("box2d   off            -        -"), std::string::npos) << table.out;
}

// An episode that blows up is no score: the rows are printed, failed, and the program fails with
// the first one's error (here a blow-up bound of 10 cm from the origin that the standing robot is
// already past).
TEST_F(EvaluateProgram, ABlowUpIsAnErrorAfterTheRows) {
  const fs::path config = dir_ / "tight.toml";
  {
    std::ofstream out(config);
    out << "[physics]\nexplosion_distance = 0.1\n";
  }
  const auto r =
      run_program({kEvaluate, "--robot", kHumanoid, "--backend", "all", "--controller",
                   controller_path(), "--seconds", "1", "--json", "--config", config.string()});
  EXPECT_EQ(r.exit_code, 1);
  const nlohmann::json rows = nlohmann::json::parse(r.out);
  ASSERT_EQ(rows.size(), backend_names().size());
  for (const nlohmann::json& row : rows) {
    EXPECT_TRUE(row["failed"].get<bool>()) << row;
    EXPECT_NE(row["error"].get<std::string>().find(
                  " m from the origin, beyond explosion_distance (0.1 m) at t = "
                  "0.016666666666666666 s: the simulation blew up"),
              std::string::npos)
        << row;
  }
  const std::string first =
      "evaluate: the episode failed on " + std::to_string(backend_names().size()) + " of " +
      std::to_string(backend_names().size()) + " engines; the first: backend box2d: body '";
  EXPECT_TRUE(r.err.starts_with(first)) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// The program's row is the library's score of the same episode, bit for bit.
TEST_F(EvaluateProgram, RowIsTheScoreOfTheEpisode) {
  const auto r =
      run_program({kEvaluate, "--robot", kHumanoid, "--backend", "bullet", "--controller",
                   controller_path(), "--seconds", "2", "--json", "--anchoring", "on"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json rows = nlohmann::json::parse(r.out);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0]["anchoring"].get<bool>());
  const RobotDescription robot = load_robot(kHumanoid);
  WorldSettings world = world_settings(EvolutionConfig{}, robot);
  world.anchoring.enabled = true;
  Controller controller = make_controller(load_controller(controller_path(), robot), robot);
  Episode episode(robot, make_backend("bullet"), step_terms_config(FitnessConfig{}));
  EpisodeSettings settings;
  settings.seconds = 2.0;
  const EpisodeScore s = score_episode(episode, controller, world, settings);
  EXPECT_EQ(rows[0]["distance_m"].get<double>(), s.distance_m);
  EXPECT_EQ(rows[0]["foot_slip_m"].get<double>(), s.foot_slip_m);
  EXPECT_EQ(rows[0]["energy_j"].get<double>(), s.energy_j);
}

TEST_F(EvaluateProgram, BadInputsAreOneLine) {
  const auto one_line = [](const testing::ProgramResult& r) {
    return std::count(r.err.begin(), r.err.end(), '\n') == 1;
  };
  auto r = run_program({kEvaluate, "--robot", kHumanoid, "--backend", "box2d", "--controller",
                        controller_path(), "--anchoring", "maybe"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(one_line(r)) << r.err;
  EXPECT_NE(r.err.find("--anchoring"), std::string::npos) << r.err;
  r = run_program({kEvaluate, "--robot", std::string(GAITLAB_SOURCE_DIR) + "/tests/data/box.toml",
                   "--backend", "box2d", "--controller", controller_path()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(one_line(r)) << r.err;
  EXPECT_NE(r.err.find("made for robot 'humanoid'"), std::string::npos) << r.err;
  r = run_program({kEvaluate, "--robot", kHumanoid, "--backend", "box2d", "--controller",
                   controller_path(), "--engine-option", "box2d.velocity_iterations=0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("box2d: velocity_iterations: expected an integer from 1 to 1000, got 0"),
            std::string::npos)
      << r.err;
}

// NaN passed CLI11's NonNegativeNumber: --hysteresis nan counted no foot change at all.
TEST_F(EvaluateProgram, NaNFlagsAreUsageErrors) {
  for (const auto& [flag, value, range] :
       {std::tuple{"--hysteresis", "nan", "from 0 to 10"},
        std::tuple{"--stride", "nan", "from -1 to 1"},
        std::tuple{"--seconds", "1e300", "> 0 and at most 1e+06"}}) {
    const auto r = run_program({kEvaluate, "--robot", kHumanoid, "--backend", "box2d",
                                "--controller", controller_path(), flag, value});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, std::string("evaluate: ") + flag + ": expected a number " + range + ", got " +
                         value + " (see --help)\n");
  }
}

// control_dt 1 s on a 0.5 s episode ran one control step of 1 s, and reported a head high
// for longer than the episode; now it is refused.
TEST_F(EvaluateProgram, AnEpisodeShorterThanAControlStepIsRefused) {
  const fs::path config = dir_ / "slow.toml";
  std::ofstream(config) << "[physics]\ncontrol_dt = 1.0\nsubsteps = 10\n";
  const auto r = run_program({kEvaluate, "--robot", kHumanoid, "--backend", "box2d", "--controller",
                              controller_path(), "--config", config.string(), "--seconds", "0.5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err,
            "evaluate: an episode of 0.5 s is shorter than one control step (control_dt 1 s)\n");
}

// A controller file changed after it was saved (a weight, the activation, the mirrored flag)
// is refused by its checksum; with the checksum line removed, the change is accepted.
TEST_F(EvaluateProgram, AHandEditedControllerIsRefusedUnlessItsChecksumIsRemoved) {
  std::string text = testing::read(controller_path());
  const std::size_t weight = text.find(" 0.0,");
  ASSERT_NE(weight, std::string::npos);
  text.replace(weight, 5, " 0.5,");
  const std::size_t line = text.find("checksum = ");
  ASSERT_NE(line, std::string::npos);
  std::ofstream(controller_path(), std::ios::binary) << text;
  auto r = run_program({kEvaluate, "--robot", kHumanoid, "--backend", "box2d", "--controller",
                        controller_path(), "--seconds", "0.5"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "evaluate: " + controller_path() +
                       ":4:12: checksum: the file does not match its checksum: it changed since "
                       "it was saved (to accept a change made on purpose, remove the checksum "
                       "line)\n");
  std::ofstream(controller_path(), std::ios::binary) << testing::without_checksum(text);
  r = run_program({kEvaluate, "--robot", kHumanoid, "--backend", "box2d", "--controller",
                   controller_path(), "--seconds", "0.5"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

}  // namespace
}  // namespace gaitlab
