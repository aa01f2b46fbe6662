// Episodes on the real humanoid, parallel evaluation, and the `evolve` program end to end:
// thread-count independence, SIGKILL + --resume ending byte-identical, SIGINT and in-process
// stop requests, resuming from the run folder alone, errors.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stop_token>
#include <thread>
#include <tuple>

#include "control/controller_file.h"
#include "evolution/checkpoint.h"
#include "evolution/evaluator.h"
#include "evolution/run.h"
#include "evolution/simple_evolution.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "tests/support/files.h"
#include "tests/support/tiny_evolution.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";
const std::string kWheel = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/wheel.toml";

constexpr const char* kTinyConfig = ::gaitlab::testing::kTinyEvolutionConfig;

fs::path fresh_dir(std::string name) {
  std::replace(name.begin(), name.end(), '/', '_');  // parametrised test names hold a '/'
  const fs::path d =
      fs::temp_directory_path() / ("gaitlab_evolve_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

using ::gaitlab::testing::log_without_wall;
using ::gaitlab::testing::read;

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

int rows(const fs::path& log) {
  const std::string t = read(log);
  return static_cast<int>(std::count(t.begin(), t.end(), '\n')) - 1;
}

struct Result {
  int code = -1;  // exit code, or 128 + signal
  std::string out, err;
};

// Starts evolve with stdout/stderr into files in `io`; returns the pid.
pid_t start(const std::vector<std::string>& args, const fs::path& io) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int out = ::open((io / "stdout").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open((io / "stderr").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out, STDOUT_FILENO);
    dup2(err, STDERR_FILENO);
    std::vector<char*> argv;
    static std::string exe = GAITLAB_EVOLVE;
    argv.push_back(exe.data());
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

Result finish(pid_t pid, const fs::path& io) {
  int status = 0;
  waitpid(pid, &status, 0);
  Result r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = read(io / "stdout");
  r.err = read(io / "stderr");
  return r;
}

// Whether the process has ended (not reaped: finish() does that).
bool has_ended(pid_t pid) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == pid;
}

// Waits until `done()`. False if the process ended first, or after 2 min.
bool wait_until(pid_t pid, const std::function<bool()>& done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    if (has_ended(pid)) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return false;
}

// Waits for the process to end by itself, for 2 min at most; then kills it. False if it had to.
bool ends_by_itself(pid_t pid) {
  wait_until(pid, [] { return false; });
  if (has_ended(pid)) return true;
  ::kill(pid, SIGKILL);
  return false;
}

// Waits until `log` has at least `n` rows.
bool wait_for_rows(pid_t pid, const fs::path& log, int n) {
  return wait_until(pid, [&] { return fs::exists(log) && rows(log) >= n; });
}

// Whether the process has a handler for `sig` (its SigCgt mask in /proc/PID/status).
bool catches(pid_t pid, int sig) {
  std::ifstream status("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("SigCgt:", 0) == 0) {
      return (std::stoull(line.substr(7), nullptr, 16) >> (sig - 1) & 1u) != 0;
    }
  }
  return false;
}

Result evolve(const std::vector<std::string>& args, const fs::path& io) {
  return finish(start(args, io), io);
}

class EvolveProgram : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    config_ = root_ / "tiny.toml";
    write(config_, kTinyConfig);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(root_);
  }
  std::vector<std::string> args(const fs::path& out, std::vector<std::string> extra = {}) {
    std::vector<std::string> a = {"--robot",  kHumanoid,        "--backend", "box2d",
                                  "--config", config_.string(), "--out",     out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    // The plots, GIF and report.html cost seconds and are tested in tests/report.
    a.push_back("--no-report");
    return a;
  }
  // The files that must be identical between equivalent runs (mean.controller.toml: the ES
  // optimizers only).
  void expect_same_run(const fs::path& a, const fs::path& b) {
    EXPECT_EQ(read(a / "best.controller.toml"), read(b / "best.controller.toml"));
    EXPECT_EQ(read(a / "median.controller.toml"), read(b / "median.controller.toml"));
    EXPECT_EQ(fs::exists(a / "mean.controller.toml"), fs::exists(b / "mean.controller.toml"));
    EXPECT_EQ(read(a / "mean.controller.toml"), read(b / "mean.controller.toml"));
    EXPECT_EQ(read(a / "report.csv"), read(b / "report.csv"));
    EXPECT_EQ(log_without_wall(a / "log.csv"), log_without_wall(b / "log.csv"));
    EXPECT_FALSE(read(a / "best.controller.toml").empty());
  }
  fs::path root_, config_;
};

TEST(Episode, HumanoidStandAndWalkFitness) {
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig config;
  config.episode.seconds = 2.0;
  config.network.hidden = {8};
  resolve_physics(config, robot);
  EpisodeRunner runner(robot, "box2d", config);
  SimpleEvolution evo(SimpleEvolutionParams{}, runner.parameter_count(), 1);
  const EpisodeResult stand = runner.run(evo.ask()[0], Stage::kStand, 1);
  EXPECT_FALSE(stand.failed) << stand.error;
  EXPECT_GE(stand.fitness, 0.0);
  EXPECT_LE(stand.fitness, 2.0 + 1e-9);
  EXPECT_NEAR(stand.fitness, stand.steps * (1.0 / 60.0) - (stand.steps < 120 ? 1.0 / 60.0 : 0.0),
              1e-9);
  const EpisodeResult walk = runner.run(evo.ask()[0], Stage::kWalk, 1);
  EXPECT_FALSE(walk.failed);
  EXPECT_EQ(walk.steps, 120);  // the walk stage always runs the whole episode
  EXPECT_TRUE(std::isfinite(walk.fitness));
  // The same genome gives the same fitness on a fresh world.
  EXPECT_EQ(runner.run(evo.ask()[0], Stage::kWalk, 1).fitness, walk.fitness);
}

// A backend whose world holds the initial pose and, from step `blow_up_at` on, reports NaN:
// the physics blowing up, as an engine may do under a violent controller.
class BlowingUpBackend final : public PhysicsBackend {
 public:
  explicit BlowingUpBackend(int blow_up_at) : blow_up_at_(blow_up_at) {}

