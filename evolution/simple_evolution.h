// The seed paper's "simple evolution algorithm", exactly as the paper gives it:
//   - a pool of 60 genomes, initially N(0, init_sigma) in every weight;
//   - after evaluation the pool is ranked (best first, see rank_order);
//   - the best 20 replace the worst 20: the genome ranked pool-elite+r is overwritten by a copy
//     of the genome ranked r, for r = 0..elite-1 (so rank 40 <- rank 0, ..., 59 <- 19);
//   - then the lowest-ranked 50 (ranks pool-mutated..pool-1, which include all the clones) get
//     N(0, sigma) added to every weight; the top pool-mutated (10) are carried over untouched.
// The next generation is stored in rank order: index i of the new pool is rank i.
//
// Optional uniform crossover (the paper's "sexually combined genomes"): each clone slot
// pool-elite+r is instead a child of two parents, parent A = the elite genome ranked r (the one
// it would have been a copy of) and parent B = another elite genome (rank 0..elite-1, not r)
// chosen uniformly at random; each weight is A's or B's with probability 1/2. The child is then
// mutated like every genome of the lowest 50. With elite = 1 there is no partner: a plain copy.
//
// A start genome (`[algorithm] start_from`, a controller file) replaces the zero of the initial
// pool: genome 0 is the start genome itself, genome i > 0 the start genome plus
// N(0, init_sigma) in every weight, so the pool begins around it with the start kept intact.
//
// Randomness: the noise (and crossover choices) of new-pool index i made at generation g come
// from std::mt19937_64(derive_seed(seed, kMutation, g, i)); initial genome i from
// derive_seed(seed, kInitial, 0, i). Nothing else is random, so the optimizer's "RNG state" is
// the run seed and the generation count, and the result is independent of evaluation order.
#pragma once

#include <cstdint>

#include "evolution/optimizer.h"

namespace gaitlab {

struct SimpleEvolutionParams {
  int pool = 60;        // genomes per generation
  int elite = 20;       // the best `elite` are copied over the worst `elite`
  int mutated = 50;     // the lowest-ranked `mutated` (clones included) get noise
  double sigma = 0.05;  // standard deviation of the mutation noise, per weight
  // Standard deviation of the initial weights (gaitlab's choice; the paper gives none). 0.1
  // keeps a random 26-74-26 sigmoid network's outputs near 0.5, which actuation maps to a
  // spring holding the start pose: the best of 60 random genomes stood 10 s of 10 (0.5: 1.2 s,
  // its outputs spread over (0.1, 0.9), i.e. random postures and stiffnesses).
  double init_sigma = 0.1;
  bool crossover = false;         // clones become uniform-crossover children (see above)
  double median_fraction = 0.15;  // the reported median is over the top 15%
};

// Throws std::invalid_argument naming the field if the parameters cannot work
// (pool >= 2, 1 <= elite <= pool / 2, 0 <= mutated <= pool, sigma >= 0, 0 < fraction <= 1).
void validate(const SimpleEvolutionParams& params);

class SimpleEvolution final : public Optimizer {
 public:
  // `start`: the start genome (dimension weights), or empty for none.
  SimpleEvolution(const SimpleEvolutionParams& params, int dimension, std::uint64_t seed,
                  std::span<const double> start = {});

  std::string_view name() const override { return "simple"; }
  int dimension() const override { return dimension_; }
  int generation() const override { return generation_; }
  const std::vector<Genome>& ask() const override { return population_; }
  void tell(std::span<const double> fitness) override;
  void save_state(ByteWriter& out) const override;
  void load_state(ByteReader& in) override;

  const SimpleEvolutionParams& params() const { return params_; }

 private:
  SimpleEvolutionParams params_;
  int dimension_ = 0;
  std::uint64_t seed_ = 0;
  int generation_ = 0;
  std::vector<Genome> population_;
};

}  // namespace gaitlab
