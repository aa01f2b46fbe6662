// evolve: evolves a controller for a robot (evolution/run.h says what the run folder holds).
//   evolve --robot FILE --backend NAME [--config FILE] --out DIR [--generations N]
//          [--threads N] [--seed S] [--init FILE] [--terrain-amplitude M] [--terrain-seed S]
//          [--plot-every N] [--gif-seconds T] [--no-report]
//   evolve --resume DIR [--generations N] [--threads N] [...]   (or --out DIR --resume)
//   mpirun -np N evolve ...   (the same run spread over N processes: evolution/mpi/)
// Besides the run's files it shows its work (apps/report/evolve_report.h): a fitness plot
// refreshed every few generations, a GIF of the best controller and report.html.
#include <semaphore.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <stop_token>
#include <string_view>
#include <thread>

#include "apps/cli.h"
#include "apps/report/evolve_report.h"
#include "apps/viz/frame.h"
#include "evolution/config.h"
#ifdef GAITLAB_MPI
#include "evolution/mpi/mpi_evaluator.h"
#endif
#include "evolution/run.h"
#include "physics/world.h"
#include "util/interrupt.h"
#include "util/thread_pool.h"

namespace {

// Without mpirun SIGINT and SIGTERM ask the run to stop after the generation going on
// (RunOptions::stop). Under mpirun, which answers them by sending every rank SIGTERM and SIGKILL
// a second later (too soon to finish a generation), they interrupt it instead (util/interrupt.h:
// its episodes end within a control step, the generation is dropped and the folder keeps the
// one before), and SIGUSR1, which mpirun passes on to every rank, stops after the generation.
// A signal handler may call only async-signal-safe functions, and std::stop_source::request_stop
// is not one, so the handler posts a POSIX semaphore (sem_post is one) and a thread of the
// program's own makes the request. The handler also puts the signals back to their default
// action, so that a second one ends the process at once, as if there were no handler.
sem_t g_stop_signalled;  // never destroyed: a late handler may still post it
constexpr int kMaxStopSignals = 2;
int g_stop_signals[kMaxStopSignals];  // the signals handled, 0 for none

extern "C" void on_stop_signal(int) {
  for (const int signal : g_stop_signals) {
    if (signal != 0) std::signal(signal, SIG_DFL);
  }
  ::sem_post(&g_stop_signalled);
}

// One per process, while the run goes on.
class StopOnSignal {
 public:
  explicit StopOnSignal(bool under_mpirun) {
    if (under_mpirun) {
      interrupts_.emplace();
      g_stop_signals[0] = SIGUSR1;
    } else {
      g_stop_signals[0] = SIGINT;
      g_stop_signals[1] = SIGTERM;
    }
    ::sem_init(&g_stop_signalled, 0, 0);
    watcher_ = std::thread([this] { watch(); });
    for (const int signal : g_stop_signals) {
      if (signal != 0) std::signal(signal, on_stop_signal);
    }
  }
  ~StopOnSignal() {
    for (const int signal : g_stop_signals) {
      if (signal != 0) std::signal(signal, SIG_DFL);
    }
    ended_ = true;
    ::sem_post(&g_stop_signalled);
    watcher_.join();
  }
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  std::stop_token token() const { return source_.get_token(); }

 private:
  void watch() {
    while (::sem_wait(&g_stop_signalled) != 0 && errno == EINTR) {
    }
    if (!ended_) source_.request_stop();
  }