 private:
  std::string_view DoName() const override { return "blowing-up"; }
  Capabilities DoCapabilities() const override { return {}; }
  void DoReset(const RobotDescription& robot, const WorldSettings&,
               std::span<const BodyState>) override {
    robot_ = &robot;
    steps_ = 0;
  }
  void DoReadJoints(std::span<JointState> out) const override {
    for (JointState& j : out) j = {};
  }
  void DoStep(std::span<const double>, double) override { ++steps_; }
  void DoReadState(State& out) const override {
    out.bodies.resize(robot_->bodies.size());
    for (std::size_t b = 0; b < out.bodies.size(); ++b) {
      out.bodies[b] = {};
      out.bodies[b].x = robot_->bodies[b].position.x;
      out.bodies[b].y = steps_ >= blow_up_at_ ? std::numeric_limits<double>::quiet_NaN()
                                              : robot_->bodies[b].position.y;
    }
    out.joints.assign(robot_->joints.size(), JointState{});
    out.contacts.clear();
  }
  void DoSetExternalForce(int, Vec2) override {}

  int blow_up_at_;
  int steps_ = 0;
  const RobotDescription* robot_ = nullptr;
};

TEST(Episode, APhysicsBlowUpGetsTheWorstFitness) {
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig config;
  config.episode.seconds = 1.0;
  config.network.hidden = {8};
  resolve_physics(config, robot);
  // Blows up in the 10th control step (8 substeps each).
  EpisodeRunner runner(robot, std::make_unique<BlowingUpBackend>(8 * 9 + 1), config);
  const std::vector<double> genome(runner.parameter_count(), 0.1);
  for (Stage stage : {Stage::kStand, Stage::kWalk}) {
    const EpisodeResult r = runner.run(genome, stage, 1);
    EXPECT_TRUE(r.failed);
    EXPECT_EQ(r.fitness, -std::numeric_limits<double>::infinity());
    EXPECT_EQ(r.steps, 9);
    EXPECT_NE(r.error.find("non-finite"), std::string::npos) << r.error;
  }
  // A world that holds still scores the whole second standing.
  EpisodeRunner calm(robot, std::make_unique<BlowingUpBackend>(1 << 30), config);
  const EpisodeResult ok = calm.run(genome, Stage::kStand, 1);
  EXPECT_FALSE(ok.failed);
  EXPECT_NEAR(ok.fitness, 1.0, 1e-9);
}

TEST(Evaluator, OneAndTwoThreadsGiveIdenticalFitness) {
  const RobotDescription robot = load_robot(kHumanoid);
  EvolutionConfig config;
  config.episode.seconds = 1.0;
  config.episode.state_noise = 0.01;  // exercise the per-episode seeds too
  config.network.hidden = {8};
  resolve_physics(config, robot);
  PopulationEvaluator one(robot, "box2d", config, 1);
  PopulationEvaluator two(robot, "box2d", config, 2);
  SimpleEvolutionParams p;
  p.pool = 12;
  p.elite = 4;
  p.mutated = 10;
  SimpleEvolution evo(p, one.parameter_count(), 5);
  for (Stage stage : {Stage::kStand, Stage::kWalk}) {
    const auto a = one.evaluate(evo.ask(), 4, stage);
    const auto b = two.evaluate(evo.ask(), 4, stage);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].fitness, b[i].fitness) << i;
      EXPECT_EQ(a[i].steps, b[i].steps) << i;
    }
  }
}

