// run_evolve in its parts: the inputs read and checked (run_inputs.h), the run folder set up
// and written (run_folder.h), the progress line (run_progress.h); here the generation loop,
// what one generation does, the checkpoint and the run's own messages.
#include "evolution/run.h"

#include <chrono>
#include <memory>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "control/controller_file.h"
#include "evolution/checkpoint.h"
#include "evolution/config.h"
#include "evolution/evaluator.h"
#include "evolution/run_folder.h"
#include "evolution/run_inputs.h"
#include "evolution/run_progress.h"
#include "evolution/start_genome.h"
#include "util/format.h"
#include "util/interrupt.h"

namespace gaitlab {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// A new run's start genome ([algorithm] start_from, relative to the config file's folder). A
// resumed run restores its optimizer from the checkpoint and does not read the file again.
Genome start_genome(const RunInputs& in) {
  if (in.checkpoint) return {};
  const fs::path config_dir = in.config_file ? in.config_file->parent_path() : fs::path();
  return read_start_genome(in.config.algorithm, in.config.network, config_dir, in.robot);
}

// The run's evaluator: the factory's, or this process's threads.
std::unique_ptr<Evaluator> make_evaluator(const RunInputs& in, const RunOptions& options) {
  if (options.evaluators == nullptr) {
    return std::make_unique<PopulationEvaluator>(in.robot, in.backend, in.config,
                                                 in.config.threads);
  }
  const std::string robot_text = in.robot_copy ? *in.robot_copy : read_file(in.robot_file);
  return options.evaluators->make({in.robot, robot_text, in.backend, in.config});
}

// One generation evolved: its log record and its per-weight median genome.
struct Generation {
  GenerationRecord record{};
  Genome median;
};

class EvolutionRun {
 public:
  EvolutionRun(RunInputs inputs, const RunOptions& options, Clock::time_point session_start,
               std::ostream& out);

  int run();

 private:
  void restore(const Checkpoint& checkpoint);
  Generation evolve(int generation);
  EvolveError lost(const EvaluationLost& e, int generation);
  void write(Generation& generation);
  void save_controller(const fs::path& path, const Genome& weights) const;
  void save_checkpoint(int next_generation, double wall_s) const;
  void notify(int done, std::optional<bool> complete);
  void print_start() const;
  int nothing_to_do();
  int stopped(int generation);
  int interrupted_in(const InterruptedError& e, int generation);
  int done();
  // What generation g's episodes run on, for the progress line.
  ProgressLine::Conditions conditions(int g) const;

