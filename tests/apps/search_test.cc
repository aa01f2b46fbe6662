// The search program as a user runs it: the wheel's cycle found, its run folder, the imitated
// controller read by simulate, the same folder from the same command, its errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "tests/support/files.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::read;
using testing::run_program;

const std::string kSearch = GAITLAB_SEARCH;
const std::string kSimulate = GAITLAB_SIMULATE;
const std::string kSource = GAITLAB_SOURCE_DIR;
const std::string kWheel = kSource + "/robots/models/wheel.toml";
const std::string kWheelConfig = kSource + "/search/configs/wheel.toml";

class SearchProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::path(::testing::TempDir()) /
            ("gaitlab_search_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }
  fs::path root_;
};

TEST_F(SearchProgram, FindsTheWheelsCycleAndTeachesItToAController) {
  const fs::path out = root_ / "run";
  const auto r = run_program({kSearch, "--robot", kWheel, "--backend", "box2d", "--config",
                              kWheelConfig, "--out", out.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string result = read(out / "result.toml");
  EXPECT_NE(result.find("status = 'found'"), std::string::npos) << result;
  EXPECT_NE(read(out / "cycle.csv").find("index,action,name,advance_m,foot_changes\n"),
            std::string::npos);
  EXPECT_NE(read(out / "config.toml").find("levels = 4"), std::string::npos);
  // The imitated controller is a controller file: simulate runs it, and the wheel rolls on.
  const auto sim =
      run_program({kSimulate, "--robot", kWheel, "--backend", "box2d", "--seconds", "5",
                   "--controller", (out / "imitation.controller.toml").string(), "--json"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const nlohmann::json j = nlohmann::json::parse(sim.out);
  EXPECT_GT(j["bodies"][1]["x"].get<double>(), 1.0);  // the wheel, 1 m on in 5 s at least

  // The same command, the same folder, to the bit (but the wall times).
  const fs::path again = root_ / "again";
  ASSERT_EQ(run_program({kSearch, "--robot", kWheel, "--backend", "box2d", "--config", kWheelConfig,
                         "--out", again.string()})
                .exit_code,
            0);
  EXPECT_EQ(read(out / "imitation.controller.toml"), read(again / "imitation.controller.toml"));
  EXPECT_EQ(read(out / "cycle.csv"), read(again / "cycle.csv"));
}

TEST_F(SearchProgram, ASearchThatRunsOutOfNodesSaysSoAndExits3) {
  const fs::path out = root_ / "run";
  // The folder of an earlier search that found its cycle: nothing of it stays.
  ASSERT_EQ(run_program({kSearch, "--robot", kWheel, "--backend", "box2d", "--config", kWheelConfig,
                         "--out", out.string()})
                .exit_code,
            0);
  ASSERT_TRUE(fs::exists(out / "imitation.controller.toml"));
  const auto r = run_program({kSearch, "--robot", kWheel, "--backend", "box2d", "--config",
                              kWheelConfig, "--out", out.string(), "--nodes", "3"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(read(out / "result.toml").find("status = 'node limit'"), std::string::npos);
  EXPECT_FALSE(fs::exists(out / "imitation.controller.toml"));
  EXPECT_FALSE(fs::exists(out / "cycle.csv"));
}

TEST_F(SearchProgram, ABadConfigIsOneLineNamingFileAndKey) {
  const fs::path config = root_ / "bad.toml";
  std::ofstream(config) << "[actions]\nlevls = 4\n";
  const auto r = run_program({kSearch, "--robot", kWheel, "--backend", "box2d", "--config",
                              config.string(), "--out", (root_ / "run").string()});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_EQ(r.err, "search: " + config.string() +
                       ":2:1: actions: levls: unknown key (did you mean 'levels'?)\n");
  EXPECT_FALSE(fs::exists(root_ / "run"));
  const auto feet = run_program(
      {kSearch, "--robot", kWheel, "--backend", "box2d", "--out", (root_ / "run").string()});
  EXPECT_EQ(feet.exit_code, 1);
  EXPECT_EQ(feet.err,
            "search: goal: foot_changes = 2, but robot 'wheel' has no left_foot and right_foot "
            "bodies (set foot_changes = 0)\n");
}

}  // namespace
}  // namespace gaitlab