TEST_F(EvolveProgram, WritesTheRunFolder) {
  const fs::path out = root_ / "run";
  const Result r = evolve(args(out, {"--threads", "1"}), root_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  for (const char* f : {"config.toml", "log.csv", "report.csv", "best.controller.toml",
                        "median.controller.toml", "checkpoint.bin"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  const std::string log = read(out / "log.csv");
  EXPECT_EQ(log.substr(0, log.find('\n')),
            "generation,stage,best,median,mean,worst,evaluations,wall_s");
  EXPECT_EQ(rows(out / "log.csv"), 8);
  EXPECT_NE(log.find("\n2,stand,"), std::string::npos);
  EXPECT_NE(log.find("\n3,walk,"), std::string::npos);
  EXPECT_NE(log.find(",72,"), std::string::npos);  // 8 generations x (8 + the median genome)
  // The resolved config holds every value, including what the file left out.
  const std::string config = read(out / "config.toml");
  for (const char* key : {"init_sigma = ", "head_height_fraction = 0.9", "substeps = ",
                          "threads = 1", "generations = 8", "median_fraction = 0.15"}) {
    EXPECT_NE(config.find(key), std::string::npos) << key;
  }
  // Simple has no mean genome: no mean.controller.toml.
  EXPECT_FALSE(fs::exists(out / "mean.controller.toml"));
  // No temporaries left.
  for (const auto& e : fs::directory_iterator(out)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
  // Plain lines when stdout is not a terminal.
  EXPECT_EQ(r.out.find('\r'), std::string::npos);
  EXPECT_NE(r.out.find("gen 8/8 walk"), std::string::npos) << r.out;
}

TEST_F(EvolveProgram, ThreadCountDoesNotChangeTheResult) {
  ASSERT_EQ(evolve(args(root_ / "t1", {"--threads", "1"}), root_).code, 0);
  ASSERT_EQ(evolve(args(root_ / "t2", {"--threads", "2"}), root_).code, 0);
  expect_same_run(root_ / "t1", root_ / "t2");
}

const std::vector<std::string> kOptimizers = {"simple", "sep-cmaes", "openai-es"};

// "sep-cmaes" -> "sep_cmaes": a test name holds letters, digits and '_' only.
std::string test_name(std::string text) {
  std::replace(text.begin(), text.end(), '-', '_');
  return text;
}

// Every engine evolves with every optimizer, and the thread count does not change what it
// evolves: 2 generations of the tiny config on each registered backend, at 1 and at 2 threads.
class EvolveOnBackend : public EvolveProgram,
                        public ::testing::WithParamInterface<std::tuple<std::string, std::string>> {
};

TEST_P(EvolveOnBackend, TwoGenerationsThreadCountDoesNotChangeTheResult) {
  const auto& [backend, optimizer] = GetParam();
  write(config_, ::gaitlab::testing::tiny_evolution_config(optimizer));
  const auto on_backend = [&](const fs::path& out, const char* threads) {
    std::vector<std::string> a = args(out, {"--generations", "2", "--threads", threads});
    a[3] = backend;  // args() puts the backend name after "--backend"
    return a;
  };
  ASSERT_EQ(evolve(on_backend(root_ / "t1", "1"), root_).code, 0);
  ASSERT_EQ(evolve(on_backend(root_ / "t2", "2"), root_).code, 0);
  expect_same_run(root_ / "t1", root_ / "t2");
  EXPECT_EQ(rows(root_ / "t1" / "log.csv"), 2);
  // The ES optimizers' mean is a controller for the robot too; simple has none.
  EXPECT_EQ(fs::exists(root_ / "t1" / "mean.controller.toml"), optimizer != "simple");
  if (optimizer != "simple") {
    EXPECT_NO_THROW(load_controller(root_ / "t1" / "mean.controller.toml", load_robot(kHumanoid)));
  }
}

INSTANTIATE_TEST_SUITE_P(Backends, EvolveOnBackend,
                         ::testing::Combine(::testing::ValuesIn(backend_names()),
                                            ::testing::ValuesIn(kOptimizers)),
                         [](const auto& p) {
                           return std::get<0>(p.param) + "_" + test_name(std::get<1>(p.param));
                         });

// The tiny run with each optimizer.
class EvolveWithOptimizer : public EvolveProgram,
                            public ::testing::WithParamInterface<std::string> {
 protected:
  void SetUp() override {
    EvolveProgram::SetUp();
    write(config_, ::gaitlab::testing::tiny_evolution_config(GetParam()));
  }
};

INSTANTIATE_TEST_SUITE_P(Optimizers, EvolveWithOptimizer, ::testing::ValuesIn(kOptimizers),
                         [](const auto& p) { return test_name(p.param); });

TEST_P(EvolveWithOptimizer, KilledAndResumedEndsIdenticalToUninterrupted) {
  // A longer run, so there is time to kill it in the middle.
  const std::vector<std::string> more = {"--generations", "30", "--threads", "2"};
  ASSERT_EQ(evolve(args(root_ / "whole", more), root_).code, 0);

  const fs::path out = root_ / "killed";
  const pid_t pid = start(args(out, more), root_);
  EXPECT_TRUE(wait_for_rows(pid, out / "log.csv", 5));
  ::kill(pid, SIGKILL);
  const Result killed = finish(pid, root_);
  ASSERT_EQ(killed.code, 128 + SIGKILL) << "the run ended before it could be killed";
  const int done = rows(out / "log.csv");
  EXPECT_LT(done, 30);

  // Resuming without --resume is refused; with it, the run completes.
  const Result refused = evolve(args(out, more), root_);
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.err.find("add --resume"), std::string::npos) << refused.err;
  const Result resumed =
      evolve(args(out, {"--generations", "30", "--threads", "1", "--resume"}), root_);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("(resumed)"), std::string::npos);
  expect_same_run(root_ / "whole", out);
  EXPECT_EQ(rows(out / "log.csv"), 30);
}

// A real SIGINT: the run stops after the generation going on, its files and checkpoint
// written, and exits 130; resumed to a fixed count it ends as a run never interrupted. It asks
// for far more generations than could finish before the signal, so the signal always wins.
TEST_F(EvolveProgram, InterruptStopsAfterAGenerationAndResumes) {
  const fs::path out = root_ / "interrupted";
  const pid_t pid = start(args(out, {"--generations", "100000", "--threads", "1"}), root_);
  ASSERT_TRUE(wait_for_rows(pid, out / "log.csv", 3));
  ::kill(pid, SIGINT);
  EXPECT_TRUE(ends_by_itself(pid)) << "the interrupt did not stop the run";
  const Result r = finish(pid, root_);
  ASSERT_EQ(r.code, 130) << r.err;
  EXPECT_EQ(r.err, "");
  const int done = rows(out / "log.csv");
  ASSERT_GE(done, 3);
  EXPECT_NE(r.out.find("\nevolve: stopped after generation " + std::to_string(done - 1) +
                       "; continue with --resume\n"),
            std::string::npos)
      << r.out;

  const std::string to = std::to_string(done + 2);
  const Result resumed =
      evolve({"--resume", out.string(), "--generations", to, "--no-report"}, root_);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  ASSERT_EQ(evolve(args(root_ / "whole", {"--generations", to, "--threads", "1"}), root_).code, 0);
  expect_same_run(root_ / "whole", out);
  EXPECT_EQ(rows(out / "log.csv"), done + 2);
}

// The first signal only asks for a stop; a second one (here in the middle of a long first
// generation: 1000 s walk-stage episodes) ends the process at once, as without the handler.
TEST_F(EvolveProgram, ASecondInterruptEndsTheProcessAtOnce) {
  std::string slow = kTinyConfig;
  slow.replace(slow.find("stand_generations = 3"), 21, "stand_generations = 0");
  slow.replace(slow.find("seconds = 1.5"), 13, "seconds = 1000");
  write(config_, slow);
  const fs::path out = root_ / "run";
  const pid_t pid = start(args(out, {"--generations", "1", "--threads", "1"}), root_);
  // The first line comes once the handler is set and the first generation has begun.
  ASSERT_TRUE(
      wait_until(pid, [&] { return read(root_ / "stdout").find('\n') != std::string::npos; }));
  ASSERT_TRUE(catches(pid, SIGINT));
  ::kill(pid, SIGINT);
  // Once the handler has run, SIGINT has its default action again.
  EXPECT_TRUE(wait_until(pid, [&] { return !catches(pid, SIGINT); }));
  ::kill(pid, SIGINT);
  const Result r = finish(pid, root_);
  EXPECT_EQ(r.code, 128 + SIGINT);
  EXPECT_EQ(rows(out / "log.csv"), 0);
  EXPECT_FALSE(fs::exists(out / "checkpoint.bin"));
}

// Requests a stop on a std::stop_source once generation `after` is done, and records how the
// run ended.
class StopAfter final : public RunObserver {
 public:
  StopAfter(std::stop_source& source, int after) : source_(source), after_(after) {}
  void generation_done(const RunProgress& progress) override {
    if (progress.generation == after_) source_.request_stop();
  }
  void run_ended(const RunProgress& progress, bool complete) override {
    ended_after = progress.generation;
    complete_ = complete;
  }
  int ended_after = -2;
  bool complete_ = false;

 private:
  std::stop_source& source_;
  int after_;
};

TEST_F(EvolveProgram, AStopRequestEndsTheRunAfterItsGenerationAndItResumes) {
  std::stop_source source;
  StopAfter observer(source, 2);
  RunOptions o;
  o.robot = kHumanoid;
  o.backend = "box2d";
  o.config = config_;
  o.out = root_ / "stopped";
  o.threads = 1;
  o.stop = source.get_token();
  o.observer = &observer;
  std::ostringstream log;
  ASSERT_EQ(run_evolve(o, log), 130) << log.str();
  EXPECT_EQ(rows(o.out / "log.csv"), 3);
  EXPECT_NE(log.str().find("\nevolve: stopped after generation 2; continue with --resume\n"),
            std::string::npos)
      << log.str();
  EXPECT_EQ(observer.ended_after, 2);
  EXPECT_FALSE(observer.complete_);

  // Resumed in process from the folder alone, it ends as the run never stopped.
  RunOptions rest;
  rest.out = o.out;
  rest.resume = true;
  ASSERT_EQ(run_evolve(rest, log), 0) << log.str();
  ASSERT_EQ(evolve(args(root_ / "whole", {"--threads", "1"}), root_).code, 0);
  expect_same_run(root_ / "whole", o.out);
}

// A stop asked for before the start still lets one generation finish; one asked for in the
// last generation lets the run complete.
TEST_F(EvolveProgram, AStopRequestStillCompletesTheGenerationGoingOn) {
  std::stop_source early;
  early.request_stop();
  RunOptions o;
  o.robot = kHumanoid;
  o.backend = "box2d";
  o.config = config_;
  o.generations = 2;
  o.out = root_ / "early";
  o.stop = early.get_token();
  std::ostringstream log;
  EXPECT_EQ(run_evolve(o, log), 130) << log.str();
  EXPECT_EQ(rows(o.out / "log.csv"), 1);

  std::stop_source late;
  StopAfter observer(late, 1);
  o.out = root_ / "late";
  o.stop = late.get_token();
  o.observer = &observer;
  EXPECT_EQ(run_evolve(o, log), 0) << log.str();
  EXPECT_EQ(rows(o.out / "log.csv"), 2);
  EXPECT_TRUE(observer.complete_);
}

// evolve --resume DIR and --out DIR --resume take robot, backend and config from DIR: here a
// Bullet run, so a backend taken from anywhere else would not end where the whole run does.
TEST_F(EvolveProgram, ResumeNeedsOnlyTheRunFolder) {
  const auto on_bullet = [&](const fs::path& out, const char* generations) {
    std::vector<std::string> a = args(out, {"--generations", generations});
    a[3] = "bullet";  // args() puts the backend name after "--backend"
    return a;
  };
  ASSERT_EQ(evolve(on_bullet(root_ / "whole", "5"), root_).code, 0);
  const fs::path a = root_ / "a", b = root_ / "b";
  ASSERT_EQ(evolve(on_bullet(a, "3"), root_).code, 0);
  EXPECT_EQ(read(a / "robot.toml"), read(kHumanoid));  // the robot file's exact bytes
  fs::copy(a, b, fs::copy_options::recursive);

  Result r = evolve({"--resume", a.string(), "--generations", "5", "--no-report"}, root_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("humanoid on bullet, pool 8"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(resumed)"), std::string::npos) << r.out;
  r = evolve({"--out", b.string(), "--resume", "--generations", "5", "--no-report"}, root_);
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_run(root_ / "whole", a);
  expect_same_run(root_ / "whole", b);
  EXPECT_EQ(read(a / "config.toml"), read(root_ / "whole" / "config.toml"));
}

// The sprung humanoid (two passive shock absorbers) evolves: its controllers drive the 13
// revolute joints (26 outputs) and see the 15 joint coordinates, record the joint kinds, and a
// run killed half way (here: stopped after 3 generations) resumes to end exactly where the
// whole run does. The plain humanoid's controller is refused for it with one line, and its
// controller for the plain humanoid.
TEST_F(EvolveProgram, TheSprungHumanoidEvolvesAndResumesIdentically) {
  const std::string sprung =
      std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid-shocks.toml";
  const auto with_shocks = [&](const fs::path& out, const char* generations) {
    std::vector<std::string> a = args(out, {"--generations", generations, "--threads", "2"});
    a[1] = sprung;  // args() puts the robot file after "--robot"
    return a;
  };
  const Result whole = evolve(with_shocks(root_ / "whole", "4"), root_);
  ASSERT_EQ(whole.code, 0) << whole.err;
  const fs::path part = root_ / "part";
  ASSERT_EQ(evolve(with_shocks(part, "2"), root_).code, 0);
  const Result resumed =
      evolve({"--resume", part.string(), "--generations", "4", "--no-report"}, root_);
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.out.find("(resumed)"), std::string::npos) << resumed.out;
  expect_same_run(root_ / "whole", part);

  const RobotDescription robot = load_robot(sprung);
  const ControllerFile best = load_controller(part / "best.controller.toml", robot);
  EXPECT_EQ(best.joint_layout, "rrpprrrrrrrrrrr");
  ASSERT_FALSE(best.layers.empty());
  EXPECT_EQ(best.layers.front(), 28);  // 15 joint coordinates + 13
  EXPECT_EQ(best.layers.back(), 26);   // two outputs per revolute joint
  EXPECT_NE(read(part / "best.controller.toml").find("joints = \"rrpprrrrrrrrrrr\""),
            std::string::npos);

  const std::string walker =
      std::string(GAITLAB_SOURCE_DIR) + "/robots/controllers/humanoid/walker-1.controller.toml";
  try {
    load_controller(walker, robot);
    ADD_FAILURE() << "the plain humanoid's controller was accepted for the sprung one";
  } catch (const ControllerError& e) {
    EXPECT_EQ(std::string(e.what()),
              walker +
                  ": made for robot 'humanoid' with revolute joints only, but robot "
                  "'humanoid-shocks' has 13 revolute and 2 passive prismatic joints "
                  "(rrpprrrrrrrrrrr): the controller's inputs and outputs do not fit its "
                  "joints");
  }
  try {
    load_controller(part / "best.controller.toml", load_robot(kHumanoid));
    ADD_FAILURE() << "the sprung humanoid's controller was accepted for the plain one";
  } catch (const ControllerError& e) {
    EXPECT_NE(std::string(e.what()).find("with 13 revolute and 2 passive prismatic joints "
                                         "(rrpprrrrrrrrrrr), but robot 'humanoid' has revolute "
                                         "joints only"),
              std::string::npos)
        << e.what();
  }
}

// A folder made before run folders kept robot.toml (the same files but that one) resumes with
// --robot, says so without it, and keeps its copy from then on.
TEST_F(EvolveProgram, AnOldFolderWithoutItsRobotResumesWithTheRobotGiven) {
  ASSERT_EQ(evolve(args(root_ / "whole", {"--generations", "5"}), root_).code, 0);
  const fs::path old = root_ / "old";
  ASSERT_EQ(evolve(args(old, {"--generations", "3"}), root_).code, 0);
  fs::remove(old / "robot.toml");
  const std::string before = read(old / "log.csv");

  Result r = evolve({"--resume", old.string(), "--generations", "5"}, root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "evolve: cannot resume " + old.string() +
                       ": it has no robot.toml (it was made before run folders kept their "
                       "robot); give --robot with the file of robot 'humanoid' it was made for\n");
  r = evolve({"--resume", old.string(), "--robot", kWheel}, root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "evolve: cannot resume " + old.string() +
                       ": it was made for robot 'humanoid', not 'wheel' (" + kWheel + ")\n");
  EXPECT_EQ(read(old / "log.csv"), before);
  EXPECT_FALSE(fs::exists(old / "robot.toml"));

  r = evolve({"--resume", old.string(), "--robot", kHumanoid, "--generations", "5", "--no-report"},
             root_);
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_run(root_ / "whole", old);
  EXPECT_EQ(read(old / "robot.toml"), read(kHumanoid));
}

// The wheel robot has no head or feet: evolution/configs/wheel.toml's walk without the terms
// that read them (the least x's progress alone) evolves it, and the thread count changes nothing.
TEST_F(EvolveProgram, TheWheelEvolvesOnTheLeastXsProgressAlone) {
  std::string text = read(std::string(GAITLAB_SOURCE_DIR) + "/evolution/configs/wheel.toml");
  text += "\n[algorithm]\npool = 8\nelite = 2\nmutated = 6\n";
  text.replace(text.find("seconds = 40.0"), 14, "seconds = 1.0");
  write(config_, text);
  const auto wheel = [&](const fs::path& out, const char* threads) {
    std::vector<std::string> a = args(out, {"--generations", "2", "--threads", threads});
    a[1] = kWheel;  // args() puts the robot after "--robot"
    return a;
  };
  const Result r = evolve(wheel(root_ / "t1", "1"), root_);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(evolve(wheel(root_ / "t2", "2"), root_).code, 0);
  expect_same_run(root_ / "t1", root_ / "t2");
  EXPECT_NE(read(root_ / "t1" / "log.csv").find("\n0,walk,"), std::string::npos);
  // The humanoid's default fitness on the wheel names the role it lacks.
  std::string humanoids = kTinyConfig;
  write(config_, humanoids.replace(humanoids.find("hidden = [8]"), 12,
                                   "hidden = [8]\nfeatures = \"bodies\""));
  const Result bad = evolve(wheel(root_ / "never", "1"), root_);
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(bad.err,
            "evolve: robot 'wheel' has no body with role \"head\"; the fitness needs one\n");
}

TEST_F(EvolveProgram, ResumeCanExtendARun) {
  ASSERT_EQ(evolve(args(root_ / "long", {"--generations", "10"}), root_).code, 0);
  ASSERT_EQ(evolve(args(root_ / "short", {"--generations", "6"}), root_).code, 0);
  ASSERT_EQ(evolve(args(root_ / "short", {"--generations", "10", "--resume"}), root_).code, 0);
  expect_same_run(root_ / "long", root_ / "short");
}

// The fields of generation `g`'s row of a log.csv: generation, stage, best, median, mean, ...
std::vector<std::string> log_row(const fs::path& log, int g) {
  std::istringstream in(read(log));
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(std::to_string(g) + ",", 0) != 0) continue;
    std::vector<std::string> fields;
    std::istringstream row(line);
    for (std::string field; std::getline(row, field, ',');) fields.push_back(field);
    return fields;
  }
  ADD_FAILURE() << "no generation " << g << " in " << log;
  return std::vector<std::string>(8);
}

// The tiny config in the walk stage throughout (a fitness that does not saturate), with
// `line` added to its [algorithm] table.
std::string tiny_config_with(const std::string& line) {
  std::string text = kTinyConfig;
  text.replace(text.find("stand_generations = 3"), 21, "stand_generations = 0");
  return text.replace(text.find("[algorithm]\n"), 12, "[algorithm]\n" + line + "\n");
}

// [algorithm] start_from names a controller file relative to the config file's folder. Simple
// starts its pool from it: member 0 is the genome itself and, with init_sigma = 0, so is every
// other, so generation 0 scores the genome's fitness throughout (best = median = mean = worst,
// no noise in the episodes). The resolved config keeps the path as written, and a resume does
// not read the file again.
TEST_F(EvolveProgram, StartsFromAControllerFileRelativeToTheConfig) {
  write(config_, tiny_config_with(""));
  ASSERT_EQ(evolve(args(root_ / "a", {"--generations", "3"}), root_).code, 0);
  const std::string start_fitness = log_row(root_ / "a" / "log.csv", 2)[2];
  fs::create_directories(root_ / "cfg");
  const fs::path config = root_ / "cfg" / "start.toml";
  write(config, tiny_config_with("start_from = \"../a/best.controller.toml\"\ninit_sigma = 0.0"));
  const auto from = [&](const fs::path& out, const char* generations) {
    std::vector<std::string> a = args(out, {"--generations", generations});
    a[5] = config.string();  // args() puts the config after "--config"
    return a;
  };
  ASSERT_EQ(evolve(from(root_ / "whole", "4"), root_).code, 0);
  const std::vector<std::string> first = log_row(root_ / "whole" / "log.csv", 0);
  EXPECT_EQ(std::vector<std::string>(first.begin() + 2, first.begin() + 6),
            std::vector<std::string>(4, start_fitness));
  EXPECT_NE(
      read(root_ / "whole" / "config.toml").find("\nstart_from = \"../a/best.controller.toml\"\n"),
      std::string::npos);

  ASSERT_EQ(evolve(from(root_ / "b", "2"), root_).code, 0);
  fs::rename(root_ / "a", root_ / "moved");
  const Result r =
      evolve({"--resume", (root_ / "b").string(), "--generations", "4", "--no-report"}, root_);
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_run(root_ / "whole", root_ / "b");
}

// --init FILE is [algorithm] start_from = FILE's absolute path: the same first generation as the
// config's key, and the resolved config says where the start came from.
TEST_F(EvolveProgram, InitStartsFromAControllerFileAsStartFromDoes) {
  write(config_, tiny_config_with(""));
  ASSERT_EQ(evolve(args(root_ / "a", {"--generations", "3"}), root_).code, 0);
  const std::string start_fitness = log_row(root_ / "a" / "log.csv", 2)[2];
  write(config_, tiny_config_with("init_sigma = 0.0"));
  const fs::path start = root_ / "a" / "best.controller.toml";
  const Result r =
      evolve(args(root_ / "b", {"--generations", "1", "--init", start.string()}), root_);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> first = log_row(root_ / "b" / "log.csv", 0);
  EXPECT_EQ(std::vector<std::string>(first.begin() + 2, first.begin() + 6),
            std::vector<std::string>(4, start_fitness));
  EXPECT_NE(read(root_ / "b" / "config.toml")
                .find("\nstart_from = \"" + fs::absolute(start).string() + "\"\n"),
            std::string::npos);
}

// A start genome made for another robot, or for another network than the config's, is refused
// with one line naming the file, before anything is written.
TEST_F(EvolveProgram, AStartGenomeForAnotherRobotOrNetworkIsRefused) {
  ASSERT_EQ(evolve(args(root_ / "a", {"--generations", "1"}), root_).code, 0);
  std::string controller = read(root_ / "a" / "best.controller.toml");
  controller.replace(controller.find("name = \"humanoid\""), 17, "name = \"walker\"");
  write(root_ / "walker.controller.toml", ::gaitlab::testing::without_checksum(controller));
  const fs::path out = root_ / "never";

  write(config_, tiny_config_with("start_from = \"walker.controller.toml\""));
  Result r = evolve(args(out), root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "evolve: " + (root_ / "walker.controller.toml").string() +
                       ": made for robot 'walker', not for robot 'humanoid' (" + kHumanoid + ")\n");

  std::string wider = tiny_config_with("start_from = \"a/best.controller.toml\"");
  wider.replace(wider.find("hidden = [8]"), 12, "hidden = [9]");
  write(config_, wider);
  r = evolve(args(out), root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "evolve: " + (root_ / "a" / "best.controller.toml").string() +
                       ": network [26, 8, 26] sigmoid seed26, but the config's [network] is "
                       "[26, 9, 26] sigmoid seed26\n");

  write(config_, tiny_config_with("start_from = \"missing.controller.toml\""));
  r = evolve(args(out), root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "evolve: " + (root_ / "missing.controller.toml").string() +
                       ":1:1: file: cannot open (No such file or directory); expected a "
                       "controller file (.controller.toml)\n");
  EXPECT_FALSE(fs::exists(out));
}

// [episode] start_from: every episode starts in a state of the shipped walker's episode
// (take-over training). The run folder keeps the walker's copy and a resume uses it, whatever
// became of the file; the thread count changes nothing; the starts change what is evolved.
TEST_F(EvolveProgram, TakeOverEpisodesStartFromTheRunFoldersCopyOfTheController) {
  const fs::path walker = root_ / "walker.controller.toml";
  fs::copy_file(
      std::string(GAITLAB_SOURCE_DIR) + "/robots/controllers/humanoid/walker-1.controller.toml",
      walker);
  std::string take_over = kTinyConfig;
  take_over.replace(take_over.find("[episode]\n"), 10,
                    "[episode]\nstart_from = \"walker.controller.toml\"\nstart_earliest = 0.5\n"
                    "start_latest = 1.0\n");
  write(config_, take_over);
  ASSERT_EQ(evolve(args(root_ / "whole", {"--generations", "4", "--threads", "2"}), root_).code, 0);
  EXPECT_EQ(read(root_ / "whole" / "start_from.controller.toml"), read(walker));
  ASSERT_EQ(evolve(args(root_ / "t1", {"--generations", "4", "--threads", "1"}), root_).code, 0);
  expect_same_run(root_ / "whole", root_ / "t1");

  ASSERT_EQ(evolve(args(root_ / "b", {"--generations", "2"}), root_).code, 0);
  fs::remove(walker);
  const Result r =
      evolve({"--resume", (root_ / "b").string(), "--generations", "4", "--no-report"}, root_);
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_run(root_ / "whole", root_ / "b");

  write(config_, kTinyConfig);
  ASSERT_EQ(evolve(args(root_ / "plain", {"--generations", "4"}), root_).code, 0);
  EXPECT_NE(log_without_wall(root_ / "plain" / "log.csv"),
            log_without_wall(root_ / "whole" / "log.csv"));
  EXPECT_FALSE(fs::exists(root_ / "plain" / "start_from.controller.toml"));
}

TEST_F(EvolveProgram, TakeOverKeysAreCheckedBeforeAnythingIsWritten) {
  const fs::path out = root_ / "never";
  const auto error_with = [&](const std::string& keys, const std::string& tables = "") {
    std::string text = kTinyConfig;
    text.replace(text.find("[episode]\n"), 10, "[episode]\n" + keys);
    text += tables;
    write(config_, text);
    const Result r = evolve(args(out), root_);
    EXPECT_EQ(r.code, 1);
    return r.err;
  };
  EXPECT_EQ(error_with("start_earliest = 1.0\n"),
            "evolve: " + config_.string() +
                ":11:18: episode: start_earliest: applies only with start_from\n");
  EXPECT_EQ(
      error_with("start_from = \"w.controller.toml\"\nstart_earliest = 3\nstart_latest = 2\n"),
      "evolve: " + config_.string() +
          ":13:16: episode: start_latest: must be at least start_earliest\n");
  EXPECT_EQ(error_with("start_from = \"missing.controller.toml\"\n"),
            "evolve: " + (root_ / "missing.controller.toml").string() +
                ":1:1: file: cannot open (No such file or directory); expected a controller file "
                "(.controller.toml)\n");
  // The recorded states stand on the flat ground they were recorded on.
  fs::copy_file(
      std::string(GAITLAB_SOURCE_DIR) + "/robots/controllers/humanoid/walker-1.controller.toml",
      root_ / "w.controller.toml");
  EXPECT_EQ(error_with("start_from = \"w.controller.toml\"\n", "[terrain]\namplitude = 0.1\n"),
            "evolve: episode.start_from: take-over episodes start on the flat ground their states "
            "were recorded on; [terrain] must be flat (amplitude 0, no table)\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(EvolveProgram, CorruptCheckpointIsOneClearLine) {
  const fs::path out = root_ / "run";
  ASSERT_EQ(evolve(args(out, {"--generations", "2"}), root_).code, 0);
  std::string bytes = read(out / "checkpoint.bin");
  bytes[bytes.size() / 2] ^= 0x01;
  write(out / "checkpoint.bin", bytes);
  const std::string before = read(out / "log.csv");
  const Result r = evolve(args(out, {"--generations", "4", "--resume"}), root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "evolve: " + (out / "checkpoint.bin").string() +
                       ": checksum mismatch: the checkpoint is corrupt\n");
  EXPECT_EQ(read(out / "log.csv"), before);  // nothing touched
}

// A robot, backend or config given with --resume must be the run's; the refusal is one line
// that says what differs and that it can be left out, and touches nothing.
TEST_F(EvolveProgram, ResumeWithAnotherConfigRobotOrBackendIsRefused) {
  const fs::path out = root_ / "run";
  ASSERT_EQ(evolve(args(out, {"--generations", "2"}), root_).code, 0);
  const std::string before = read(out / "log.csv");
  const std::string cannot = "evolve: cannot resume " + out.string() + ": ";
  std::string changed = kTinyConfig;
  changed.replace(changed.find("sigma = 0.1"), 11, "sigma = 0.2");
  write(config_, changed);
  Result r = evolve(args(out, {"--generations", "4", "--resume"}), root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, cannot +
                       "the config differs from the run's ('sigma = 0.1' in the run, 'sigma = 0.2' "
                       "now); leave --config out to use the run's\n");

  r = evolve({"--resume", out.string(), "--seed", "9", "--generations", "4"}, root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, cannot +
                       "the config differs from the run's ('seed = 3' in the run, 'seed = 9' now); "
                       "leave --seed out to use the run's\n");

  r = evolve({"--resume", out.string(), "--backend", "ode"}, root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, cannot +
                       "it was made with backend 'box2d', not 'ode'; leave --backend out to use "
                       "the run's\n");

  const std::string copy = (out / "robot.toml").string();
  r = evolve({"--resume", out.string(), "--robot", kWheel}, root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, cannot + "it was made for robot 'humanoid', not 'wheel' (" + kWheel +
                       "); leave --robot out to use the run's (" + copy + ")\n");

  std::string heavier = read(kHumanoid);
  heavier.replace(heavier.find("mass = 70.0"), 11, "mass = 71.0");
  const fs::path other = root_ / "heavier.toml";
  write(other, heavier);
  r = evolve({"--resume", out.string(), "--robot", other.string()}, root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, cannot + "it was made for robot 'humanoid' with another description than " +
                       other.string() + "; leave --robot out to use the run's (" + copy + ")\n");
  EXPECT_EQ(read(out / "log.csv"), before);

  // The same robot, backend and config given again are accepted.
  write(config_, kTinyConfig);
  r = evolve(args(out, {"--generations", "3", "--resume"}), root_);
  EXPECT_EQ(r.code, 0) << r.err;
}

// --resume before the first checkpoint (a run killed in generation 0, or none at all) starts
// the run, and ends where a new run does: the same files but for log.csv's wall_s column and
// the checkpoint's wall time.
TEST_F(EvolveProgram, ResumeWithoutACheckpointStartsTheRun) {
  const fs::path fresh = root_ / "fresh", none = root_ / "none", killed = root_ / "killed";
  ASSERT_EQ(evolve(args(fresh), root_).code, 0);
  Result r = evolve(args(none, {"--resume"}), root_);
  ASSERT_EQ(r.code, 0) << r.err;
  // Generation 0 of 0 leaves what a kill in the first generation leaves: config.toml,
  // robot.toml, the CSV headers, no checkpoint.
  ASSERT_EQ(evolve(args(killed, {"--generations", "0"}), root_).code, 0);
  ASSERT_FALSE(fs::exists(killed / "checkpoint.bin"));
  // The folder gives the robot and the config; the backend must be given.
  r = evolve(
      {"--resume", killed.string(), "--backend", "box2d", "--generations", "8", "--no-report"},
      root_);
  ASSERT_EQ(r.code, 0) << r.err;
  for (const fs::path& dir : {none, killed}) {
    EXPECT_EQ(log_without_wall(dir / "log.csv"), log_without_wall(fresh / "log.csv")) << dir;
    for (const char* file : {"config.toml", "robot.toml", "report.csv", "best.controller.toml",
                             "median.controller.toml"}) {
      EXPECT_EQ(read(dir / file), read(fresh / file)) << dir << " " << file;
    }
  }
}

// A checkpoint forged with a checksum that fits, but a NaN in a genome, is refused as it is
// loaded, naming the file and the genome, and the run folder is left as it was.
TEST_F(EvolveProgram, ACheckpointWithANaNGenomeIsRefusedAtLoad) {
  const fs::path out = root_ / "run";
  ASSERT_EQ(evolve(args(out, {"--generations", "2"}), root_).code, 0);
  const fs::path path = out / "checkpoint.bin";
  Checkpoint c = read_checkpoint(path);
  // Simple evolution's state: version, pool, elite, mutated, sigma, init_sigma, crossover,
  // median_fraction, dimension (at byte 56), seed, generation: 80 bytes; then each genome as
  // its length and its weights.
  std::uint64_t dimension = 0;
  std::memcpy(&dimension, c.optimizer_state.data() + 56, 8);
  const std::size_t weight = 80 + 2 * (8 + 8 * dimension) + 8 + 5 * 8;  // genome 2, weight 5
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::memcpy(c.optimizer_state.data() + weight, &nan, 8);
  write_checkpoint(path, c);
  const std::string log = read(out / "log.csv");
  const Result r = evolve({"--resume", out.string(), "--generations", "3", "--no-report"}, root_);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err,
            "evolve: " + path.string() + ": simple evolution state: genome 2: weight 5 is nan\n");
  EXPECT_EQ(read(out / "log.csv"), log);
}

// An --out that is a file, or a folder that cannot be made, is refused before any work.
TEST_F(EvolveProgram, AnOutThatCannotBeWrittenIsAUsageError) {
  const fs::path file = root_ / "a-file";
  write(file, "x");
  Result r = evolve(args(file), root_);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "evolve: --out: " + file.string() + ": exists and is not a folder (see --help)\n");
  r = evolve(args(file / "run"), root_);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "evolve: --out: " + (file / "run").string() + ": '" + file.string() +
                       "' is not a folder (see --help)\n");
  EXPECT_EQ(read(file), "x");
}

