// Parallel evaluation of a population: a ThreadPool whose every worker owns one EpisodeRunner per
// engine it evaluates on (its own Simulation, backend and Controller each). Genome i of
// generation g is scored with the episode seed derive_seed(run seed, kEpisode, g, i) (one
// episode per genome), the same on every engine, so the fitness of every genome, and so the
// whole run, is the same for any number of threads.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "evolution/episode.h"
#include "evolution/optimizer.h"
#include "util/error.h"
#include "util/thread_pool.h"

namespace gaitlab {

// Scores a generation's genomes: on this process's threads (PopulationEvaluator) or spread over
// the processes of an MPI job (evolution/mpi/mpi_evaluator.h). Whichever does it, genome i of
// generation g gets the fitness PopulationEvaluator gives it, bit for bit, so the run does not
// depend on who evaluates.
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  virtual int parameter_count() const = 0;
  // Threads that evaluate in this process (the run records them in config.toml).
  virtual int threads() const = 0;
  // Who evaluates, for the run's first line: "2 threads", "3 processes (4 threads)".
  virtual std::string workers() const;
  // What the evaluation cost beyond the episodes, for the run's last line ("" when nothing).
  virtual std::string exchange_summary() const { return ""; }
  // PopulationEvaluator::evaluate's contract. Throws EvaluationLost when results cannot be had
  // (a process stopped answering).
  virtual std::vector<EpisodeResult> evaluate(std::span<const Genome> genomes, int generation,
                                              Stage stage, int first_index = 0) = 0;
};

// Results of a generation that will not come; the message says whose and why.
class EvaluationLost : public Error {
 public:
  using Error::Error;
};

class PopulationEvaluator : public Evaluator {
 public:
  // Builds one EpisodeRunner per thread (threads = 0: all cores), engine (config.episode's
  // backends, or `backend` when that list is empty) and anchoring (config.episode's, or the
  // world's when that list is empty).
  PopulationEvaluator(const RobotDescription& robot, std::string_view backend,
                      const EvolutionConfig& config, int threads);

  int threads() const override { return pool_.size(); }
  int parameter_count() const override { return runners_.front().front()->parameter_count(); }
  // The engines every genome is scored on.
  const std::vector<std::string>& backends() const { return backends_; }

  // Scores genomes[i] (genome index first_index + i), in parallel: config.episode.episodes
  // episodes each, episode k with index (first_index + i) * episodes + k on the generation's
  // terrain k (evolution/config.h: TerrainConfig, the curriculum), aggregated by their mean or
  // worst fitness (a failed episode fails the genome: -infinity); with several engines, each
  // engine's fitness so made, then their worst or mean (config.episode.backend_aggregate).
  std::vector<EpisodeResult> evaluate(std::span<const Genome> genomes, int generation, Stage stage,
                                      int first_index = 0) override;

  // The terrains of generation g's episodes (built once per generation, shared read-only).
  std::vector<Terrain> terrains(int generation) const;

 private:
  EvolutionConfig config_;
  std::uint64_t seed_;
  EpisodeResult evaluate_on(EpisodeRunner& runner, std::span<const double> genome, int generation,
                            Stage stage, std::uint64_t index,
                            std::span<const Terrain> grounds) const;

  std::vector<std::string> backends_;
  // Per worker, per engine and anchoring (engine-major).
  std::vector<std::vector<std::unique_ptr<EpisodeRunner>>> runners_;
  ThreadPool pool_;
};

}  // namespace gaitlab