  const RunOptions& options_;
  const Clock::time_point session_start_;
  std::ostream& out_;
  RunInputs in_;
  const ControllerSpec spec_;
  const std::unique_ptr<Evaluator> evaluator_;
  const std::unique_ptr<Optimizer> optimizer_;
  std::uint64_t evaluations_ = 0;  // episodes so far, every session
  std::uint64_t failures_ = 0;     // of them, blown up
  double wall_before_ = 0.0;       // seconds of the sessions before this one
  int first_ = 0;                  // the first generation of this session
  const int total_;
  int pool_ = 0;
  ProgressLine progress_;
  const double world_anchor_max_force_;  // the run's world's, before any schedule
};

EvolutionRun::EvolutionRun(RunInputs inputs, const RunOptions& options,
                           Clock::time_point session_start, std::ostream& out)
    : options_(options),
      session_start_(session_start),
      out_(out),
      in_(std::move(inputs)),
      spec_(in_.config.network),
      evaluator_(make_evaluator(in_, options)),
      optimizer_(make_optimizer(in_.config.algorithm, evaluator_->parameter_count(),
                                in_.config.seed, start_genome(in_))),
      total_(in_.config.generations),
      progress_(out, options.live, total_),
      world_anchor_max_force_(world_settings(in_.config, in_.robot).anchoring.max_force) {
  in_.config.threads = evaluator_->threads();
  if (in_.checkpoint) restore(*in_.checkpoint);
  first_ = optimizer_->generation();
  pool_ = static_cast<int>(optimizer_->ask().size());
}

// The optimizer and the counters where the checkpoint left them.
void EvolutionRun::restore(const Checkpoint& checkpoint) {
  const fs::path path = in_.folder.checkpoint();
  if (checkpoint.optimizer != optimizer_->name()) {
    throw EvolveError(path.string() + ": holds optimizer " +
                      quote_for_message(checkpoint.optimizer) + ", the config asks for '" +
                      std::string(optimizer_->name()) + "'");
  }
  ByteReader state(checkpoint.optimizer_state);
  try {
    optimizer_->load_state(state);
  } catch (const CheckpointError& e) {
    throw CheckpointError(path.string() + ": " + e.what());
  }
  if (optimizer_->generation() != checkpoint.next_generation) {
    throw CheckpointError(path.string() +
                          ": the optimizer state and the header disagree on the generation");
  }
  evaluations_ = checkpoint.evaluations;
  failures_ = checkpoint.failures;
  wall_before_ = checkpoint.wall_s;
}

ProgressLine::Conditions EvolutionRun::conditions(int g) const {
  ProgressLine::Conditions c{terrain_amplitude(in_.config.terrain, g), std::nullopt};
  if (!in_.config.episode.anchor_force_schedule.empty()) {
    c.anchor_force = anchor_max_force(in_.config.episode, g, world_anchor_max_force_);
  }
  return c;
}

int EvolutionRun::run() {
  in_.folder.set_up(first_, in_.checkpoint.has_value(), to_toml(in_.config), in_.robot_copy,
                    in_.config.episode.start_from_text);
  if (first_ >= total_) return nothing_to_do();
  print_start();
  for (int g = first_; g < total_; ++g) {
    const auto start = Clock::now();
    Generation generation;
    try {
      generation = evolve(g);
    } catch (const EvaluationLost& e) {
      throw lost(e, g);
    } catch (const InterruptedError& e) {
      return interrupted_in(e, g);
    }
    write(generation);
    progress_.show(generation.record, seconds_since(start), pool_ + 1, conditions(g));
    notify(g, std::nullopt);
    if ((options_.stop.stop_requested() || interrupted()) && g + 1 < total_) return stopped(g);
  }
  return done();
}

// Scores the pool, tells the optimizer, and scores the per-weight median genome too (as
// genome index `pool`).
Generation EvolutionRun::evolve(int g) {
  const Stage stage = stage_for_generation(in_.config.fitness, g);
  const std::vector<EpisodeResult> results = evaluator_->evaluate(optimizer_->ask(), g, stage);
  std::vector<double> fitness(results.size());
  int failed = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    fitness[i] = results[i].fitness;
    failed += results[i].failed ? 1 : 0;
  }
  optimizer_->tell(fitness);
  Generation generation{.median = optimizer_->median()};
  const EpisodeResult median =
      evaluator_->evaluate(std::span<const Genome>(&generation.median, 1), g, stage, pool_).front();
  failed += median.failed ? 1 : 0;
  evaluations_ += static_cast<std::uint64_t>(results.size() + 1) *
                  static_cast<std::uint64_t>(in_.config.episode.episodes);
  failures_ += failed;
  generation.record = {.generation = g,
                       .stage = stage,
                       .stats = pool_stats(fitness),
                       .median_genome_fitness = median.fitness,
                       .failed = failed,
                       .evaluations = evaluations_};
  return generation;
}

// Generation g's results will not come: the run ends, and says what its folder keeps (the
// checkpoints are written whole, so it holds generation g - 1 at most, complete).
EvolveError EvolutionRun::lost(const EvaluationLost& e, int g) {
  progress_.break_line();
  const std::string dir = in_.folder.dir().string();
  if (g == 0) {
    return EvolveError(std::string(e.what()) +
                       "; no generation was complete, so the run folder holds no checkpoint: "
                       "start the run again");
  }
  return EvolveError(std::string(e.what()) + "; " + dir + " keeps generation " +
                     std::to_string(g - 1) + " (its checkpoint): continue with evolve --resume " +
                     dir + ", with any number of processes");
}

// The generation's files in their order (evolution/run.h): controllers, log rows, checkpoint.
void EvolutionRun::write(Generation& generation) {
  save_controller(in_.folder.dir() / "best.controller.toml", optimizer_->best());
  save_controller(in_.folder.dir() / "median.controller.toml", generation.median);
  if (const Genome* mean = optimizer_->mean()) {
    save_controller(in_.folder.dir() / "mean.controller.toml", *mean);
  }
  generation.record.wall_s = wall_before_ + seconds_since(session_start_);
  in_.folder.append(generation.record);
  save_checkpoint(generation.record.generation + 1, generation.record.wall_s);
}

