// An evolution run: what the `evolve` program does, as a library function so that tests can
// drive it. A run folder holds
//   config.toml                the resolved config (every value)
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
//   checkpoint.bin             evolution/checkpoint.h, after every generation
// (The evolve program adds fitness.*, best.gif and report.html through a RunObserver:
// apps/report/evolve_report.h. They are made from these files and are not among them.)
// Every file is deterministic except the wall_s column of log.csv: two runs with the same
// config, robot, backend and seed (any thread counts, interrupted and resumed or not) give
// byte-identical files once that column is dropped.
//
// Order of writes in a generation: controllers, log rows, then the checkpoint (all atomic but
// the CSV appends). A run killed between them repeats that generation on --resume, which first
// cuts log.csv and report.csv back to the rows before the checkpoint's generation (and drops a
// half-written last line), so no row is ever doubled.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <stdexcept>
#include <string>

namespace gaitlab {

struct EvolutionConfig;
struct RobotDescription;

// Where a run stands, for a RunObserver: the run folder after generation `generation` (the
// last one done, -1 if none) of `generations` in all has been written, checkpoint included.
struct RunProgress {
  const std::filesystem::path& dir;
  const EvolutionConfig& config;  // resolved
  const RobotDescription& robot;
  const std::filesystem::path& robot_file;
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
  // The run is over: every generation done (complete), or stopped by request_stop().
  virtual void run_ended(const RunProgress& progress, bool complete) = 0;
};

// Bad input for a run (flags, files, a checkpoint that does not belong to this run).
class EvolveError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::filesystem::path robot;
  std::string backend;
  std::optional<std::filesystem::path> config;  // default: the built-in (the paper's) values
  std::filesystem::path out;
  std::optional<int> generations;  // override the config's
  std::optional<int> threads;
  std::optional<std::uint64_t> seed;
  // Override [terrain] amplitude (the curriculum's maximum; with the default schedule
  // "constant", every generation's) and seed.
  std::optional<double> terrain_amplitude;
  std::optional<std::uint64_t> terrain_seed;
  bool resume = false;
  bool live = false;                // a terminal: one progress line updated in place with '\r'
  RunObserver* observer = nullptr;  // optional; must outlive run_evolve
};

// Runs (or resumes) the evolution, printing progress on `out`. Returns 0 when every generation
// is done, 130 when stopped by request_stop() (SIGINT) after a generation and its checkpoint.
// Throws EvolveError (or the loaders' errors) before writing anything if the inputs are bad.
int run_evolve(const RunOptions& options, std::ostream& out);

// SIGINT / SIGTERM: the first asks the run to stop after the current generation; a second one
// kills the process as usual.
void install_stop_handler();
void request_stop();
bool stop_requested();
void clear_stop_request();

}  // namespace gaitlab
