// The robustness program: its table and JSON over backends, amplitudes and terrains, the plot,
// reproducibility, and its errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <tuple>

#include "control/controller.h"
#include "control/controller_file.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::run_program;

const std::string kRobustness = GAITLAB_ROBUSTNESS;
const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";

class RobustnessProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gaitlab_robustness_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const RobotDescription robot = load_robot(kHumanoid);
    ControllerSpec spec;
    spec.hidden = {4};
    spec.features = FeatureSet::kSeed26Terrain;
    Controller c(robot, spec);
    std::vector<double> w(static_cast<std::size_t>(c.parameter_count()), 0.0);
    c.set_parameters(w);  // outputs 0.5: rest angle 0, half stiffness: stands a while
    save_controller(dir_ / "zero.controller.toml", make_controller_file(c, robot));
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

TEST_F(RobustnessProgram, JsonRowPerBackendControllerAndAmplitude) {
  const std::vector<std::string> cmd = {kRobustness,
                                        "--robot",
                                        kHumanoid,
                                        "--backend",
                                        "all",
                                        "--controller",
                                        (dir_ / "zero.controller.toml").string(),
                                        "--amplitudes",
                                        "0,0.03",
                                        "--terrains",
                                        "2",
                                        "--seconds",
                                        "1",
                                        "--torque-noise",
                                        "0.5",
                                        "--json"};
  const auto r = run_program(cmd);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2 * backend_names().size());
  for (const nlohmann::json& row : j) {
    EXPECT_EQ(row["terrains"], 2);
    EXPECT_TRUE(std::isfinite(row["mean_distance_m"].get<double>()));
    EXPECT_LE(row["falls"].get<int>(), 2);
    EXPECT_EQ(row["failed"], 0);
  }
  EXPECT_EQ(run_program(cmd).out, r.out) << "the same command must give the same numbers";
}

TEST_F(RobustnessProgram, TableAndPlot) {
  const fs::path svg = dir_ / "robustness.svg";
  const auto r = run_program({kRobustness, "--robot", kHumanoid, "--backend", "box2d",
                              "--controller", (dir_ / "zero.controller.toml").string(),
                              "--terrains", "1", "--seconds", "0.5", "--plot", svg.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("mean dist"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0.050"), std::string::npos) << r.out;  // the default amplitudes
  ASSERT_TRUE(fs::exists(svg));
  EXPECT_GT(fs::file_size(svg), 1000u);
}

// NaN passed CLI11's NonNegativeNumber (every comparison with NaN is false): now refused, as
// is a noise beyond its maximum.
TEST_F(RobustnessProgram, NaNNoiseIsAUsageError) {
  const std::string controller = (dir_ / "zero.controller.toml").string();
  for (const auto& [flag, value, range] :
       {std::tuple{"--feature-noise", "nan", "from 0 to 100"},
        std::tuple{"--torque-noise", "nan", "from 0 to 10000"},
        std::tuple{"--feature-noise", "1e9", "from 0 to 100"},
        std::tuple{"--amplitudes", "nan", "from 0 to 10"},
        std::tuple{"--seconds", "nan", "> 0 and at most 1e+06"}}) {
    const auto r = run_program({kRobustness, "--robot", kHumanoid, "--backend", "box2d",
                                "--controller", controller, flag, value});
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, std::string("robustness: ") + flag + ": expected a number " + range +
                         ", got " + value + " (see --help)\n");
  }
}

TEST_F(RobustnessProgram, BadAmplitudeIsOneLine) {
  const auto r =
      run_program({kRobustness, "--robot", kHumanoid, "--backend", "box2d", "--controller",
                   (dir_ / "zero.controller.toml").string(), "--amplitudes", "-1"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
}  // namespace gaitlab