TEST_F(EvolveProgram, BadInputsGiveOneLineAndNoFiles) {
  const fs::path out = root_ / "never";
  auto one_line_error = [&](const std::vector<std::string>& a, const std::string& needle) {
    const Result r = evolve(a, root_);
    EXPECT_NE(r.code, 0) << needle;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << needle;
  };
  one_line_error({"--robot", kHumanoid, "--backend", "box2d", "--out", out.string(), "--bogus"},
                 "evolve: ");
  one_line_error({"--robot", kHumanoid, "--backend", "nope", "--out", out.string()}, "--backend");
  one_line_error({"--robot", "/nonexistent.toml", "--backend", "box2d", "--out", out.string()},
                 "/nonexistent.toml");
  write(config_, "[algorithm]\npool = 8\nelitee = 2\n");
  one_line_error(args(out), "tiny.toml:3:1: algorithm: elitee: unknown key");
  write(config_, "[episode]\nseconds = 0.01\n");
  one_line_error(args(out),
                 "evolve: [episode] seconds: an episode of 0.01 s is shorter than one control "
                 "step (control_dt 0.016666666666666666 s)\n");
  write(config_, kTinyConfig);
  one_line_error({"--resume", out.string()},
                 "evolve: cannot resume " + out.string() +
                     ": it has no checkpoint.bin yet, so the run starts from the beginning, and "
                     "needs --robot\n");
  one_line_error({"--resume", out.string(), "--robot", kHumanoid},
                 "evolve: cannot resume " + out.string() +
                     ": it has no checkpoint.bin yet, so the run starts from the beginning, and "
                     "needs --backend (recorded only in the checkpoint)\n");
  // Numbers out of range, NaN among them, are usage errors before anything is read.
  one_line_error(args(out, {"--threads", "1000000"}),
                 "evolve: --threads: expected a number from 0 to 256, got 1000000 (see --help)\n");
  one_line_error(args(out, {"--gif-seconds", "nan"}),
                 "evolve: --gif-seconds: expected a number from 0 to 600, got nan (see --help)\n");
  one_line_error(args(out, {"--generations", "2000000"}),
                 "evolve: --generations: expected a number from 0 to 1e+06, got 2000000 (see "
                 "--help)\n");
  one_line_error(args(out, {"--terrain-amplitude", "nan"}),
                 "evolve: --terrain-amplitude: expected a number from 0 to 10, got nan (see "
                 "--help)\n");
  // A new run needs --robot, --backend and --out; a resume one run folder.
  one_line_error({"--backend", "box2d", "--out", out.string()}, "evolve: --robot is required");
  one_line_error({"--robot", kHumanoid, "--out", out.string()}, "evolve: --backend is required");
  one_line_error({"--robot", kHumanoid, "--backend", "box2d"}, "evolve: --out is required");
  one_line_error({"--resume"}, "evolve: --resume: which run? --resume DIR, or --out DIR --resume");
  one_line_error({"--resume", out.string(), "--out", (root_ / "other").string()},
                 "evolve: --resume: " + out.string() + " and --out " + (root_ / "other").string() +
                     " are two run folders; give one");
  const Result help = evolve({"--help"}, root_);
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--resume [DIR]"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("takes the robot (DIR/robot.toml)"), std::string::npos) << help.out;
  // --help-config: every key of a config file, with its default and what it is.
  const Result keys = evolve({"--help-config"}, root_);
  EXPECT_EQ(keys.code, 0) << keys.err;
  for (const char* line : {"\nname = \"simple\"  # the optimizer", "\npool = 60  # simple: ",
                           "\nlambda = 0  # sep-cmaes: ", "\nnoise_sigma = 0.02  # openai-es: ",
                           "\nstart_from = \"\"  # a controller file"}) {
    EXPECT_NE(keys.out.find(line), std::string::npos) << line;
  }
}

