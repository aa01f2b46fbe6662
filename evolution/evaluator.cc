#include "evolution/evaluator.h"

#include <algorithm>
#include <limits>

#include "physics/registry.h"
#include "util/random.h"

namespace gaitlab {

std::string Evaluator::workers() const {
  return std::to_string(threads()) + (threads() == 1 ? " thread" : " threads");
}

PopulationEvaluator::PopulationEvaluator(const RobotDescription& robot, std::string_view backend,
                                         const EvolutionConfig& config, int threads)
    : config_(config), seed_(config.seed), pool_(threads) {
  backends_ = config.episode.backends;
  if (backends_.empty()) backends_.emplace_back(backend);
  std::vector<std::optional<bool>> anchorings(config.episode.anchoring.begin(),
                                              config.episode.anchoring.end());
  if (anchorings.empty()) anchorings.emplace_back();  // the world's
  runners_.resize(static_cast<std::size_t>(pool_.size()));
  for (auto& per_worker : runners_) {
    for (const std::string& name : backends_) {
      for (const std::optional<bool> anchoring : anchorings) {
        per_worker.push_back(
            std::make_unique<EpisodeRunner>(robot, make_backend(name), config, anchoring));
      }
    }
  }
}

std::vector<Terrain> PopulationEvaluator::terrains(int generation) const {
  std::vector<Terrain> out;
  for (int k = 0; k < config_.episode.episodes; ++k) {
    out.push_back(generate_terrain(episode_terrain_params(config_, generation, k)));
  }
  return out;
}

// One genome's episodes on one engine, aggregated (mean or worst; a failure fails it).
EpisodeResult PopulationEvaluator::evaluate_on(EpisodeRunner& runner,
                                               std::span<const double> genome, int generation,
                                               Stage stage, std::uint64_t index,
                                               std::span<const Terrain> grounds) const {
  const int episodes = config_.episode.episodes;
  EpisodeResult total;
  total.episodes = episodes;
  total.steps = 0;
  double sum = 0.0;
  double low = std::numeric_limits<double>::infinity();
  for (int k = 0; k < episodes; ++k) {
    const std::uint64_t episode =
        index * static_cast<std::uint64_t>(episodes) + static_cast<std::uint64_t>(k);
    const std::uint64_t seed = derive_seed(seed_, SeedStream::kEpisode, generation, episode);
    const EpisodeResult r = runner.run(genome, stage, seed, grounds[k], generation);
    total.steps += r.steps;
    if (r.failed && !total.failed) {
      total.failed = true;
      total.error = r.error;
    }
    sum += r.fitness;
    low = std::min(low, r.fitness);
  }
  const bool worst = config_.episode.aggregate == Aggregate::kWorst;
  total.fitness = total.failed ? -std::numeric_limits<double>::infinity()
                  : worst      ? low
                               : sum / episodes;
  return total;
}

std::vector<EpisodeResult> PopulationEvaluator::evaluate(std::span<const Genome> genomes,
                                                         int generation, Stage stage,
                                                         int first_index) {
  const std::vector<Terrain> grounds = terrains(generation);
  const bool worst = config_.episode.backend_aggregate == Aggregate::kWorst;
  std::vector<EpisodeResult> results(genomes.size());
  pool_.parallel_for(static_cast<int>(genomes.size()), [&](int worker, int i) {
    const auto index = static_cast<std::uint64_t>(first_index + i);
    const auto& runners = runners_[static_cast<std::size_t>(worker)];
    if (runners.size() == 1) {
      results[i] = evaluate_on(*runners.front(), genomes[i], generation, stage, index, grounds);
      return;
    }
    EpisodeResult total;
    double sum = 0.0;
    double low = std::numeric_limits<double>::infinity();
    for (const auto& runner : runners) {
      const EpisodeResult r = evaluate_on(*runner, genomes[i], generation, stage, index, grounds);
      total.episodes = r.episodes;
      total.steps += r.steps;
      if (r.failed && !total.failed) {
        total.failed = true;
        total.error = r.error;
      }
      sum += r.fitness;
      low = std::min(low, r.fitness);
    }
    total.fitness = total.failed ? -std::numeric_limits<double>::infinity()
                    : worst      ? low
                                 : sum / static_cast<double>(runners.size());
    results[i] = std::move(total);
  });
  return results;
}

}  // namespace gaitlab
