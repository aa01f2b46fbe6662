#include "evolution/optimizer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

#include "util/format.h"

namespace gaitlab {

std::vector<int> rank_order(std::span<const double> fitness) {
  std::vector<int> order(fitness.size());
  std::iota(order.begin(), order.end(), 0);
  auto key = [&](int i) {
    const double f = fitness[i];
    return std::isnan(f) ? -std::numeric_limits<double>::infinity() : f;
  };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) > key(b); });
  return order;
}

int top_count(int pool, double fraction) {
  const long n = std::lround(fraction * pool);
  return static_cast<int>(std::clamp<long>(n, 1, pool));
}

void per_weight_median(std::span<const Genome> genomes, std::span<const int> which, Genome& out,
                       std::vector<double>& column) {
  if (which.empty()) {
    out.clear();
    return;
  }
  const std::size_t dim = genomes[which.front()].size();
  const std::size_t n = which.size();
  out.resize(dim);
  column.resize(n);
  for (std::size_t w = 0; w < dim; ++w) {
    for (std::size_t g = 0; g < n; ++g) column[g] = genomes[which[g]][w];
    std::sort(column.begin(), column.end());
    out[w] = n % 2 == 1 ? column[n / 2] : 0.5 * (column[n / 2 - 1] + column[n / 2]);
  }
}

Genome per_weight_median(std::span<const Genome> genomes) {
  std::vector<int> all(genomes.size());
  std::iota(all.begin(), all.end(), 0);
  Genome out;
  std::vector<double> column;
  per_weight_median(genomes, all, out, column);
  return out;
}

void check_start(std::span<const double> start, int dimension) {
  if (start.empty()) return;
  if (static_cast<int>(start.size()) != dimension) {
    throw std::invalid_argument("the start genome has " + std::to_string(start.size()) +
                                " weights, the optimizer needs " + std::to_string(dimension));
  }
  for (double w : start) {
    if (!std::isfinite(w)) throw std::invalid_argument("the start genome has a non-finite weight");
  }
}

void check_finite_state(std::span<const double> values, const std::string& what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw CheckpointError(what + ": weight " + std::to_string(i) + " is " +
                            format_double(values[i]));
    }
  }
}

void GenerationReport::update(std::span<const Genome> genomes, std::span<const double> fitness,
                              std::span<const int> order, double median_fraction) {
  const int best = order.front();
  best_ = genomes[best];
  best_fitness_ =
      std::isnan(fitness[best]) ? -std::numeric_limits<double>::infinity() : fitness[best];
  const int top = top_count(static_cast<int>(genomes.size()), median_fraction);
  per_weight_median(genomes, order.first(top), median_, column_);
  valid_ = true;
}

// The layout simple evolution's state has always had, so its checkpoints still load.
void GenerationReport::save(ByteWriter& out) const {
  out.u32(valid_ ? 1 : 0);
  out.f64s(best_);
  out.f64(best_fitness_);
  out.f64s(median_);
}

void GenerationReport::load(ByteReader& in, int dimension, std::string_view what) {
  const bool valid = in.u32() != 0;
  Genome best = in.f64s();
  const double best_fitness = in.f64();
  Genome median = in.f64s();
  if (valid && (static_cast<int>(best.size()) != dimension ||
                static_cast<int>(median.size()) != dimension)) {
    throw CheckpointError(std::string(what) + ": the reported genomes have the wrong length");
  }
  if (valid) {
    check_finite_state(best, std::string(what) + ": the best genome");
    check_finite_state(median, std::string(what) + ": the median genome");
  }
  valid_ = valid;
  best_ = std::move(best);
  best_fitness_ = best_fitness;
  median_ = std::move(median);
}

}  // namespace gaitlab
