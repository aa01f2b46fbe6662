// OpenAI-ES (Salimans, Ho, Chen, Sidor, Sutskever 2017, "Evolution Strategies as a Scalable
// Alternative to Reinforcement Learning"): a mean theta, perturbed by Gaussian noise of a fixed
// standard deviation sigma, moved along a Monte Carlo estimate of the gradient of the expected
// fitness, with Adam. As the paper does it (its Algorithm 1 and its code,
// openai/evolution-strategies-starter):
//   - antithetic (mirrored) sampling: pair j of generation g is theta + sigma eps_j (sample 2j)
//     and theta - sigma eps_j (sample 2j + 1), eps_j ~ N(0, I) from
//     std::mt19937_64(derive_seed(seed, kMutation, g, j)) by fill_gaussian; the two perturbations
//     are the same numbers with the sign flipped, so theta +- d with one d = sigma eps_j;
//   - fitness shaping by centred ranks (centered_ranks): u_i in [-0.5, 0.5];
//   - the gradient estimate g = 1 / (population sigma) sum_i u_i eps_i
//     = 1 / (population sigma) sum_j (u_2j - u_2j+1) eps_j;
//   - Adam (Kingma & Ba 2015, the form of the paper's code) on the loss gradient
//     G = -g + weight_decay theta (L2 weight decay): t <- t + 1, m <- b1 m + (1 - b1) G,
//     v <- b2 v + (1 - b2) G^2, theta <- theta - lr sqrt(1 - b2^t) / (1 - b1^t) m / (sqrt(v) +
//     eps).
// theta starts at the start genome, or N(0, init_sigma) per weight from
// derive_seed(seed, kInitial, 0, 0).
//
// Where gaitlab differs from the paper's code: tied fitness values share the mean of their
// ranks (the code's argsort gives ties distinct ranks in sort order). In the stand stage many
// genomes stand the whole episode and score the same; with distinct ranks a pair whose two
// members tie would still push theta along its eps, with shared ranks it contributes nothing.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "evolution/optimizer.h"

namespace gaitlab {

struct OpenAiEsParams {
  // Samples per generation, even (pairs). gaitlab's choice: the paper's runs used 10000
  // episodes per generation on hundreds of cores; 60 costs what a generation of the seed
  // paper's algorithm costs.
  int population = 60;
  double sigma = 0.02;            // noise standard deviation (the paper's code, humanoid: 0.02)
  double learning_rate = 0.01;    // Adam's step size (the paper's code: 0.01)
  double weight_decay = 0.005;    // L2 coefficient (the paper's code: l2coeff 0.005)
  double beta1 = 0.9;             // Adam (Kingma & Ba 2015)
  double beta2 = 0.999;           // Adam
  double epsilon = 1e-8;          // Adam
  double init_sigma = 0.1;        // standard deviation of theta's initial weights (no start)
  double median_fraction = 0.15;  // the reported median is over the top 15% of the samples
};

// Throws std::invalid_argument naming the key if the parameters cannot work.
void validate(const OpenAiEsParams& params);

// The paper's centred ranks: rank r_i of fitness i in ascending order (0 = the worst, NaN
// counted as -infinity), u_i = r_i / (count - 1) - 0.5, so the worst gets -0.5 and the best
// +0.5; tied values share the mean of the ranks they span. A single value gets 0.
std::vector<double> centered_ranks(std::span<const double> fitness);

class OpenAiEs final : public Optimizer {
 public:
  // `start`: the initial theta (dimension weights), or empty for N(0, init_sigma).
  OpenAiEs(const OpenAiEsParams& params, int dimension, std::uint64_t seed,
           std::span<const double> start = {});

  std::string_view name() const override { return "openai-es"; }
  int dimension() const override { return static_cast<int>(theta_.size()); }
  int generation() const override { return generation_; }
  const std::vector<Genome>& ask() const override { return population_; }
  void tell(std::span<const double> fitness) override;
  const Genome* mean() const override { return &theta_; }
  void save_state(ByteWriter& out) const override;
  void load_state(ByteReader& in) override;

  // eps_j of the current generation's pair j (samples 2j and 2j + 1).
  const Genome& noise(int pair) const { return eps_[pair]; }

 private:
  void sample();  // eps_ and population_ of generation_ around theta_
  void estimate_gradient(std::span<const double> fitness);
  void adam_step();

  OpenAiEsParams params_;
  std::uint64_t seed_ = 0;
  int generation_ = 0;
  Genome theta_;
  std::vector<double> m_, v_;  // Adam's moments
  std::int64_t t_ = 0;         // Adam's step count
  std::vector<Genome> eps_;    // one per pair
  std::vector<Genome> population_;
  std::vector<double> gradient_;  // scratch: the loss gradient G
};

}  // namespace gaitlab
