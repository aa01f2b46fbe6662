#include "evolution/openai_es.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>

#include "util/random.h"

namespace gaitlab {

void validate(const OpenAiEsParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("algorithm." + what); };
  auto finite_at_least = [](double v, double lo) { return std::isfinite(v) && v >= lo; };
  if (p.population < 2 || p.population % 2 != 0) {
    fail("population must be even and at least 2 (antithetic pairs), got " +
         std::to_string(p.population));
  }
  if (!(finite_at_least(p.sigma, 0.0) && p.sigma > 0.0)) fail("sigma must be > 0");
  if (!finite_at_least(p.learning_rate, 0.0)) fail("learning_rate must be >= 0");
  if (!finite_at_least(p.weight_decay, 0.0)) fail("weight_decay must be >= 0");
  if (!(p.beta1 >= 0.0 && p.beta1 < 1.0)) fail("beta1 must be in [0, 1)");
  if (!(p.beta2 >= 0.0 && p.beta2 < 1.0)) fail("beta2 must be in [0, 1)");
  if (!(finite_at_least(p.epsilon, 0.0) && p.epsilon > 0.0)) fail("epsilon must be > 0");
  if (!finite_at_least(p.init_sigma, 0.0)) fail("init_sigma must be >= 0");
  if (!(p.median_fraction > 0.0 && p.median_fraction <= 1.0)) {
    fail("median_fraction must be in (0, 1]");
  }
}

std::vector<double> centered_ranks(std::span<const double> fitness) {
  const std::size_t n = fitness.size();
  std::vector<double> u(n, 0.0);
  if (n < 2) return u;
  auto key = [&](std::size_t i) {
    return std::isnan(fitness[i]) ? -std::numeric_limits<double>::infinity() : fitness[i];
  };
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  const double top = static_cast<double>(n - 1);
  for (std::size_t first = 0; first < n;) {
    std::size_t last = first + 1;  // one past the tie group of order[first]
    while (last < n && key(order[last]) == key(order[first])) ++last;
    const double rank = 0.5 * static_cast<double>(first + last - 1);
    for (std::size_t k = first; k < last; ++k) u[order[k]] = rank / top - 0.5;
    first = last;
  }
  return u;
}

OpenAiEs::OpenAiEs(const OpenAiEsParams& params, int dimension, std::uint64_t seed,
                   std::span<const double> start)
    : params_(params), seed_(seed) {
  validate(params_);
  if (dimension < 1) throw std::invalid_argument("genome dimension must be at least 1");
  check_start(start, dimension);
  const auto n = static_cast<std::size_t>(dimension);
  theta_.assign(n, 0.0);
  if (start.empty()) {
    std::mt19937_64 rng(derive_seed(seed_, SeedStream::kInitial, 0, 0));
    fill_gaussian(rng, params_.init_sigma, theta_);
  } else {
    std::copy(start.begin(), start.end(), theta_.begin());
  }
  m_.assign(n, 0.0);
  v_.assign(n, 0.0);
  gradient_.assign(n, 0.0);
  eps_.assign(params_.population / 2, Genome(n));
  population_.assign(params_.population, Genome(n));
  sample();
}

void OpenAiEs::sample() {
  const std::size_t n = theta_.size();
  for (std::size_t j = 0; j < eps_.size(); ++j) {
    std::mt19937_64 rng(derive_seed(seed_, SeedStream::kMutation, generation_, j));
    fill_gaussian(rng, 1.0, eps_[j]);
    Genome& plus = population_[2 * j];
    Genome& minus = population_[2 * j + 1];
    for (std::size_t i = 0; i < n; ++i) {
      const double d = params_.sigma * eps_[j][i];
      plus[i] = theta_[i] + d;
      minus[i] = theta_[i] - d;
    }
  }
}