void EvolutionRun::save_controller(const fs::path& path, const Genome& weights) const {
  ControllerFile file;
  file.spec = spec_;
  file.robot_name = in_.robot.name;
  file.robot_hash = in_.robot.hash;
  file.joint_layout = joint_layout(in_.robot);
  file.weights = weights;
  gaitlab::save_controller(path, file);
}

void EvolutionRun::save_checkpoint(int next_generation, double wall_s) const {
  Checkpoint c;
  c.config_hash = config_hash(in_.config);
  c.robot_name = in_.robot.name;
  c.robot_hash = in_.robot.hash;
  c.backend = in_.backend;
  c.seed = in_.config.seed;
  c.next_generation = next_generation;
  c.evaluations = evaluations_;
  c.failures = failures_;
  c.wall_s = wall_s;
  c.optimizer = std::string(optimizer_->name());
  ByteWriter state;
  optimizer_->save_state(state);
  c.optimizer_state = state.take();
  write_checkpoint(in_.folder.checkpoint(), c);
}

// The observer (plots, report) sees the run only after a generation is complete; its failures
// are warnings.
void EvolutionRun::notify(int done, std::optional<bool> complete) {
  if (options_.observer == nullptr) return;
  const RunProgress progress{in_.folder.dir(), in_.config, in_.robot, in_.robot_file,
                             in_.backend,      done,       total_};
  try {
    if (complete) {
      options_.observer->run_ended(progress, *complete);
    } else {
      options_.observer->generation_done(progress);
    }
  } catch (const std::exception& e) {
    progress_.break_line();
    out_ << "evolve: warning: " << e.what() << "\n" << std::flush;
  }
}

void EvolutionRun::print_start() const {
  out_ << "evolve: " << in_.robot.name << " on " << in_.backend << ", pool " << pool_ << ", "
       << optimizer_->dimension() << " weights, " << evaluator_->workers() << ", generations "
       << first_ << ".." << total_ - 1 << (in_.checkpoint ? " (resumed)" : "") << ", into "
       << in_.folder.dir().string() << "\n";
  out_.flush();
}

int EvolutionRun::nothing_to_do() {
  out_ << "evolve: " << in_.folder.dir().string() << " already has " << first_ << " of " << total_
       << " generations; nothing to do\n";
  notify(first_ - 1, true);
  return 0;
}

int EvolutionRun::stopped(int generation) {
  progress_.break_line();
  out_ << "evolve: stopped after generation " << generation << "; continue with --resume\n"
       << std::flush;
  notify(generation, false);
  return 130;
}

// A signal that cannot wait for the generation's end (under mpirun, which kills every process a
// second after its SIGTERM): the generation going on is dropped, and the folder keeps the one
// before it, whole, as its checkpoint says.
int EvolutionRun::interrupted_in(const InterruptedError& e, int generation) {
  progress_.break_line();
  const std::string dir = in_.folder.dir().string();
  out_ << "evolve: " << e.what() << " in generation " << generation << ", which is dropped; "
       << (generation == 0 ? dir + " has no generation yet: --resume starts it\n"
                           : dir + " keeps generation " + std::to_string(generation - 1) +
                                 ": continue with --resume\n")
       << std::flush;
  if (generation > 0) notify(generation - 1, false);
  return 130;
}

int EvolutionRun::done() {
  progress_.break_line();
  out_ << "evolve: done, " << total_ << " generations, " << evaluations_ << " episodes ("
       << failures_ << " blew up the physics); best " << short_number(optimizer_->best_fitness())
       << "; results in " << in_.folder.dir().string() << "\n";
  if (const std::string summary = evaluator_->exchange_summary(); !summary.empty()) {
    out_ << "evolve: " << summary << "\n";
  }
  notify(total_ - 1, true);
  return 0;
}

}  // namespace

int run_evolve(const RunOptions& options, std::ostream& out) {
  const auto session_start = Clock::now();
  // Everything is read and checked before anything is written.
  EvolutionRun run(read_run_inputs(options), options, session_start, out);
  return run.run();
}

}  // namespace gaitlab
