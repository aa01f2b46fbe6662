// The optimizer interface, ask/tell style (as in CMA-ES's and Nevergrad's APIs): the optimizer
// proposes a population of genomes, is told their fitness, and keeps all of its own state,
// which it can write into a checkpoint and restore bit-exactly. Evaluation knows nothing about
// the algorithm. The optimizers: the seed paper's simple algorithm (simple_evolution.h),
// sep-CMA-ES (sep_cmaes.h) and OpenAI-ES (openai_es.h); evolution/config.h makes one from the
// config's [algorithm].
//
// What every one of them promises: each random number comes from a generator seeded by
// derive_seed(run seed, stream, generation, index) (util/random.h), so what genome i of
// generation g is depends neither on the thread count nor on the order of evaluation; tell()
// depends only on the fitness values in ask()'s order; save_state then load_state continues
// bit for bit as if never stopped.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "util/bytes.h"

namespace gaitlab {

// One candidate: the flat list of a controller's weights.
using Genome = std::vector<double>;

// The reports every optimizer gives of the generation it was told last (Optimizer::best,
// best_fitness, median), and their part of its saved state.
class GenerationReport {
 public:
  // From the generation's genomes, their fitness and `order` = rank_order(fitness): the best
  // genome, its fitness (NaN as -infinity), the per-weight median of the top
  // top_count(genomes, median_fraction).
  void update(std::span<const Genome> genomes, std::span<const double> fitness,
              std::span<const int> order, double median_fraction);

  bool valid() const { return valid_; }
  const Genome& best() const { return best_; }
  double best_fitness() const { return best_fitness_; }
  const Genome& median() const { return median_; }

  void save(ByteWriter& out) const;
  // Throws CheckpointError "WHAT: ..." if the reported genomes do not have `dimension` weights.
  void load(ByteReader& in, int dimension, std::string_view what);

 private:
  bool valid_ = false;
  Genome best_;
  double best_fitness_ = 0.0;
  Genome median_;
  std::vector<double> column_;  // scratch for the median
};

class Optimizer {
 public:
  virtual ~Optimizer() = default;

  // The registry name written into checkpoints: "simple".
  virtual std::string_view name() const = 0;
  // Weights per genome.
  virtual int dimension() const = 0;
  // Generations told so far; the generation ask() returns now has this index (0 first).
  virtual int generation() const = 0;

  // The genomes of the current generation, to be evaluated; unchanged until tell().
  virtual const std::vector<Genome>& ask() const = 0;
  // One fitness per genome of ask(), in the same order; higher is better, and -infinity (or
  // NaN, treated as -infinity) marks a failed episode. Ranks them, updates the reports and
  // makes the next generation.
  virtual void tell(std::span<const double> fitness) = 0;

  // The reports, valid after the first tell(): the best genome of the last generation told,
  // its fitness, and the per-weight median of that generation's top genomes. Every optimizer
  // keeps them the same way, in report_ (updated by its tell(), saved with its state).
  bool has_report() const { return report_.valid(); }
  const Genome& best() const { return report_.best(); }
  double best_fitness() const { return report_.best_fitness(); }
  const Genome& median() const { return report_.median(); }
  // The centre of the search distribution, the genome the next generation is sampled around
  // (sep-CMA-ES's mean m, OpenAI-ES's theta), for the optimizers that have one; nullptr for
  // those that do not (simple: a pool has no centre). Valid after the first tell() as well.
  virtual const Genome* mean() const { return nullptr; }

  // Everything needed to continue exactly as if never stopped.
  virtual void save_state(ByteWriter& out) const = 0;
  // Restores what save_state wrote; throws CheckpointError if it does not fit this optimizer.
  virtual void load_state(ByteReader& in) = 0;

 protected:
  GenerationReport report_;
};

// Indices of `fitness` from best to worst: descending fitness, NaN counted as -infinity, ties
// kept in index order (a stable sort), so the ranking is fully determined by the numbers.
std::vector<int> rank_order(std::span<const double> fitness);

// How many genomes are "the top fraction" of a pool: round(fraction * pool), at least 1 and at
// most pool (0.15 of 60 is 9).
int top_count(int pool, double fraction);

// For each weight, the median of that weight over `genomes` (the middle value, or the mean of
// the two middle values for an even count). A new genome, not necessarily one of them.
Genome per_weight_median(std::span<const Genome> genomes);
// The same over genomes[which[0]], genomes[which[1]], ..., into `out` (resized to the genomes'
// length), with `column` as scratch space: no allocation once both have their size.
void per_weight_median(std::span<const Genome> genomes, std::span<const int> which, Genome& out,
                       std::vector<double>& column);

// Throws std::invalid_argument unless `start` is empty (no start genome) or has `dimension`
// weights, all finite.
void check_start(std::span<const double> start, int dimension);

// A saved state's numbers are checked finite as they are loaded (load_state): a forged or
// corrupt checkpoint whose checksum was made to fit would otherwise run a whole generation of
// NaN genomes. Throws CheckpointError "WHAT: weight I is nan".
void check_finite_state(std::span<const double> values, const std::string& what);

}  // namespace gaitlab
