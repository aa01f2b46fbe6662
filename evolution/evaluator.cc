#include "evolution/evaluator.h"

#include "evolution/random.h"

namespace gaitlab {

PopulationEvaluator::PopulationEvaluator(const RobotDescription& robot, std::string_view backend,
                                         const EvolutionConfig& config, int threads)
    : seed_(config.seed), pool_(threads) {
  for (int w = 0; w < pool_.size(); ++w) {
    runners_.push_back(std::make_unique<EpisodeRunner>(robot, backend, config));
  }
}

std::vector<EpisodeResult> PopulationEvaluator::evaluate(std::span<const Genome> genomes,
                                                         int generation, Stage stage,
                                                         int first_index) {
  std::vector<EpisodeResult> results(genomes.size());
  pool_.parallel_for(static_cast<int>(genomes.size()), [&](int worker, int i) {
    const std::uint64_t seed =
        derive_seed(seed_, SeedStream::kEpisode, generation, first_index + i);
    results[i] = runners_[worker]->run(genomes[i], stage, seed);
  });
  return results;
}

}  // namespace gaitlab