  std::optional<gaitlab::CatchInterrupts> interrupts_;
  std::stop_source source_;
  std::atomic<bool> ended_{false};
  std::thread watcher_;
};

// The command line, as parsed; RunOptions is made from it once it is complete.
struct Flags {
  std::string robot, backend, config, out, resume_dir, init;
  int generations = -1, threads = -1;
  double rank_timeout_s = 600.0;
  std::uint64_t seed = 0;
  gaitlab::TerrainParams terrain;
  std::vector<std::string> engine_options;
  gaitlab::report::ReporterOptions report;
  bool no_report = false;
  bool help_config = false;
  CLI::Option *robot_opt = nullptr, *backend_opt = nullptr, *config_opt = nullptr,
              *out_opt = nullptr, *generations_opt = nullptr, *threads_opt = nullptr,
              *seed_opt = nullptr, *init_opt = nullptr, *resume_opt = nullptr;
};

void add_run_options(CLI::App& app, Flags& f) {
  f.robot_opt = app.add_option("--robot", f.robot, "Robot file (TOML); --resume: the run's")
                    ->check(CLI::ExistingFile);
  f.backend_opt = gaitlab::add_backend_option(app, f.backend, false)->required(false);
  f.backend_opt->description(f.backend_opt->get_description() + "; --resume: the run's");
  f.config_opt = app.add_option("--config", f.config,
                                "Evolution config (TOML); default: the paper's values "
                                "(--resume: the run's)")
                     ->check(CLI::ExistingFile);
  f.out_opt = app.add_option("--out", f.out, "Run folder")->check(gaitlab::writable_folder());
  f.generations_opt = app.add_option("--generations", f.generations,
                                     "Generations in all, at most 1e6 (overrides the config)")
                          ->check(gaitlab::number_in(0, gaitlab::kMaxGenerations));
  f.threads_opt = app.add_option("--threads", f.threads,
                                 "Worker threads, at most 256; 0 = all cores (overrides the "
                                 "config)")
                      ->check(gaitlab::number_in(0, gaitlab::kMaxThreads));
  f.seed_opt = app.add_option("--seed", f.seed, "Run seed (overrides the config)");
  f.init_opt = app.add_option("--init", f.init,
                              "Start from this controller file's weights (sets [algorithm] "
                              "start_from): an evolved, shipped or imitated (search) controller "
                              "of the config's network")
                   ->check(CLI::ExistingFile);
  app.add_option("--rank-timeout", f.rank_timeout_s,
                 "Under mpirun: seconds rank 0 waits for a generation's results from the other "
                 "ranks before it ends the run, naming them (default 600)")
      ->check(gaitlab::number_in(1.0, 1e6));
  gaitlab::add_terrain_options(app, f.terrain);
  gaitlab::add_engine_options(app, f.engine_options);
  f.resume_opt = app.add_option("--resume", f.resume_dir,
                                "Continue the run in DIR (or --out) from its checkpoint, "
                                "with its robot, backend and config")
                     ->expected(0, 1)
                     ->type_name("[DIR]")
                     ->check(gaitlab::writable_folder());
}

void add_report_options(CLI::App& app, Flags& f) {
  app.add_option("--plot-every", f.report.plot_every,
                 "Redraw fitness.svg/.png and report.html every N generations (default 5; 0: "
                 "only at the end)")
      ->check(gaitlab::number_in(0, gaitlab::kMaxGenerations));
  app.add_option("--gif-seconds", f.report.gif_seconds,
                 "Length of best.gif, the best controller walking, made at the end (default "
                 "10; 0: none)")
      ->check(gaitlab::number_in(0.0, 600.0));
  app.add_flag("--no-report", f.no_report,
               "No fitness plot, GIF or report.html (only the run's own files)");
  app.add_flag("--help-config", f.help_config,
               "Print every key of the evolution config with its default, limits and meaning, "
               "and exit");
}

// What is required depends on --resume: a new run needs --robot, --backend and --out (checked
// in that order, as CLI11 did when they were marked required), a resume one run folder:
// --resume DIR (which becomes --out) or --out.
void check_required(Flags& f) {
  if (f.help_config) return;
  const bool resume = f.resume_opt->count() > 0;
  if (!resume && !*f.robot_opt) throw CLI::RequiredError("--robot");
  if (!resume && !*f.backend_opt) throw CLI::RequiredError("--backend");
  gaitlab::resolve_run_folder(resume, *f.out_opt, f.resume_dir, f.out);
}

// Under mpirun rank 0's stdout is a pseudo-terminal of Open MPI's, whatever mpirun's own is (a
// file, a pipe), so the progress line is never updated in place there.
gaitlab::RunOptions run_options(const CLI::App& app, const Flags& f, bool under_mpirun) {
  gaitlab::RunOptions options;
  if (*f.robot_opt) options.robot = f.robot;
  if (*f.backend_opt) options.backend = f.backend;
  options.out = f.out;
  if (*f.config_opt) options.config = f.config;
  if (*f.generations_opt) options.generations = f.generations;
  if (*f.threads_opt) options.threads = f.threads;
  if (*f.seed_opt) options.seed = f.seed;
  if (*f.init_opt) options.init = f.init;
  if (app.count("--terrain-amplitude") > 0) options.terrain_amplitude = f.terrain.amplitude;
  if (app.count("--terrain-seed") > 0) options.terrain_seed = f.terrain.seed;
  for (const std::string& text : f.engine_options) {
    options.engine_options.push_back(gaitlab::engine_option_argument(text, "--engine-option"));
  }
  options.resume = f.resume_opt->count() > 0;
  options.live = !under_mpirun && ::isatty(STDOUT_FILENO) != 0;
  return options;
}

#ifdef GAITLAB_MPI
constexpr const char* kMpiHelp =
    "mpirun -np N evolve ... spreads the episodes over N processes and machines with the same "
    "flags, folder and results; rank 0 writes the folder, --threads is per process. Ctrl-C on "
    "mpirun stops it at once (mpirun ends every process a second later), dropping the generation "
    "going on: --resume continues from the one before; kill -USR1 on mpirun stops it after the "
    "generation.";
#else
constexpr const char* kMpiHelp =
    "This build has no MPI: mpirun -np N evolve needs one made with libopenmpi-dev installed.";
#endif

// Whether mpirun (or srun) started this process: Open MPI's mpirun sets OMPI_COMM_WORLD_SIZE,
// srun and other launchers PMIx's or PMI's variables.
bool launched_by_mpirun() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(name) != nullptr) return true;
  }
  return false;
}

