// `mpirun -np N evolve` end to end, on localhost: the run folder equals the single-process
// run's for every N; a rank killed or hung in the middle of a generation ends the run (within
// the timeout, with a message naming it) and the run resumes, with any N, to the end an
// uninterrupted run reaches; mpirun's SIGUSR1 stops it after a generation, Ctrl-C on mpirun at
// once, dropping the generation going on; bad input is one line.
// Skipped, with the reason, in a build without MPI.
#include <dirent.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/files.h"
#include "tests/support/subprocess.h"
#include "tests/support/tiny_evolution.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;
using ::gaitlab::testing::log_without_wall;
using ::gaitlab::testing::ProgramResult;
using ::gaitlab::testing::read;
using ::gaitlab::testing::StartedProgram;
using Clock = std::chrono::steady_clock;

#ifdef GAITLAB_MPIRUN
constexpr const char* kMpirun = GAITLAB_MPIRUN;
#else
constexpr const char* kMpirun = "";  // no MPI: every test skips
#endif

const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";

int rows(const fs::path& log) {
  const std::string t = read(log);
  return std::max(0, static_cast<int>(std::count(t.begin(), t.end(), '\n')) - 1);
}

// config.toml without its threads line: a run records the thread count of rank 0 (or of the
// single process), which does not change what it computes.
std::string config_without_threads(const fs::path& dir) {
  std::istringstream in(read(dir / "config.toml"));
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.rfind("threads = ", 0) != 0) out += line + "\n";
  }
  return out;
}

// The pid of MPI rank `rank` among mpirun's children (Open MPI starts local ranks itself and
// gives each OMPI_COMM_WORLD_RANK), or -1.
int rank_pid(int mpirun, int rank) {
  const std::string wanted = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (!std::all_of(name.begin(), name.end(), ::isdigit)) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string pid, comm, state;
    int parent = 0;
    stat >> pid >> comm >> state >> parent;
    if (parent != mpirun) continue;
    std::istringstream env(read(entry.path() / "environ"));
    for (std::string var; std::getline(env, var, '\0');) {
      if (var == wanted) return std::stoi(name);
    }
  }
  return -1;
}

// Whether process `pid` is running: neither gone nor a zombie its parent has not reaped yet.
bool running(int pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string self, comm, state;
  return static_cast<bool>(stat >> self >> comm >> state) && state != "Z";
}

