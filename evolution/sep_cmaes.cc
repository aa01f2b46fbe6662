#include "evolution/sep_cmaes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include "util/format.h"
#include "util/random.h"

namespace gaitlab {

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("algorithm." + what);
}

// A rate given (not -1) must lie in its interval.
double rate(double given, double fallback, const char* key, bool zero_ok, bool one_ok) {
  if (given == -1.0) return fallback;
  const bool ok = (zero_ok ? given >= 0.0 : given > 0.0) && (one_ok ? given <= 1.0 : given < 1.0);
  if (!ok) {
    fail(std::string(key) + " must be -1 (the default) or in " + (zero_ok ? "[0" : "(0") + ", 1" +
         (one_ok ? "]" : ")") + ", got " + format_double(given));
  }
  return given;
}

// Hansen & Kern 2004's covariance learning rate with mu_cov = mu_eff.
double full_c_cov(double n, double mu_eff) {
  const double rank_one = 2.0 / (mu_eff * (n + std::numbers::sqrt2) * (n + std::numbers::sqrt2));
  const double rank_mu =
      (1.0 - 1.0 / mu_eff) * std::min(1.0, (2.0 * mu_eff - 1.0) / ((n + 2.0) * (n + 2.0) + mu_eff));
  return rank_one + rank_mu;
}

}  // namespace

SepCmaesStrategy sep_cmaes_strategy(const SepCmaesParams& p, int n) {
  if (n < 1) throw std::invalid_argument("genome dimension must be at least 1");
  SepCmaesStrategy s;
  s.n = n;
  const double dn = n;
  s.lambda = p.lambda != 0 ? p.lambda : 4 + static_cast<int>(std::floor(3.0 * std::log(dn)));
  if (s.lambda < 2) fail("lambda must be 0 (the default) or at least 2");
  s.mu = p.mu != 0 ? p.mu : s.lambda / 2;
  if (s.mu < 1 || s.mu > s.lambda) {
    fail("mu must be 0 (the default) or from 1 to lambda = " + std::to_string(s.lambda));
  }
  if (!(p.step_size > 0.0) || !std::isfinite(p.step_size)) fail("step_size must be > 0");
  if (!(p.init_sigma >= 0.0) || !std::isfinite(p.init_sigma)) fail("init_sigma must be >= 0");
  if (!(p.median_fraction > 0.0 && p.median_fraction <= 1.0)) {
    fail("median_fraction must be in (0, 1]");
  }
  double sum = 0.0;
  for (int i = 1; i <= s.mu; ++i) {
    s.weights.push_back(std::log(s.mu + 0.5) - std::log(static_cast<double>(i)));
    sum += s.weights.back();
  }
  double sum_sq = 0.0;
  for (double& w : s.weights) {
    w /= sum;
    sum_sq += w * w;
  }
  s.mu_eff = 1.0 / sum_sq;
  s.c_c = rate(p.c_c, 4.0 / (dn + 4.0), "c_c", false, true);
  s.c_sigma = rate(p.c_sigma, (s.mu_eff + 2.0) / (dn + s.mu_eff + 3.0), "c_sigma", false, false);
  if (p.d_sigma != -1.0 && !(p.d_sigma > 0.0 && std::isfinite(p.d_sigma))) {
    fail("d_sigma must be -1 (the default) or > 0");
  }
  s.d_sigma =
      p.d_sigma != -1.0
          ? p.d_sigma
          : 1.0 + 2.0 * std::max(0.0, std::sqrt((s.mu_eff - 1.0) / (dn + 1.0)) - 1.0) + s.c_sigma;
  const double c_cov = std::min(1.0, (dn + 2.0) / 3.0 * full_c_cov(dn, s.mu_eff));
  s.c_1 = rate(p.c_1, c_cov / s.mu_eff, "c_1", true, true);
  s.c_mu = rate(p.c_mu, c_cov * (1.0 - 1.0 / s.mu_eff), "c_mu", true, true);
  if (s.c_1 + s.c_mu > 1.0) fail("c_1 + c_mu must be at most 1");
  s.chi_n = std::sqrt(dn) * (1.0 - 1.0 / (4.0 * dn) + 1.0 / (21.0 * dn * dn));
  return s;
}