#ifdef GAITLAB_MPI
// A rank other than 0 of an mpirun job: it serves rank 0 until the run is over. It reads no
// flag (rank 0 sends what the run needs) and prints nothing (rank 0 reports its errors).
// The signals that stop a run go to every rank: SIGUSR1 (passed on by mpirun) is rank 0's to act
// on, after the generation; SIGTERM (mpirun's answer to Ctrl-C) ends the block going on within a
// control step, and the rank tells rank 0, which drops the generation.
int serve_rank_zero(gaitlab::mpi::Session& mpi) {
  std::signal(SIGUSR1, SIG_IGN);
  const gaitlab::CatchInterrupts interrupts;
  return mpi.end(gaitlab::mpi::serve(mpi));
}
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef GAITLAB_MPI
  // Without mpirun evolve never starts MPI: it is the single-process program.
  std::optional<gaitlab::mpi::Session> mpi;
  if (launched_by_mpirun()) {
    mpi.emplace(argc, argv);
    if (mpi->rank() != 0) return serve_rank_zero(*mpi);
  }
  const bool under_mpirun = mpi.has_value();
#else
  // Each rank would run the whole evolution into the same folder: refused, said once.
  if (launched_by_mpirun()) {
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    if (rank == nullptr || std::string_view(rank) == "0") {
      std::cerr << "evolve: this build has no MPI (GAITLAB_MPI off): run it without mpirun, or "
                   "install libopenmpi-dev and build again\n";
    }
    return 1;
  }
  const bool under_mpirun = false;
#endif
  CLI::App app(
      "Evolves a neural-network controller for a robot (the seed paper's staged "
      "evolution), writing config, log, controllers and checkpoints into --out.",
      "evolve");
  app.footer(
      "A new run needs --robot, --backend and --out. A run folder is enough to resume it: "
      "evolve --resume DIR (or --out DIR --resume) takes the robot (DIR/robot.toml), the "
      "backend (DIR/checkpoint.bin) and the config (DIR/config.toml) from it; --generations and "
      "--threads may change. --robot, --backend, --config, --seed and --terrain-* given with "
      "--resume must be the run's, and can be left out. --engine-option adds to the config's "
      "[physics]. Every config key with its default: evolve --help-config. A folder made before "
      "run folders kept robot.toml resumes with --robot given. A folder with no checkpoint yet "
      "(killed in its first generation), or none at all, starts the run: give --backend (and "
      "--robot and --config when the folder lacks them). " +
      std::string(kMpiHelp));
  Flags flags;
  add_run_options(app, flags);
  add_report_options(app, flags);
  app.final_callback([&] { check_required(flags); });

  int code = 0;
  const int rc = gaitlab::run_program(app, argc, argv, [&] {
    if (flags.help_config) {
      std::cout << gaitlab::describe_config();
      return;
    }
    gaitlab::RunOptions options = run_options(app, flags, under_mpirun);
    const StopOnSignal stop_on_signal(under_mpirun);
    options.stop = stop_on_signal.token();
#ifdef GAITLAB_MPI
    std::optional<gaitlab::mpi::MpiEvaluatorFactory> ranks;
    if (mpi) {
      ranks.emplace(*mpi, std::chrono::duration<double>(flags.rank_timeout_s));
      options.evaluators = &*ranks;
    }
#endif
    std::optional<gaitlab::report::EvolveReporter> reporter;
    if (!flags.no_report) {
      reporter.emplace(flags.report, std::cerr);
      options.observer = &*reporter;
    }
    code = gaitlab::run_evolve(options, std::cout);
  });
  gaitlab::release_drawing_caches();
  const int result = rc != 0 ? rc : code;
#ifdef GAITLAB_MPI
  if (mpi) return mpi->end(result);
#endif
  return result;
}