// Waits until `done()`, for `limit` at most; false if the program ended first or time ran out.
bool wait_until(const StartedProgram& p, const std::function<bool()>& done,
                std::chrono::seconds limit = std::chrono::seconds(120)) {
  const auto deadline = Clock::now() + limit;
  while (Clock::now() < deadline) {
    if (done()) return true;
    if (p.has_ended()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Seconds until the program ends by itself (at most `limit`; then it is killed).
double seconds_to_end(const StartedProgram& p, std::chrono::seconds limit) {
  const auto start = Clock::now();
  wait_until(
      p, [] { return false; }, limit);
  return std::chrono::duration<double>(Clock::now() - start).count();
}

class MpiEvolve : public ::testing::Test {
 protected:
  void SetUp() override {
#ifndef GAITLAB_MPIRUN
    GTEST_SKIP() << "built without MPI (GAITLAB_MPI off): no mpirun evolve to test";
#endif
    // Open MPI 4.1 never frees what MPI_Init allocates, much of it in components it has
    // unloaded by the time LeakSanitizer looks (so no suppression can name them): the sanitizer
    // build checks the programs run here for memory errors, not leaks (evolve_test does).
    const char* asan = std::getenv("ASAN_OPTIONS");
    ::setenv("ASAN_OPTIONS", (std::string(asan ? asan : "") + ":detect_leaks=0").c_str(), 1);
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    root_ = fs::temp_directory_path() / ("gaitlab_mpi_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    config_ = root_ / "tiny.toml";
    std::ofstream(config_) << ::gaitlab::testing::kTinyEvolutionConfig;
  }
  void TearDown() override {
    if (!HasFailure() && !root_.empty()) fs::remove_all(root_);
  }

  // evolve's arguments for the tiny run (or the run of `config`) into `out`.
  std::vector<std::string> run_args(const fs::path& out, std::vector<std::string> extra,
                                    const fs::path& config = {}) const {
    const fs::path& c = config.empty() ? config_ : config;
    std::vector<std::string> a = {"--robot",  kHumanoid, "--backend",  "box2d",      "--config",
                                  c.string(), "--out",   out.string(), "--no-report"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  static std::vector<std::string> evolve(std::vector<std::string> args) {
    args.insert(args.begin(), GAITLAB_EVOLVE);
    return args;
  }
  static std::vector<std::string> mpirun(int ranks, std::vector<std::string> args) {
    // As root (CI): Open MPI refuses root without --allow-run-as-root; 2 cores: oversubscribe.
    std::vector<std::string> a = {kMpirun, "--allow-run-as-root", "--oversubscribe",
                                  "-np",   std::to_string(ranks), GAITLAB_EVOLVE};
    a.insert(a.end(), args.begin(), args.end());
    return a;
  }
  static ProgramResult run(const std::vector<std::string>& argv) {
    return ::gaitlab::testing::run_program(argv);
  }

  // The files two equivalent runs share byte for byte (log.csv without wall_s).
  static void expect_same_run(const fs::path& a, const fs::path& b) {
    for (const char* file :
         {"best.controller.toml", "median.controller.toml", "report.csv", "robot.toml"}) {
      EXPECT_EQ(read(a / file), read(b / file)) << file;
    }
    EXPECT_EQ(log_without_wall(a / "log.csv"), log_without_wall(b / "log.csv"));
    EXPECT_EQ(config_without_threads(a), config_without_threads(b));
    EXPECT_FALSE(read(a / "best.controller.toml").empty());
  }

  // Starts the tiny run on 3 ranks, far longer than the test waits, and waits for 3 of its
  // generations.
  std::unique_ptr<StartedProgram> start_long_run(const fs::path& out,
                                                 std::vector<std::string> extra = {}) {
    extra.insert(extra.end(), {"--generations", "100000", "--threads", "1"});
    auto p = std::make_unique<StartedProgram>(mpirun(3, run_args(out, extra)), root_);
    EXPECT_TRUE(wait_until(*p, [&] { return rows(out / "log.csv") >= 3; }))
        << "the run did not start: " << read(root_ / "stderr");
    return p;
  }

  // Resumes `out` to `generations` with `resume` (an evolve or mpirun command line) and checks
  // that it ends as a run never interrupted.
  void expect_resumes_as_uninterrupted(
      const fs::path& out, int generations,
      const std::function<std::vector<std::string>(std::vector<std::string>)>& resume) {
    const std::string to = std::to_string(generations);
    const ProgramResult resumed =
        run(resume({"--resume", out.string(), "--generations", to, "--no-report"}));
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_NE(resumed.out.find("(resumed)"), std::string::npos) << resumed.out;
    const fs::path whole = root_ / "whole";
    ASSERT_EQ(run(evolve(run_args(whole, {"--generations", to, "--threads", "1"}))).exit_code, 0);
    expect_same_run(whole, out);
    EXPECT_EQ(rows(out / "log.csv"), generations);
  }

  fs::path root_, config_;
};

class MpiEvolveRanks : public MpiEvolve, public ::testing::WithParamInterface<int> {};

TEST_P(MpiEvolveRanks, ThreeGenerationsGiveTheSingleProcessRunFolder) {
  const std::vector<std::string> three = {"--generations", "3", "--threads", "1"};
  const ProgramResult one = run(evolve(run_args(root_ / "one", three)));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const ProgramResult many = run(mpirun(GetParam(), run_args(root_ / "many", three)));
  ASSERT_EQ(many.exit_code, 0) << many.err;
  EXPECT_EQ(many.err, "");
  const std::string processes = GetParam() == 1 ? " process" : " processes";
  EXPECT_NE(many.out.find(", " + std::to_string(GetParam()) + processes + " ("), std::string::npos)
      << many.out;
  expect_same_run(root_ / "one", root_ / "many");
  EXPECT_EQ(read(root_ / "one" / "config.toml"), read(root_ / "many" / "config.toml"));
  EXPECT_EQ(rows(root_ / "many" / "log.csv"), 3);
}

INSTANTIATE_TEST_SUITE_P(Ranks, MpiEvolveRanks, ::testing::Values(1, 2, 3),
                         [](const auto& p) { return "np" + std::to_string(p.param); });

// The paper's config (pool 60), as a user would type it: 3 ranks of all cores each against
// one process of one thread.
TEST_F(MpiEvolve, ThePapersConfigOnThreeRanksEqualsOneThread) {
  const auto paper = [&](const fs::path& out) {
    return std::vector<std::string>{"--robot", kHumanoid,    "--backend",     "box2d",
                                    "--seed",  "7",          "--generations", "3",
                                    "--out",   out.string(), "--no-report"};
  };
  std::vector<std::string> single = paper(root_ / "one");
  single.insert(single.end(), {"--threads", "1"});
  ASSERT_EQ(run(evolve(single)).exit_code, 0);
  const ProgramResult many = run(mpirun(3, paper(root_ / "many")));
  ASSERT_EQ(many.exit_code, 0) << many.err;
  expect_same_run(root_ / "one", root_ / "many");
}

// Take-over episodes ([episode] start_from): the ranks get the controller's bytes with the
// setup, so 2 ranks evolve what one process does, the folder's copy included.
TEST_F(MpiEvolve, TakeOverEpisodesOnTwoRanksEqualOneProcess) {
  fs::copy_file(
      std::string(GAITLAB_SOURCE_DIR) + "/robots/controllers/humanoid/walker-1.controller.toml",
      root_ / "walker.controller.toml");
  std::string text = ::gaitlab::testing::kTinyEvolutionConfig;
  text.replace(text.find("[episode]\n"), 10,
               "[episode]\nstart_from = \"walker.controller.toml\"\nstart_earliest = 0.5\n"
               "start_latest = 1.0\n");
  std::ofstream(config_) << text;
  const std::vector<std::string> three = {"--generations", "3", "--threads", "1"};
  ASSERT_EQ(run(evolve(run_args(root_ / "one", three))).exit_code, 0);
  const ProgramResult many = run(mpirun(2, run_args(root_ / "many", three)));
  ASSERT_EQ(many.exit_code, 0) << many.err;
  expect_same_run(root_ / "one", root_ / "many");
  EXPECT_EQ(read(root_ / "one" / "start_from.controller.toml"),
            read(root_ / "many" / "start_from.controller.toml"));
}

// SIGKILL of a rank: mpirun sees it die and ends the job at once, saying which rank; the
// checkpoints are written whole, so the folder resumes (here without mpirun) to the end of an
// uninterrupted run.
TEST_F(MpiEvolve, AKilledRankEndsTheRunAndItResumes) {
  const fs::path out = root_ / "killed";
  const auto p = start_long_run(out, {"--rank-timeout", "30"});
  const int rank1 = rank_pid(p->pid(), 1);
  ASSERT_GT(rank1, 0);
  ::kill(rank1, SIGKILL);
  EXPECT_LT(seconds_to_end(*p, std::chrono::seconds(60)), 30.0) << "the run did not end";
  const ProgramResult r = p->finish();
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(std::regex_search(r.err, std::regex("process rank 1 .* exited on signal 9")))
      << r.err;
  expect_resumes_as_uninterrupted(out, rows(out / "log.csv") + 2, evolve);
}

// A rank that stops answering (SIGSTOP: alive to mpirun, silent to rank 0) ends the run after
// --rank-timeout with one line naming it and saying how to continue; resumed on 2 ranks, the run
// ends where an uninterrupted one does.
TEST_F(MpiEvolve, AHungRankEndsTheRunWithinTheTimeoutAndItResumes) {
  const fs::path out = root_ / "hung";
  const auto p = start_long_run(out, {"--rank-timeout", "5"});
  const int rank2 = rank_pid(p->pid(), 2);
  ASSERT_GT(rank2, 0);
  ::kill(rank2, SIGSTOP);
  EXPECT_LT(seconds_to_end(*p, std::chrono::seconds(60)), 20.0) << "the run did not end";
  const ProgramResult r = p->finish();
  ASSERT_NE(r.exit_code, 0);
  const std::regex line(
      "(^|\n)evolve: rank 2 \\(on [^)]+\\) sent no results for generation ([0-9]+) within 5 s "
      "\\(--rank-timeout\\): hung, or gone without mpirun noticing; " +
      out.string() +
      " keeps generation ([0-9]+) \\(its checkpoint\\): continue with evolve "
      "--resume " +
      out.string() + ", with any number of processes\n");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.err, m, line)) << r.err;
  EXPECT_EQ(std::stoi(m[3]), std::stoi(m[2]) - 1);
  EXPECT_EQ(rows(out / "log.csv"), std::stoi(m[2]));
  expect_resumes_as_uninterrupted(out, rows(out / "log.csv") + 2,
                                  [](std::vector<std::string> a) { return mpirun(2, a); });
}

// mpirun passes SIGUSR1 on to every rank: rank 0 stops the run after the generation going on,
// as SIGINT does without mpirun (exit 130), and the others end with it.
TEST_F(MpiEvolve, SigusrOneOnMpirunStopsAfterAGeneration) {
  const fs::path out = root_ / "stopped";
  const auto p = start_long_run(out);
  ::kill(p->pid(), SIGUSR1);
  EXPECT_LT(seconds_to_end(*p, std::chrono::seconds(60)), 30.0) << "the run did not stop";
  const ProgramResult r = p->finish();
  EXPECT_EQ(r.exit_code, 130) << r.err;
  const int done = rows(out / "log.csv");
  EXPECT_NE(r.out.find("\nevolve: stopped after generation " + std::to_string(done - 1) +
                       "; continue with --resume\n"),
            std::string::npos)
      << r.out;
  expect_resumes_as_uninterrupted(out, done + 2, evolve);
}

// What rank 0 says when a signal drops generation `g` of the run in `dir` (evolution/run.cc).
std::string interrupted_line(const std::string& by, int g, const fs::path& dir) {
  return "\nevolve: " + by + " in generation " + std::to_string(g) + ", which is dropped; " +
         dir.string() + " keeps generation " + std::to_string(g - 1) + ": continue with --resume\n";
}

// Ctrl-C on mpirun: mpirun sends every rank SIGCONT, a second later SIGTERM, and SIGKILL a second
// after that. The SIGTERM drops the generation going on (the ranks' episodes end within a control
// step): rank 0 says so, the folder keeps the generation before, and resumes to the end of an
// uninterrupted run (a signal between two of these tiny generations stops the run after the
// one just written, as SIGUSR1 does). mpirun's own exit code for a job it ended is 1.
TEST_F(MpiEvolve, CtrlCOnMpirunDropsTheGenerationAndTheFolderResumes) {
  const fs::path out = root_ / "interrupted";
  const auto p = start_long_run(out);
  ::kill(p->pid(), SIGINT);
  EXPECT_LT(seconds_to_end(*p, std::chrono::seconds(60)), 30.0) << "the run did not end";
  const ProgramResult r = p->finish();
  EXPECT_EQ(r.exit_code, 1) << r.err;
  const int done = rows(out / "log.csv");
  const std::string between = "\nevolve: stopped after generation " + std::to_string(done - 1) +
                              "; continue with --resume\n";
  EXPECT_TRUE(r.out.find(interrupted_line("interrupted by SIGTERM", done, out)) !=
                  std::string::npos ||
              r.out.find(between) != std::string::npos)
      << r.out;
  expect_resumes_as_uninterrupted(out, done + 2, evolve);
}

// The same with generations far longer than mpirun's second (100 s episodes that do not end at a
// fall), and that second made 3 (Open MPI's odls_base_sigkill_timeout) so that a slow machine
// cannot blur the two: every rank ends soon after the SIGTERM, by itself, well before the SIGKILL;
// the folder holds its last whole generation, untouched, and no temporary file.
TEST_F(MpiEvolve, CtrlCOnMpirunEndsALongGenerationBeforeTheKill) {
  const fs::path config = root_ / "slow.toml";
  std::string slow = ::gaitlab::testing::kTinyEvolutionConfig;
  slow.replace(slow.find("stand_generations = 3"), 21,
               "stand_generations = 0\nend_on_fall = false");
  slow.replace(slow.find("seconds = 1.5"), 13, "seconds = 100");
  std::ofstream(config) << slow;
  ::setenv("OMPI_MCA_odls_base_sigkill_timeout", "3", 1);
  const fs::path out = root_ / "slow";
  StartedProgram p(mpirun(2, run_args(out, {"--generations", "100000", "--threads", "1"}, config)),
                   root_);
  ::unsetenv("OMPI_MCA_odls_base_sigkill_timeout");
  ASSERT_TRUE(wait_until(p, [&] { return rows(out / "log.csv") >= 1; }))
      << "the run did not start: " << read(root_ / "stderr");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::vector<int> ranks = {rank_pid(p.pid(), 0), rank_pid(p.pid(), 1)};
  ASSERT_GT(std::min(ranks[0], ranks[1]), 0);
  const auto start = Clock::now();
  ::kill(p.pid(), SIGINT);
  while (std::any_of(ranks.begin(), ranks.end(), running) &&
         Clock::now() - start < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_GT(seconds, 3.0) << "mpirun's SIGTERM comes after odls_base_sigkill_timeout";
  EXPECT_LT(seconds, 4.5) << "the ranks did not end soon after the SIGTERM (the SIGKILL: 6 s)";
  const ProgramResult r = p.finish();
  const int done = rows(out / "log.csv");
  EXPECT_NE(r.out.find(interrupted_line("interrupted by SIGTERM", done, out)), std::string::npos)
      << r.out;
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  const ProgramResult again =
      run(evolve({"--resume", out.string(), "--generations", std::to_string(done), "--no-report"}));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("already has " + std::to_string(done) + " of " + std::to_string(done) +
                           " generations; nothing to do"),
            std::string::npos)
      << again.out;
}

// Only rank 0 reads the command line and the files and speaks: its one line, the single
// process's, and not one per rank (what follows it is mpirun's notice of the exit code), and no
// folder.
TEST_F(MpiEvolve, BadInputIsOneLineFromRankZero) {
  const std::vector<std::string> bad = {"--robot",   (root_ / "missing.toml").string(),
                                        "--backend", "box2d",
                                        "--out",     (root_ / "out").string()};
  const ProgramResult single = run(evolve(bad));
  const ProgramResult r = run(mpirun(3, bad));
  EXPECT_EQ(r.exit_code, single.exit_code);
  EXPECT_EQ(r.err.substr(0, single.err.size()), single.err);
  EXPECT_EQ(r.err.find("evolve:", 1), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(root_ / "out"));
}

}  // namespace
}  // namespace gaitlab
