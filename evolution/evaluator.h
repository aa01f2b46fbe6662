// Parallel evaluation of a population: a ThreadPool whose every worker owns an EpisodeRunner
// (its own Simulation, backend and Controller). Genome i of generation g is scored with the
// episode seed derive_seed(run seed, kEpisode, g, i), so the fitness of every genome, and so the
// whole run, is the same for any number of threads.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "evolution/episode.h"
#include "evolution/optimizer.h"
#include "evolution/thread_pool.h"

namespace gaitlab {

class PopulationEvaluator {
 public:
  // Builds one EpisodeRunner per thread (threads = 0: all cores).
  PopulationEvaluator(const RobotDescription& robot, std::string_view backend,
                      const EvolutionConfig& config, int threads);

  int threads() const { return pool_.size(); }
  int parameter_count() const { return runners_.front()->parameter_count(); }

  // Scores genomes[i] with episode index first_index + i, in parallel.
  std::vector<EpisodeResult> evaluate(std::span<const Genome> genomes, int generation, Stage stage,
                                      int first_index = 0);

 private:
  std::uint64_t seed_;
  std::vector<std::unique_ptr<EpisodeRunner>> runners_;
  ThreadPool pool_;
};

}  // namespace gaitlab