SepCmaes::SepCmaes(const SepCmaesParams& params, int dimension, std::uint64_t seed,
                   std::span<const double> start)
    : params_(params), strategy_(sep_cmaes_strategy(params, dimension)), seed_(seed) {
  check_start(start, dimension);
  const auto n = static_cast<std::size_t>(dimension);
  mean_.assign(n, 0.0);
  if (start.empty()) {
    std::mt19937_64 rng(derive_seed(seed_, SeedStream::kInitial, 0, 0));
    fill_gaussian(rng, params_.init_sigma, mean_);
  } else {
    std::copy(start.begin(), start.end(), mean_.begin());
  }
  sigma_ = params_.step_size;
  c_.assign(n, 1.0);
  d_.assign(n, 1.0);
  p_c_.assign(n, 0.0);
  p_sigma_.assign(n, 0.0);
  z_.assign(strategy_.lambda, Genome(n));
  population_.assign(strategy_.lambda, Genome(n));
  y_w_.assign(n, 0.0);
  z_w_.assign(n, 0.0);
  y2_w_.assign(n, 0.0);
  sample();
}

void SepCmaes::sample() {
  const std::size_t n = mean_.size();
  for (int k = 0; k < strategy_.lambda; ++k) {
    std::mt19937_64 rng(derive_seed(seed_, SeedStream::kMutation, generation_, k));
    Genome& z = z_[k];
    fill_gaussian(rng, 1.0, z);
    Genome& x = population_[k];
    for (std::size_t i = 0; i < n; ++i) x[i] = mean_[i] + sigma_ * (d_[i] * z[i]);
  }
}

// y_w, z_w and the rank-mu sum of the best mu samples, in rank order.
void SepCmaes::recombine(std::span<const int> order) {
  std::fill(y_w_.begin(), y_w_.end(), 0.0);
  std::fill(z_w_.begin(), z_w_.end(), 0.0);
  std::fill(y2_w_.begin(), y2_w_.end(), 0.0);
  const std::size_t n = mean_.size();
  for (int r = 0; r < strategy_.mu; ++r) {
    const double w = strategy_.weights[r];
    const Genome& z = z_[order[r]];
    for (std::size_t i = 0; i < n; ++i) {
      const double y = d_[i] * z[i];
      z_w_[i] += w * z[i];
      y_w_[i] += w * y;
      y2_w_[i] += w * y * y;
    }
  }
}

// The mean, both paths, C and sigma, from recombine()'s sums.
void SepCmaes::adapt(std::span<const int> order) {
  recombine(order);
  const SepCmaesStrategy& s = strategy_;
  const std::size_t n = mean_.size();
  const double path_sigma = std::sqrt(s.c_sigma * (2.0 - s.c_sigma) * s.mu_eff);
  double norm2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mean_[i] += sigma_ * y_w_[i];
    p_sigma_[i] = (1.0 - s.c_sigma) * p_sigma_[i] + path_sigma * z_w_[i];
    norm2 += p_sigma_[i] * p_sigma_[i];
  }
  const double norm = std::sqrt(norm2);
  // Stalls the rank-one path while |p_sigma| is large, i.e. while sigma is still growing.
  const double decay = 1.0 - std::pow(1.0 - s.c_sigma, 2.0 * (generation_ + 1));
  const bool h = norm / std::sqrt(decay) < (1.4 + 2.0 / (s.n + 1.0)) * s.chi_n;
  const double path_c = h ? std::sqrt(s.c_c * (2.0 - s.c_c) * s.mu_eff) : 0.0;
  const double lost = h ? 0.0 : s.c_c * (2.0 - s.c_c);
  for (std::size_t i = 0; i < n; ++i) {
    p_c_[i] = (1.0 - s.c_c) * p_c_[i] + path_c * y_w_[i];
    c_[i] = (1.0 - s.c_1 - s.c_mu) * c_[i] + s.c_1 * (p_c_[i] * p_c_[i] + lost * c_[i]) +
            s.c_mu * y2_w_[i];
    d_[i] = std::sqrt(c_[i]);
  }
  sigma_ *= std::exp(s.c_sigma / s.d_sigma * (norm / s.chi_n - 1.0));
}

