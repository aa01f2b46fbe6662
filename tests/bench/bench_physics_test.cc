// bench-physics as a user runs it: its JSON contract, its table, its CSV, its errors. Every run
// is short (--seconds), so each test takes well under a few seconds.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/controller.h"
#include "control/controller_file.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

using testing::run_program;

const std::string kBench = GAITLAB_BENCH_PHYSICS;

const char* const kContractKeys[] = {"backend", "scenario", "anchoring",   "timestep",
                                     "steps",   "wall_s",   "steps_per_s", "metrics"};
const char* const kMetricKeys[] = {
    "foot_bounce_mps", "contact_events_per_s", "foot_slip_m", "max_penetration_m",
    "out_of_plane_m",  "joint_separation_m",   "energy_drift"};

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("gaitlab_bench_" + std::to_string(::getpid()) + "_" + name);
}

TEST(BenchPhysics, JsonCarriesEveryContractKeyWithNullWhereNotApplicable) {
  const auto r = run_program({kBench, "--backend", "box2d", "--scenario", "slide", "--anchoring",
                              "off", "--seconds", "0.5", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 1u);
  const nlohmann::json& row = j[0];
  for (const char* key : kContractKeys) EXPECT_TRUE(row.contains(key)) << key;
  EXPECT_EQ(row["backend"], "box2d");
  EXPECT_EQ(row["scenario"], "slide");
  EXPECT_EQ(row["anchoring"], false);
  EXPECT_TRUE(row["skipped"].is_null());
  EXPECT_NEAR(row["timestep"].get<double>(), 1.0 / 480.0, 1e-12);
  EXPECT_EQ(row["steps"].get<int>(), 30 * 8);
  EXPECT_GT(row["steps_per_s"].get<double>(), 0.0);
  const nlohmann::json& m = row["metrics"];
  for (const char* key : kMetricKeys) EXPECT_TRUE(m.contains(key)) << key;
  // A box has no feet and is not a passive conservative scene: those metrics are null.
  EXPECT_TRUE(m["foot_bounce_mps"].is_null());
  EXPECT_TRUE(m["contact_events_per_s"].is_null());
  EXPECT_TRUE(m["foot_slip_m"].is_null());
  EXPECT_TRUE(m["energy_drift"].is_null());
  EXPECT_TRUE(m["max_penetration_m"].is_number());
  EXPECT_TRUE(m["distance_m"].is_number());
  EXPECT_TRUE(m["analytic_m"].is_number());
}

// One row per backend and anchoring; a row asking for anchoring on a backend without it is
// skipped with a reason and has no foot metrics.
TEST(BenchPhysics, AnchoringBothGivesOneRowEach) {
  const auto r = run_program({kBench, "--backend", "all", "--scenario", "stand", "--anchoring",
                              "both", "--seconds", "0.2", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2 * backend_names().size());
  for (const nlohmann::json& row : j) {
    for (const char* key : kContractKeys) EXPECT_TRUE(row.contains(key)) << key;
    for (const char* key : kMetricKeys) EXPECT_TRUE(row["metrics"].contains(key)) << key;
    const bool can = make_backend(row["backend"].get<std::string>())->capabilities().foot_anchoring;
    const bool skipped = row["anchoring"].get<bool>() && !can;
    EXPECT_EQ(row["skipped"].is_string(), skipped) << row;
    EXPECT_EQ(row["metrics"]["foot_slip_m"].is_number(), !skipped) << row;
    EXPECT_TRUE(row["metrics"]["energy_drift"].is_null()) << row;  // springs drive it
  }
}

TEST(BenchPhysics, ThroughputReportsRawStepsAndOverhead) {
  const auto r = run_program({kBench, "--backend", "ode", "--scenario", "throughput", "--anchoring",
                              "off", "--seconds", "0.5", "--repeats", "1", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json row = nlohmann::json::parse(r.out).at(0);
  EXPECT_GT(row["raw_steps_per_s"].get<double>(), 0.0);
  EXPECT_GT(row["metrics"]["raw_steps_per_s"].get<double>(), 0.0);
  EXPECT_NEAR(row["metrics"]["overhead"].get<double>(),
              row["raw_steps_per_s"].get<double>() / row["steps_per_s"].get<double>(), 1e-9);
}

TEST(BenchPhysics, OneBackendPrintsTheTableForItAlone) {
  const auto r = run_program({kBench, "--backend", "ode", "--scenario", "pendulum", "--anchoring",
                              "off", "--seconds", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("backend"), std::string::npos);  // the header
  EXPECT_NE(r.out.find("ode      pendulum"), std::string::npos) << r.out;
  for (const std::string& other : backend_names()) {
    if (other != "ode") {
      EXPECT_EQ(r.out.find(other), std::string::npos) << other << "\n" << r.out;
    }
  }
}

// --substeps runs every scenario at each count: one row per count, its physics step the control
// step over it, and more substeps lose less of the pendulum's energy on Box2D (its joint's loss
// shrinks with the step).
TEST(BenchPhysics, SubstepsRunEachCount) {
  const auto r = run_program({kBench, "--backend", "box2d", "--scenario", "pendulum", "--anchoring",
                              "off", "--seconds", "4", "--substeps", "4", "16", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json rows = nlohmann::json::parse(r.out);
  ASSERT_EQ(rows.size(), 2u) << r.out;
  EXPECT_EQ(rows[0]["substeps"], 4);
  EXPECT_EQ(rows[1]["substeps"], 16);
  EXPECT_NEAR(rows[0]["timestep"].get<double>(), 1.0 / 240.0, 1e-9);
  EXPECT_NEAR(rows[1]["timestep"].get<double>(), 1.0 / 960.0, 1e-9);
  EXPECT_LT(std::abs(rows[1]["metrics"]["energy_drift"].get<double>()),
            std::abs(rows[0]["metrics"]["energy_drift"].get<double>()));
}

TEST(BenchPhysics, BadFlagIsOneLineOnStderrAndNonZeroExit) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{kBench, "--backend", "box2d", "--no-such-flag"},
        std::vector<std::string>{kBench, "--backend", "havok"},
        std::vector<std::string>{kBench, "--backend", "box2d", "--scenario", "hop"},
        std::vector<std::string>{kBench, "--backend", "box2d", "--anchoring", "maybe"},
        std::vector<std::string>{kBench, "--backend", "box2d", "--repeats", "0"}}) {
    const auto r = run_program(args);
    EXPECT_NE(r.exit_code, 0) << args.back();
    EXPECT_TRUE(r.out.empty()) << r.out;
    ASSERT_FALSE(r.err.empty()) << args.back();
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // exactly one line
    EXPECT_EQ(r.err.rfind("bench-physics: ", 0), 0u) << r.err;
  }
}

// An output that cannot be written is refused before the benchmark runs (it used to fail after
// the whole run): one line, and nothing on stdout (no table, no progress on stderr). Every
// scenario on every backend with both anchorings would take minutes; the refusal takes less
// than a second.
TEST(BenchPhysics, AnUnwritableOutputIsRefusedBeforeTheRun) {
  const auto file = temp_path("plain");
  std::ofstream(file) << "x";
  const std::string inside = (file / "runs.csv").string();
  for (const char* flag : {"--csv", "--markdown", "--report"}) {
    const auto r = run_program({kBench, "--backend", "all", flag, inside});
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "bench-physics: " + std::string(flag) + ": " + inside + ": folder '" +
                         file.string() + "' is not a folder (see --help)\n");
  }
  const auto r = run_program({kBench, "--backend", "all", "--plots", inside});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "bench-physics: --plots: " + inside + ": '" + file.string() +
                       "' is not a folder (see --help)\n");
  std::filesystem::remove(file);
}

// The same for a read-only folder. Root writes into one regardless (so the write would work,
// and the check rightly lets it through): the case is skipped there, and the test above, with
// a path under a regular file, covers the refusal for every user.
TEST(BenchPhysics, AReadOnlyFolderIsRefusedBeforeTheRun) {
  if (::geteuid() == 0) GTEST_SKIP() << "running as root, which may write into a read-only folder";
  const auto dir = temp_path("read-only");
  std::filesystem::create_directories(dir);
  std::filesystem::permissions(
      dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
  const std::string csv = (dir / "runs.csv").string();
  const auto r = run_program({kBench, "--backend", "all", "--csv", csv});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "bench-physics: --csv: " + csv + ": cannot create a temporary file in '" +
                       dir.string() + "': Permission denied (see --help)\n");
  std::filesystem::permissions(dir, std::filesystem::perms::owner_all);
  std::filesystem::remove_all(dir);
}

TEST(BenchPhysics, CsvHasOneRowPerRun) {
  const auto csv = temp_path("runs.csv");
  std::filesystem::remove(csv);
  const auto r = run_program({kBench, "--backend", "all", "--scenario", "slide", "--anchoring",
                              "both", "--seconds", "0.2", "--csv", csv.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("backend,scenario,anchoring,skipped,timestep,", 0), 0u) << header;
  EXPECT_NE(header.find(",foot_slip_m,"), std::string::npos);
  int rows = 0;
  for (std::string line; std::getline(in, line);) {
    ++rows;
    EXPECT_NE(line.find(",slide,"), std::string::npos) << line;
  }
  EXPECT_EQ(rows, static_cast<int>(2 * backend_names().size()));
  std::filesystem::remove(csv);
  for (const auto& entry : std::filesystem::directory_iterator(csv.parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(csv.filename().string() + "."),
              std::string::npos)
        << "temporary left behind: " << entry.path();
  }
}

TEST(BenchPhysics, PlotsAreSvgFilesDrawnByGnuplot) {
  const auto dir = temp_path("plots");
  std::filesystem::remove_all(dir);
  // gnuplot is one of the packages scripts/setup installs: without it this fails.
  const auto r = run_program({kBench, "--backend", "box2d", "--scenario", "pendulum", "--anchoring",
                              "off", "--seconds", "0.5", "--plots", dir.string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream svg(dir / "pendulum_angle.svg");
  ASSERT_TRUE(svg.good());
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "plots.gp"));
  EXPECT_TRUE(std::filesystem::exists(dir / "data" / "pendulum_box2d_off.dat"));
  std::filesystem::remove_all(dir);
}

// The transfer study: one controller file replayed on every backend, scenario gait only, with
// a transfer table (distance, time upright, falls).
TEST(BenchPhysics, ControllerIsReplayedOnEveryBackend) {
  const RobotDescription robot =
      load_robot(std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml");
  Controller c(robot, ControllerSpec{});
  std::vector<double> w(static_cast<std::size_t>(c.parameter_count()));
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.01 * std::sin(0.7 * static_cast<double>(i));
  c.set_parameters(w);
  const auto file = temp_path("controller.toml");
  save_controller(file, make_controller_file(c, robot));
  const auto r = run_program({kBench, "--backend", "all", "--controller", file.string(),
                              "--anchoring", "off", "--seconds", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("Transfer: " + file.string()), std::string::npos) << r.out;
  for (const std::string& b : backend_names()) {
    const std::string row = b + std::string(9 - b.size(), ' ') + "gait";  // the table's columns
    EXPECT_NE(r.out.find(row), std::string::npos) << b << "\n" << r.out;
  }
  EXPECT_EQ(r.out.find("stand"), std::string::npos);  // gait alone
  EXPECT_NE(r.out.find("controller: "), std::string::npos);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace gaitlab
