// The learn program as a user runs it: its run folder, its policy file read by simulate,
// thread-count independence, SIGKILL + --resume ending byte-identical, its errors.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "learning/checkpoint.h"
#include "tests/support/files.h"
#include "tests/support/subprocess.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using testing::log_without_wall;
using testing::read;
using testing::run_program;

const std::string kLearn = GAITLAB_LEARN;
const std::string kSimulate = GAITLAB_SIMULATE;
const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";
const std::string kWheel = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/wheel.toml";

// A small learner on 1 s episodes that go on after a fall: about 10 ms an episode.
constexpr const char* kTinyConfig = R"(episodes = 12
batch = 3
[qnet]
hidden = [8]
replay_start = 20
batch_size = 4
target_period = 25
ascent_restarts = 2
ascent_steps = 3
[reward]
end_on_fall = false
[episode]
seconds = 1
)";

// The tree learners on the wheel robot's 1 s episodes: the paper's model tree (a few ms an
// episode) and fitted Q-iteration refitting every 6 episodes from its last 1000 transitions.
constexpr const char* kTinyModelTreeConfig = R"(episodes = 12
batch = 3
[qtree]
features = "bodies"
action_samples = 8
max_leaves = 8
leaf_capacity = 64
min_split_samples = 16
split_error = 0.01
refit_every = 50
[episode]
seconds = 1
)";
constexpr const char* kTinyFittedQConfig = R"(episodes = 12
batch = 3
[qtree]
learner = "fitted-q"
features = "bodies"
action_samples = 8
capacity = 1000
fit_every = 6
iterations = 2
trees = 5
max_depth = 3
[episode]
seconds = 1
)";

int rows(const fs::path& log) {
  const std::string text = read(log);
  return static_cast<int>(std::count(text.begin(), text.end(), '\n')) - 1;  // the header
}

class LearnProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::path(::testing::TempDir()) /
            ("gaitlab_learn_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    config_ = root_ / "tiny.toml";
    std::ofstream(config_) << kTinyConfig;
  }
  // The tests below on a tree learner: the wheel, --method qtree, `config`.
  void use_qtree(const char* config) {
    robot_ = kWheel;
    method_ = "qtree";
    std::ofstream(config_) << config;
  }
  void TearDown() override { fs::remove_all(root_); }

  std::vector<std::string> args(const fs::path& out, std::vector<std::string> more = {}) const {
    std::vector<std::string> a = {kLearn,  "--robot",  robot_,      "--backend",
                                  "box2d", "--method", method_,     "--config",
                                  config_, "--out",    out.string()};
    a.insert(a.end(), more.begin(), more.end());
    return a;
  }

  // Every file of two run folders the same, but log.csv's wall_s column, the checkpoint's wall
  // time and config.toml's threads line (the count asked for, which changes nothing).
  static void expect_same_run(const fs::path& a, const fs::path& b) {
    EXPECT_EQ(read(a / "robot.toml"), read(b / "robot.toml"));
    EXPECT_EQ(read(a / "policy.controller.toml"), read(b / "policy.controller.toml"));
    EXPECT_EQ(log_without_wall(a / "log.csv"), log_without_wall(b / "log.csv"));
    const auto without_threads = [](const fs::path& p) {
      return std::regex_replace(read(p), std::regex("\nthreads = [0-9]+\n"), "\n");
    };
    EXPECT_EQ(without_threads(a / "config.toml"), without_threads(b / "config.toml"));
    LearnCheckpoint ca = read_learn_checkpoint(a / "checkpoint.bin");
    LearnCheckpoint cb = read_learn_checkpoint(b / "checkpoint.bin");
    ca.wall_s = cb.wall_s = 0.0;
    EXPECT_EQ(encode_learn_checkpoint(ca), encode_learn_checkpoint(cb));  // the learner's state
    EXPECT_GT(ca.learner.size(), 1000u);
  }

  void expect_tree_run(const std::string& learner);
  void expect_threads_change_nothing();
  void expect_kill_and_resume();

  fs::path root_, config_;
  std::string robot_ = kHumanoid, method_ = "qnet";
};