void SepCmaes::tell(std::span<const double> fitness) {
  if (static_cast<int>(fitness.size()) != strategy_.lambda) {
    throw std::invalid_argument("tell: expected " + std::to_string(strategy_.lambda) +
                                " fitness values, got " + std::to_string(fitness.size()));
  }
  const std::vector<int> order = rank_order(fitness);
  report_.update(population_, fitness, order, params_.median_fraction);
  adapt(order);
  ++generation_;
  sample();
}

namespace {

constexpr std::uint32_t kStateVersion = 1;

// The numbers that define the strategy, in the order the state holds them.
std::vector<double> defining_numbers(const SepCmaesParams& p, const SepCmaesStrategy& s) {
  return {static_cast<double>(s.lambda),
          static_cast<double>(s.mu),
          p.step_size,
          p.init_sigma,
          s.c_c,
          s.c_sigma,
          s.d_sigma,
          s.c_1,
          s.c_mu,
          p.median_fraction};
}

}  // namespace

void SepCmaes::save_state(ByteWriter& out) const {
  out.u32(kStateVersion);
  out.f64s(defining_numbers(params_, strategy_));
  out.i64(strategy_.n);
  out.u64(seed_);
  out.i64(generation_);
  out.f64s(mean_);
  out.f64(sigma_);
  out.f64s(c_);
  out.f64s(p_c_);
  out.f64s(p_sigma_);
  report_.save(out);
}

void SepCmaes::load_state(ByteReader& in) {
  auto fail = [](const std::string& what) { throw CheckpointError("sep-cmaes state: " + what); };
  const std::uint32_t version = in.u32();
  if (version != kStateVersion) fail("version " + std::to_string(version) + " is not supported");
  if (in.f64s() != defining_numbers(params_, strategy_)) {
    fail("the algorithm parameters differ from the configuration");
  }
  const auto dimension = in.i64();
  if (dimension != strategy_.n) {
    fail("genomes have " + std::to_string(dimension) + " weights, the controller needs " +
         std::to_string(strategy_.n));
  }
  if (in.u64() != seed_) fail("seed differs from the configuration");
  const auto generation = in.i64();
  if (generation < 0) fail("negative generation");
  Genome mean = in.f64s();
  const double sigma = in.f64();
  std::vector<double> c = in.f64s(), p_c = in.f64s(), p_sigma = in.f64s();
  const std::size_t n = mean_.size();
  if (mean.size() != n || c.size() != n || p_c.size() != n || p_sigma.size() != n) {
    fail("a vector has the wrong length");
  }
  if (!(std::isfinite(sigma) && sigma > 0.0)) fail("the step size is not a positive number");
  check_finite_state(mean, "sep-cmaes state: the mean genome");
  check_finite_state(c, "sep-cmaes state: the covariance diagonal");
  check_finite_state(p_c, "sep-cmaes state: the evolution path p_c");
  check_finite_state(p_sigma, "sep-cmaes state: the evolution path p_sigma");
  report_.load(in, strategy_.n, "sep-cmaes state");
  generation_ = static_cast<int>(generation);
  mean_ = std::move(mean);
  sigma_ = sigma;
  c_ = std::move(c);
  p_c_ = std::move(p_c);
  p_sigma_ = std::move(p_sigma);
  for (std::size_t i = 0; i < n; ++i) d_[i] = std::sqrt(c_[i]);
  sample();
}

}  // namespace gaitlab