// gradient_ = the loss gradient G = -g + weight_decay theta.
void OpenAiEs::estimate_gradient(std::span<const double> fitness) {
  const std::vector<double> u = centered_ranks(fitness);
  std::fill(gradient_.begin(), gradient_.end(), 0.0);
  const std::size_t n = theta_.size();
  for (std::size_t j = 0; j < eps_.size(); ++j) {
    const double weight = u[2 * j] - u[2 * j + 1];  // eps_j counts +u_2j, -eps_j counts -u_2j+1
    if (weight == 0.0) continue;
    for (std::size_t i = 0; i < n; ++i) gradient_[i] += weight * eps_[j][i];
  }
  const double scale = -1.0 / (static_cast<double>(params_.population) * params_.sigma);
  for (std::size_t i = 0; i < n; ++i) {
    gradient_[i] = scale * gradient_[i] + params_.weight_decay * theta_[i];
  }
}

void OpenAiEs::adam_step() {
  ++t_;
  const double t = static_cast<double>(t_);
  const double b1 = params_.beta1, b2 = params_.beta2;
  const double step =
      params_.learning_rate * std::sqrt(1.0 - std::pow(b2, t)) / (1.0 - std::pow(b1, t));
  for (std::size_t i = 0; i < theta_.size(); ++i) {
    const double g = gradient_[i];
    m_[i] = b1 * m_[i] + (1.0 - b1) * g;
    v_[i] = b2 * v_[i] + (1.0 - b2) * (g * g);
    theta_[i] -= step * m_[i] / (std::sqrt(v_[i]) + params_.epsilon);
  }
}

void OpenAiEs::tell(std::span<const double> fitness) {
  if (fitness.size() != population_.size()) {
    throw std::invalid_argument("tell: expected " + std::to_string(population_.size()) +
                                " fitness values, got " + std::to_string(fitness.size()));
  }
  report_.update(population_, fitness, rank_order(fitness), params_.median_fraction);
  estimate_gradient(fitness);
  adam_step();
  ++generation_;
  sample();
}

namespace {

constexpr std::uint32_t kStateVersion = 1;

std::vector<double> defining_numbers(const OpenAiEsParams& p) {
  return {static_cast<double>(p.population),
          p.sigma,
          p.learning_rate,
          p.weight_decay,
          p.beta1,
          p.beta2,
          p.epsilon,
          p.init_sigma,
          p.median_fraction};
}

}  // namespace

void OpenAiEs::save_state(ByteWriter& out) const {
  out.u32(kStateVersion);
  out.f64s(defining_numbers(params_));
  out.i64(static_cast<std::int64_t>(theta_.size()));
  out.u64(seed_);
  out.i64(generation_);
  out.f64s(theta_);
  out.f64s(m_);
  out.f64s(v_);
  out.i64(t_);
  report_.save(out);
}

void OpenAiEs::load_state(ByteReader& in) {
  auto fail = [](const std::string& what) { throw CheckpointError("openai-es state: " + what); };
  const std::uint32_t version = in.u32();
  if (version != kStateVersion) fail("version " + std::to_string(version) + " is not supported");
  if (in.f64s() != defining_numbers(params_)) {
    fail("the algorithm parameters differ from the configuration");
  }
  const auto n = static_cast<std::int64_t>(theta_.size());
  if (const auto dimension = in.i64(); dimension != n) {
    fail("genomes have " + std::to_string(dimension) + " weights, the controller needs " +
         std::to_string(n));
  }
  if (in.u64() != seed_) fail("seed differs from the configuration");
  const auto generation = in.i64();
  if (generation < 0) fail("negative generation");
  Genome theta = in.f64s();
  std::vector<double> m = in.f64s(), v = in.f64s();
  const std::int64_t t = in.i64();
  if (static_cast<std::int64_t>(theta.size()) != n || static_cast<std::int64_t>(m.size()) != n ||
      static_cast<std::int64_t>(v.size()) != n) {
    fail("a vector has the wrong length");
  }
  if (t < 0) fail("negative Adam step count");
  check_finite_state(theta, "openai-es state: the mean genome (theta)");
  check_finite_state(m, "openai-es state: Adam's first moment");
  check_finite_state(v, "openai-es state: Adam's second moment");
  report_.load(in, static_cast<int>(n), "openai-es state");
  generation_ = static_cast<int>(generation);
  theta_ = std::move(theta);
  m_ = std::move(m);
  v_ = std::move(v);
  t_ = t;
  sample();
}

}  // namespace gaitlab
