#include "evolution/simple_evolution.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "util/random.h"

namespace gaitlab {

void validate(const SimpleEvolutionParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (p.pool < 2) fail("algorithm.pool must be at least 2, got " + std::to_string(p.pool));
  if (p.elite < 1 || p.elite > p.pool / 2) {
    fail("algorithm.elite must be between 1 and pool / 2 = " + std::to_string(p.pool / 2) +
         ", got " + std::to_string(p.elite));
  }
  if (p.mutated < 0 || p.mutated > p.pool) {
    fail("algorithm.mutated must be between 0 and pool = " + std::to_string(p.pool) + ", got " +
         std::to_string(p.mutated));
  }
  if (!(p.sigma >= 0.0) || !std::isfinite(p.sigma)) {
    fail("algorithm.sigma must be a finite number >= 0");
  }
  if (!(p.init_sigma >= 0.0) || !std::isfinite(p.init_sigma)) {
    fail("algorithm.init_sigma must be a finite number >= 0");
  }
  if (!(p.median_fraction > 0.0 && p.median_fraction <= 1.0)) {
    fail("algorithm.median_fraction must be in (0, 1]");
  }
}

SimpleEvolution::SimpleEvolution(const SimpleEvolutionParams& params, int dimension,
                                 std::uint64_t seed, std::span<const double> start)
    : params_(params), dimension_(dimension), seed_(seed) {
  validate(params_);
  if (dimension < 1) throw std::invalid_argument("genome dimension must be at least 1");
  check_start(start, dimension);
  population_.assign(params_.pool, Genome(dimension_));
  for (int i = 0; i < params_.pool; ++i) {
    std::mt19937_64 rng(derive_seed(seed_, SeedStream::kInitial, 0, i));
    if (start.empty()) {
      fill_gaussian(rng, params_.init_sigma, population_[i]);
    } else {
      std::copy(start.begin(), start.end(), population_[i].begin());
      if (i > 0) add_gaussian(rng, params_.init_sigma, population_[i]);
    }
  }
}

void SimpleEvolution::tell(std::span<const double> fitness) {
  const int pool = params_.pool;
  if (static_cast<int>(fitness.size()) != pool) {
    throw std::invalid_argument("tell: expected " + std::to_string(pool) + " fitness values, got " +
                                std::to_string(fitness.size()));
  }
  const std::vector<int> order = rank_order(fitness);
  report_.update(population_, fitness, order, params_.median_fraction);
  std::vector<Genome> ranked(pool);
  for (int r = 0; r < pool; ++r) ranked[r] = std::move(population_[order[r]]);

  // The best `elite` replace the worst `elite`; then the lowest `mutated` get noise.
  std::vector<Genome> next = ranked;
  for (int r = 0; r < params_.elite; ++r) next[pool - params_.elite + r] = ranked[r];
  for (int i = pool - params_.mutated; i < pool; ++i) {
    std::mt19937_64 rng(derive_seed(seed_, SeedStream::kMutation, generation_, i));
    const int r = i - (pool - params_.elite);  // elite rank this slot was cloned from, if any
    if (params_.crossover && r >= 0 && params_.elite > 1) {
      int partner = static_cast<int>(rng() % static_cast<std::uint64_t>(params_.elite - 1));
      if (partner >= r) ++partner;
      const Genome& a = ranked[r];
      const Genome& b = ranked[partner];
      std::uint64_t bits = 0;
      for (int w = 0; w < dimension_; ++w) {
        if (w % 64 == 0) bits = rng();
        next[i][w] = (bits & 1u) != 0 ? a[w] : b[w];
        bits >>= 1;
      }
    }
    add_gaussian(rng, params_.sigma, next[i]);
  }
  population_ = std::move(next);
  ++generation_;
}

namespace {
constexpr std::uint32_t kStateVersion = 1;
}

void SimpleEvolution::save_state(ByteWriter& out) const {
  out.u32(kStateVersion);
  out.i64(params_.pool);
  out.i64(params_.elite);
  out.i64(params_.mutated);
  out.f64(params_.sigma);
  out.f64(params_.init_sigma);
  out.u32(params_.crossover ? 1 : 0);
  out.f64(params_.median_fraction);
  out.i64(dimension_);
  out.u64(seed_);
  out.i64(generation_);
  for (const Genome& g : population_) out.f64s(g);
  report_.save(out);
}

void SimpleEvolution::load_state(ByteReader& in) {
  auto fail = [](const std::string& what) {
    throw CheckpointError("simple evolution state: " + what);
  };
  const std::uint32_t version = in.u32();
  if (version != kStateVersion) fail("version " + std::to_string(version) + " is not supported");
  SimpleEvolutionParams p;
  p.pool = static_cast<int>(in.i64());
  p.elite = static_cast<int>(in.i64());
  p.mutated = static_cast<int>(in.i64());
  p.sigma = in.f64();
  p.init_sigma = in.f64();
  p.crossover = in.u32() != 0;
  p.median_fraction = in.f64();
  const auto dimension = in.i64();
  const std::uint64_t seed = in.u64();
  if (p.pool != params_.pool || p.elite != params_.elite || p.mutated != params_.mutated ||
      p.sigma != params_.sigma || p.init_sigma != params_.init_sigma ||
      p.crossover != params_.crossover || p.median_fraction != params_.median_fraction) {
    fail("the algorithm parameters differ from the configuration");
  }
  if (dimension != dimension_) {
    fail("genomes have " + std::to_string(dimension) + " weights, the controller needs " +
         std::to_string(dimension_));
  }
  if (seed != seed_) fail("seed differs from the configuration");
  const auto generation = in.i64();
  if (generation < 0) fail("negative generation");
  std::vector<Genome> population(params_.pool);
  for (std::size_t i = 0; i < population.size(); ++i) {
    population[i] = in.f64s();
    if (static_cast<int>(population[i].size()) != dimension_) fail("a genome has the wrong length");
    check_finite_state(population[i], "simple evolution state: genome " + std::to_string(i));
  }
  report_.load(in, dimension_, "simple evolution state");
  generation_ = static_cast<int>(generation);
  population_ = std::move(population);
}

}  // namespace gaitlab
