// An evolution run: what the `evolve` program does, as a library function so that tests can
// drive it. A run folder holds
//   config.toml                the resolved config (every value)
//   robot.toml                 the robot file the run was started with, its exact bytes
//   log.csv                    one row per generation:
//                              generation,stage,best,median,mean,worst,evaluations,wall_s
//                              (best/median/mean/worst: the pool's fitness; mean over the finite
//                              ones; evaluations: episodes run so far, cumulative; wall_s: wall
//                              seconds since the run began, over every session)
//   report.csv                 generation,median_genome_fitness,failed
//                              (the per-weight median genome is a new genome, so it is scored
//                              too, with the generation's stage and episode index = pool;
//                              failed: episodes of the generation that blew up the physics)
//   best.controller.toml       the best genome of the last generation
//   median.controller.toml     the per-weight median of that generation's top 15%
//   mean.controller.toml       sep-CMA-ES and OpenAI-ES only: the search distribution's mean
//                              after that generation (Optimizer::mean), the centre of the next
//   checkpoint.bin             evolution/checkpoint.h, after every generation; it also records
//                              the backend, and the robot's name and hash
// (The evolve program adds fitness.*, best.gif and report.html through a RunObserver:
// apps/report/evolve_report.h. They are made from these files and are not among them.)
// Every file is deterministic except the wall_s column of log.csv: two runs with the same
// config, robot, backend and seed (any thread counts, interrupted and resumed or not) give
// byte-identical files once that column is dropped.
//
// So the folder alone is enough to resume: the robot comes from robot.toml, the backend from
// the checkpoint (recorded there only: a resume cannot do without that file anyway, and
// config.toml stays the engine-neutral config it always was), the config from config.toml. A
// robot, backend or config given as well must be the run's (the same robot hash, backend name
// and config hash), or the resume is refused. A folder made before robot.toml existed resumes
// with the robot given, and gets its copy then. A folder with no checkpoint yet (its run was
// killed in the first generation), or none at all, has nothing to resume: --resume starts the
// run, from the options or the folder's robot.toml and config.toml, with --backend given; the
// result is the one a new run gives.
//
// Order of writes: at the start of a session config.toml and robot.toml (a new run), then in a
// generation: controllers, log rows, then the checkpoint (every one atomic: a CSV gets its row
// by being replaced whole). A run killed between them repeats that generation on --resume,
// which first cuts log.csv and report.csv back to the rows before the checkpoint's generation
// (and drops a half-written last line, which only a file from before these writes can have),
// so no row is ever doubled.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <optional>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <vector>

#include "util/error.h"
#include "util/value.h"

namespace gaitlab {

struct EvolutionConfig;
struct RobotDescription;

// Where a run stands, for a RunObserver: the run folder after generation `generation` (the
// last one done, -1 if none) of `generations` in all has been written, checkpoint included.
struct RunProgress {
  const std::filesystem::path& dir;
  const EvolutionConfig& config;  // resolved
  const RobotDescription& robot;
  const std::filesystem::path& robot_file;  // where the robot was read from
  const std::string& backend;
  int generation;
  int generations;
};

// Watches a run as it goes (apps/evolve.cc draws plots and writes a report with one). Called on
// the run's thread after a generation's files are complete, so nothing it does can change what
// the run computes; a std::exception it throws is printed as a warning and the run goes on.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void generation_done(const RunProgress& progress) = 0;
  // The run is over: every generation done (complete), or stopped by RunOptions::stop.
  virtual void run_ended(const RunProgress& progress, bool complete) = 0;
};

class Evaluator;

// What a run evaluates with, as it read it: enough for another process to build the same
// evaluator without reading the run folder.
struct EvaluatorInputs {
  const RobotDescription& robot;
  const std::string& robot_text;  // the robot file's bytes, which `robot` was loaded from
  const std::string& backend;
  const EvolutionConfig& config;  // resolved; threads as given (0: all cores)
};

// Makes the run's evaluator once its inputs are read and checked. The evolve program gives one
// under mpirun (evolution/mpi/mpi_evaluator.h); without one a run evaluates on its own threads.
class EvaluatorFactory {
 public:
  virtual ~EvaluatorFactory() = default;
  virtual std::unique_ptr<Evaluator> make(const EvaluatorInputs& inputs) = 0;
};

// Bad input for a run (flags, files, a checkpoint that does not belong to this run).
class EvolveError : public Error {
 public:
  using Error::Error;
};

struct RunOptions {
  // A new run needs the robot and the backend. A resume takes them, and the config, from the
  // run folder; given anyway, they must be the run's.
  std::optional<std::filesystem::path> robot;
  std::optional<std::string> backend;
  std::optional<std::filesystem::path> config;  // default: the built-in (the paper's) values
  std::filesystem::path out;
  std::optional<int> generations;  // override the config's
  std::optional<int> threads;
  std::optional<std::uint64_t> seed;
  // Override [algorithm] start_from (with the file's absolute path: the resolved config says
  // where the start came from, wherever the run folder goes).
  std::optional<std::filesystem::path> init;
  // Override [terrain] amplitude (the curriculum's maximum; with the default schedule
  // "constant", every generation's) and seed.
  std::optional<double> terrain_amplitude;
  std::optional<std::uint64_t> terrain_seed;
  // Engine options (--engine-option ENGINE.KEY=VALUE, physics/world.h), added to the config's
  // [physics] after its own: part of the run's config, so a resume must give the same or none.
  std::vector<Setting> engine_options;
  bool resume = false;
  bool live = false;                // a terminal: one progress line updated in place with '\r'
  RunObserver* observer = nullptr;  // optional; must outlive run_evolve
  EvaluatorFactory* evaluators = nullptr;  // optional; must outlive run_evolve
  // A stop requested here ends the run after the generation going on, once its files and
  // checkpoint are written (apps/evolve.cc requests it on SIGINT / SIGTERM, under mpirun on
  // SIGUSR1). A signal caught by util/interrupt.h (evolve under mpirun: SIGINT, SIGTERM) drops
  // the generation going on instead, its episodes ending within a control step.
  std::stop_token stop;
};

// Runs (or resumes) the evolution, printing progress on `out`. Returns 0 when every generation
// is done, 130 (the shell's code for SIGINT) when stopped by options.stop or interrupted before
// the last one.
// Throws EvolveError (or the loaders' errors) before writing anything if the inputs are bad, and
// EvolveError when a generation's results are lost (EvaluationLost: its message, and what the
// run folder keeps).
int run_evolve(const RunOptions& options, std::ostream& out);

}  // namespace gaitlab