// A full disk: a run that cannot write its next generation stops with one line, and the files it
// had written stay as they were; with room again it resumes to the uninterrupted run's end. The
// disk is a small tmpfs, filled up (mounting one needs root, as CI runs; skipped otherwise).
TEST_F(EvolveProgram, AFullDiskIsOneLineAndLeavesTheRunFolderAsItWas) {
  const fs::path disk = root_ / "disk";
  fs::create_directories(disk);
  if (::mount("tmpfs", disk.c_str(), "tmpfs", 0, "size=1m") != 0) {
    GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  }
  struct Unmount {
    fs::path at;
    ~Unmount() { ::umount2(at.c_str(), MNT_DETACH); }
  } unmount{disk};
  ASSERT_EQ(evolve(args(root_ / "whole", {"--generations", "2"}), root_).code, 0);
  const fs::path run = disk / "run";
  ASSERT_EQ(evolve(args(run, {"--generations", "1"}), root_).code, 0);
  const auto files = [&run] {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::directory_iterator(run)) out[e.path().filename()] = read(e.path());
    return out;
  };
  const std::map<std::string, std::string> before = files();
  {
    std::ofstream fill(disk / "filler", std::ios::binary);
    const std::string block(4096, 'x');
    while (fill.write(block.data(), static_cast<std::streamsize>(block.size()))) {
    }
  }
  Result r = evolve({"--resume", run.string(), "--generations", "2", "--no-report"}, root_);
  EXPECT_EQ(r.code, 1);
  const std::string tail = ": cannot write: No space left on device\n";
  EXPECT_EQ(r.err.rfind("evolve: " + run.string() + "/", 0), 0u) << r.err;
  ASSERT_GE(r.err.size(), tail.size()) << r.err;
  EXPECT_EQ(r.err.substr(r.err.size() - tail.size()), tail) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(files(), before);  // nothing changed, no temporary file left

  fs::remove(disk / "filler");
  r = evolve({"--resume", run.string(), "--generations", "2", "--no-report"}, root_);
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_run(root_ / "whole", run);
}

}  // namespace
}  // namespace gaitlab