TEST_F(LearnProgram, WritesItsRunFolderAndAPolicySimulateRuns) {
  const fs::path out = root_ / "run";
  const auto r = run_program(args(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // One progress line per batch (not a terminal: plain lines).
  EXPECT_NE(r.out.find("episode 3/12 | return "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("episode 12/12 | return "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" | greedy "), std::string::npos) << r.out;
  for (const char* file :
       {"config.toml", "robot.toml", "log.csv", "policy.controller.toml", "checkpoint.bin"}) {
    EXPECT_TRUE(fs::exists(out / file)) << file;
  }
  EXPECT_EQ(read(out / "robot.toml"), read(kHumanoid));
  const std::string log = read(out / "log.csv");
  EXPECT_EQ(log.substr(0, log.find('\n')),
            "batch,episodes,return,distance,distance_max,upright_s,td_error,updates,failed,"
            "greedy_distance,greedy_upright_s,wall_s");
  EXPECT_EQ(rows(out / "log.csv"), 4);
  EXPECT_NE(log.find("\n3,12,"), std::string::npos) << log;
  const std::string config = read(out / "config.toml");
  EXPECT_NE(config.find("\nhidden = [8]\n"), std::string::npos);
  EXPECT_NE(config.find("\nstiffness = 0.5\n"), std::string::npos);
  EXPECT_NE(config.find("\nsubsteps = "), std::string::npos);  // resolved: every value

  const auto sim =
      run_program({kSimulate, "--robot", kHumanoid, "--backend", "box2d", "--seconds", "1",
                   "--controller", (out / "policy.controller.toml").string(), "--json"});
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  EXPECT_EQ(nlohmann::json::parse(sim.out)["steps"], 60);
}

// The seed paper's wheel robot has no head or feet: it learns on the `bodies` features.
TEST_F(LearnProgram, TheWheelRobotLearnsOnTheBodiesFeatures) {
  std::ofstream(config_) << "episodes = 2\nbatch = 1\n[qnet]\nfeatures = \"bodies\"\n"
                            "hidden = [8]\nreplay_start = 20\n[episode]\nseconds = 1\n";
  const std::string wheel = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/wheel.toml";
  std::vector<std::string> a = args(root_ / "wheel");
  a[2] = wheel;
  const auto r = run_program(a);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(rows(root_ / "wheel" / "log.csv"), 2);
  // 3 axle features (sin, cos, rate), the centre of mass, 4 per body; one action.
  EXPECT_NE(read(root_ / "wheel" / "policy.controller.toml").find("layers = [15, 8, 1]"),
            std::string::npos);
  const auto sim =
      run_program({kSimulate, "--robot", wheel, "--backend", "ode", "--seconds", "1",
                   "--controller", (root_ / "wheel" / "policy.controller.toml").string()});
  EXPECT_EQ(sim.exit_code, 0) << sim.err;
}

TEST_F(LearnProgram, ThreadCountsGiveIdenticalRunFolders) {
  expect_threads_change_nothing();
}

TEST_F(LearnProgram, KilledAndResumedEndsIdenticalToUninterrupted) {
  expect_kill_and_resume();
}

// The regression-tree learners (--method qtree) keep the same run folder, policy file and
// resume habits, each learner.
TEST_F(LearnProgram, TheModelTreeWritesItsRunFolderAndAPolicySimulateRuns) {
  use_qtree(kTinyModelTreeConfig);
  expect_tree_run("model-tree");
}

TEST_F(LearnProgram, FittedQWritesItsRunFolderAndAPolicySimulateRuns) {
  use_qtree(kTinyFittedQConfig);
  expect_tree_run("fitted-q");
}

TEST_F(LearnProgram, TheModelTreeIsTheSameAtAnyThreadCountAndAfterAKill) {
  use_qtree(kTinyModelTreeConfig);
  expect_threads_change_nothing();
  expect_kill_and_resume();
}

TEST_F(LearnProgram, FittedQIsTheSameAtAnyThreadCountAndAfterAKill) {
  use_qtree(kTinyFittedQConfig);
  expect_threads_change_nothing();
  expect_kill_and_resume();
}

void LearnProgram::expect_tree_run(const std::string& learner) {
  const fs::path out = root_ / "run";
  const auto r = run_program(args(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("episode 12/12 | return "), std::string::npos) << r.out;
  EXPECT_EQ(rows(out / "log.csv"), 4);
  const std::string config = read(out / "config.toml");
  EXPECT_NE(config.find("\nmethod = \"qtree\"\n"), std::string::npos) << config;
  EXPECT_NE(config.find("\nlearner = \"" + learner + "\"\n"), std::string::npos) << config;
  EXPECT_EQ(config.find("[qnet]"), std::string::npos);
  const std::string policy = read(out / "policy.controller.toml");
  EXPECT_NE(policy.find("\nkind = \"qtree\"\n"), std::string::npos);
  EXPECT_NE(policy.find("\ninputs = 15\n"), std::string::npos);  // 14 features + 1 action
  // fitted-q fitted twice (after episodes 6 and 12); every control step updates the model tree
  // (the wheel never falls: 12 episodes of 60 steps).
  const std::string log = read(out / "log.csv");
  const std::string last = log.substr(log.rfind('\n', log.size() - 2) + 1);
  std::vector<std::string> fields;
  std::stringstream cells(last);
  for (std::string cell; std::getline(cells, cell, ',');) fields.push_back(cell);
  ASSERT_EQ(fields.size(), 12u) << last;
  EXPECT_EQ(fields[1], "12");
  EXPECT_EQ(fields[7], learner == "fitted-q" ? "2" : "720") << last;
  for (const char* backend : {"box2d", "ode"}) {
    const auto sim =
        run_program({kSimulate, "--robot", kWheel, "--backend", backend, "--seconds", "1",
                     "--controller", (out / "policy.controller.toml").string(), "--json"});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    EXPECT_EQ(nlohmann::json::parse(sim.out)["steps"], 60);
  }
}

void LearnProgram::expect_threads_change_nothing() {
  ASSERT_EQ(run_program(args(root_ / "one", {"--threads", "1"})).exit_code, 0);
  ASSERT_EQ(run_program(args(root_ / "two", {"--threads", "2"})).exit_code, 0);
  expect_same_run(root_ / "one", root_ / "two");
}

void LearnProgram::expect_kill_and_resume() {
  const std::vector<std::string> more = {"--episodes", "150"};
  ASSERT_EQ(run_program(args(root_ / "whole", more)).exit_code, 0);

  const fs::path out = root_ / "killed";
  testing::StartedProgram run(args(out, more), root_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (rows(out / "log.csv") < 5 && !run.has_ended() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(run.pid(), SIGKILL);
  ASSERT_EQ(run.finish().exit_code, 128 + SIGKILL) << "the run ended before it could be killed";
  EXPECT_LT(rows(out / "log.csv"), 50);

  // Starting it again without --resume is refused; with it, the run completes.
  const auto refused = run_program(args(out, more));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("already holds a run (checkpoint.bin); add --resume"),
            std::string::npos)
      << refused.err;
  const auto resumed = run_program({kLearn, "--resume", out.string(), "--episodes", "150"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  expect_same_run(root_ / "whole", out);
  EXPECT_EQ(rows(out / "log.csv"), 50);
}

// Ctrl-C ends the episode going on within a control step (control/episode.h) and drops its
// batch: one line naming what the folder keeps, exit 130, and the folder resumes to the end an
// uninterrupted run reaches.
TEST_F(LearnProgram, CtrlCDropsTheBatchAndTheRunResumes) {
  const std::vector<std::string> more = {"--episodes", "150"};
  const fs::path out = root_ / "interrupted";
  testing::StartedProgram run(args(out, more), root_);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (rows(out / "log.csv") < 5 && !run.has_ended() &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(run.pid(), SIGINT);
  const testing::ProgramResult r = run.finish();
  ASSERT_EQ(r.exit_code, 130) << r.out << r.err;
  const int batches = rows(out / "log.csv");
  EXPECT_LT(batches, 50);
  EXPECT_NE(r.out.find("learn: interrupted by SIGINT: batch " + std::to_string(batches) +
                       " dropped; " + out.string() + " keeps " + std::to_string(3 * batches) +
                       " episodes (learn --resume continues)\n"),
            std::string::npos)
      << r.out;
  const auto resumed = run_program({kLearn, "--resume", out.string(), "--episodes", "150"});
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  ASSERT_EQ(run_program(args(root_ / "whole", more)).exit_code, 0);
  expect_same_run(root_ / "whole", out);
}

TEST_F(LearnProgram, AResumeOfAnotherRunsConfigOrBackendIsRefused) {
  const fs::path out = root_ / "run";
  ASSERT_EQ(run_program(args(out)).exit_code, 0);
  const auto backend =
      run_program({kLearn, "--resume", out.string(), "--backend", "ode", "--episodes", "15"});
  EXPECT_EQ(backend.exit_code, 1);
  EXPECT_EQ(backend.err, "learn: cannot resume " + out.string() +
                             ": it was made with backend 'box2d', not 'ode'; leave --backend out "
                             "to use the run's\n");
  const auto method = run_program({kLearn, "--resume", out.string(), "--method", "qtree"});
  EXPECT_EQ(method.exit_code, 1);
  EXPECT_NE(method.err.find("the config differs from the run's"), std::string::npos) << method.err;
  const auto seed = run_program({kLearn, "--resume", out.string(), "--seed", "9"});
  EXPECT_EQ(seed.exit_code, 1);
  EXPECT_NE(seed.err.find("it was made with seed 1, not 9"), std::string::npos) << seed.err;
}

TEST_F(LearnProgram, UsageErrorsAreOneLineAndExitTwo) {
  auto r = run_program(
      {kLearn, "--robot", kHumanoid, "--backend", "box2d", "--out", (root_ / "x").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--method is required"), std::string::npos) << r.err;
  r = run_program(args(root_ / "x", {"--episodes", "nan"}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST_F(LearnProgram, BadConfigsAreOneLineErrorsNamingFileAndKey) {
  const auto expect_refused = [&](const std::string& config, const std::string& start) {
    std::ofstream(config_) << config;
    const auto r = run_program(args(root_ / "x"));
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err.rfind("learn: " + config_.string() + start, 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(root_ / "x"));  // nothing written
  };
  expect_refused("[qnet]\ngamma = 2\n", ":2:9: qnet: gamma: ");
  method_ = "qtree";
  expect_refused("[qtree]\nmax_leaves = 0\n", ":2:14: qtree: max_leaves: ");
  expect_refused("[qtree]\nlearner = \"fitted-q\"\nsplit_error = 0.1\n",
                 ":3:15: qtree: split_error: only with learner = \"model-tree\"");
  expect_refused("[qtree]\nlearner = \"forest\"\n", ":2:11: qtree: learner: ");
}

}  // namespace
}  // namespace gaitlab
