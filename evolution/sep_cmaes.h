// sep-CMA-ES (Ros & Hansen 2008, "A simple modification in CMA-ES achieving linear time and
// space complexity", PPSN X): CMA-ES with a diagonal covariance matrix C = diag(c), so that
// sampling and every update cost O(n) per sample and the state is O(n), and with the
// covariance learning rate raised by (n + 2) / 3, the paper's change, since a diagonal has only
// n entries to learn. Step-size control by cumulative step-size adaptation (CSA).
//
// One generation, for n weights, lambda samples, mu parents (maximising: rank 1 is the fittest,
// rank_order's ranking):
//   z_k ~ N(0, I) from std::mt19937_64(derive_seed(seed, kMutation, g, k)) by fill_gaussian,
//   y_k = sqrt(c) z_k (per weight), x_k = m + sigma y_k        (sample k of generation g)
//   y_w = sum_{i<=mu} w_i y_{i:lambda},  z_w = sum w_i z_{i:lambda},  m <- m + sigma y_w
//   p_sigma <- (1 - c_sigma) p_sigma + sqrt(c_sigma (2 - c_sigma) mu_eff) z_w
//   h = |p_sigma| / sqrt(1 - (1 - c_sigma)^(2 (g + 1))) < (1.4 + 2 / (n + 1)) E|N(0, I)|
//   p_c <- (1 - c_c) p_c + h sqrt(c_c (2 - c_c) mu_eff) y_w
//   c <- (1 - c_1 - c_mu) c + c_1 (p_c^2 + (1 - h) c_c (2 - c_c) c) + c_mu sum w_i y_{i:lambda}^2
//   sigma <- sigma exp(c_sigma / d_sigma (|p_sigma| / E|N(0, I)| - 1))
// (squares per weight; the h and (1 - h) terms as in Hansen's tutorial, "The CMA Evolution
// Strategy", 2016). A sample depends only on (m, sigma, c, g, k), never on the order in which
// the others were drawn or evaluated.
//
// Defaults (SepCmaesStrategy; every one can be set instead): lambda = 4 + floor(3 ln n),
// mu = floor(lambda / 2), w_i proportional to ln(mu + 1/2) - ln i (Hansen's purecmaes, pagmo),
// mu_eff = 1 / sum w_i^2, c_c = 4 / (n + 4), c_sigma = (mu_eff + 2) / (n + mu_eff + 3),
// d_sigma = 1 + 2 max(0, sqrt((mu_eff - 1) / (n + 1)) - 1) + c_sigma, and the covariance rate of
// Hansen & Kern 2004 with mu_cov = mu_eff,
//   c_cov = 2 / (mu_eff (n + sqrt 2)^2) + (1 - 1 / mu_eff) min(1, (2 mu_eff - 1) / ((n + 2)^2 +
//   mu_eff)),
// times (n + 2) / 3 (the paper's sep-CMA-ES rate, at most 1), split as c_1 = c_cov / mu_eff
// (rank one) and c_mu = c_cov (1 - 1 / mu_eff) (rank mu).
//
// The initial mean is the start genome, or N(0, init_sigma) per weight from
// derive_seed(seed, kInitial, 0, 0); sigma starts at step_size, c at 1, both paths at 0.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "evolution/optimizer.h"

namespace gaitlab {

struct SepCmaesParams {
  int lambda = 0;           // samples per generation; 0 = 4 + floor(3 ln n)
  int mu = 0;               // parents (the best mu are recombined); 0 = floor(lambda / 2)
  double step_size = 0.05;  // sigma at generation 0
  double init_sigma = 0.1;  // standard deviation of the initial mean's weights (no start genome)
  // The learning rates; -1 = the paper's default for n (above).
  double c_c = -1.0;
  double c_sigma = -1.0;
  double d_sigma = -1.0;
  double c_1 = -1.0;
  double c_mu = -1.0;
  double median_fraction = 0.15;  // the reported median is over the top 15% of the samples
};

// The strategy's numbers for n weights: the params with every default filled in.
struct SepCmaesStrategy {
  int n = 0;
  int lambda = 0;
  int mu = 0;
  std::vector<double> weights;  // mu recombination weights, positive, summing to 1
  double mu_eff = 0.0;
  double c_c = 0.0;
  double c_sigma = 0.0;
  double d_sigma = 0.0;
  double c_1 = 0.0;
  double c_mu = 0.0;
  double chi_n = 0.0;  // E|N(0, I)| ~ sqrt(n) (1 - 1 / (4 n) + 1 / (21 n^2))
};

// Throws std::invalid_argument naming the key if the parameters cannot work for n weights
// (lambda 0 or >= 2, mu 0 or 1..lambda, c_c in (0, 1], c_sigma in (0, 1), d_sigma > 0,
// c_1 and c_mu in [0, 1] with c_1 + c_mu <= 1; each rate may be -1 = the default).
SepCmaesStrategy sep_cmaes_strategy(const SepCmaesParams& params, int n);

class SepCmaes final : public Optimizer {
 public:
  // `start`: the initial mean (dimension weights), or empty for N(0, init_sigma).
  SepCmaes(const SepCmaesParams& params, int dimension, std::uint64_t seed,
           std::span<const double> start = {});

  std::string_view name() const override { return "sep-cmaes"; }
  int dimension() const override { return strategy_.n; }
  int generation() const override { return generation_; }
  const std::vector<Genome>& ask() const override { return population_; }
  void tell(std::span<const double> fitness) override;
  const Genome* mean() const override { return &mean_; }
  void save_state(ByteWriter& out) const override;
  void load_state(ByteReader& in) override;

  const SepCmaesStrategy& strategy() const { return strategy_; }
  double step_size() const { return sigma_; }
  std::span<const double> variances() const { return c_; }  // the diagonal of C

 private:
  void sample();  // population_ (and z_) of generation_ from mean_, sigma_, d_
  void recombine(std::span<const int> order);
  void adapt(std::span<const int> order);

  SepCmaesParams params_;
  SepCmaesStrategy strategy_;
  std::uint64_t seed_ = 0;
  int generation_ = 0;
  Genome mean_;
  double sigma_ = 0.0;
  std::vector<double> c_;        // diagonal of C
  std::vector<double> d_;        // sqrt(c_), per weight
  std::vector<double> p_c_;      // evolution path of C
  std::vector<double> p_sigma_;  // evolution path of sigma
  std::vector<Genome> z_;        // the N(0, I) draws of the current samples
  std::vector<Genome> population_;
  // Scratch of tell(), kept to allocate nothing per generation.
  std::vector<double> y_w_, z_w_, y2_w_;
};

}  // namespace gaitlab
