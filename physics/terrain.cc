#include "physics/terrain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "util/random.h"

namespace gaitlab {

namespace {

// SplitMix64 as a generator: state += golden gamma, then the finaliser.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    const std::uint64_t out = splitmix64(state_);  // util/random.h: the finaliser of state + gamma
    state_ += 0x9E3779B97F4A7C15ULL;
    return out;
  }
  // Uniform in [-1, 1).
  double symmetric() { return 2.0 * (static_cast<double>(next() >> 11) * 0x1.0p-53) - 1.0; }

 private:
  std::uint64_t state_;
};

constexpr int kMaxLevels = 20;  // 2^20 segments at most

}  // namespace

std::string check_terrain_params(const TerrainParams& p) {
  if (!std::isfinite(p.amplitude) || p.amplitude < 0.0 || p.amplitude > 10.0) {
    return "terrain amplitude must be between 0 and 10 m";
  }
  if (!std::isfinite(p.length) || !(p.length > 0.0) || p.length > 10000.0) {
    return "terrain length must be > 0 and at most 10000 m";
  }
  if (!std::isfinite(p.resolution) || p.resolution < 0.01 || p.resolution > p.length) {
    return "terrain resolution must be at least 0.01 m and at most the length";
  }
  if (!(p.length / p.resolution <= static_cast<double>(1 << kMaxLevels))) {
    return "terrain length / resolution must be at most 2^20 samples";
  }
  if (!std::isfinite(p.roughness) || !(p.roughness > 0.0) || p.roughness > 1.0) {
    return "terrain roughness must be in (0, 1]";
  }
  if (!std::isfinite(p.start) || std::abs(p.start) > 10000.0) {
    return "terrain start must be a finite x within 10000 m";
  }
  return "";
}

Terrain::Terrain(double x0, double dx, std::vector<double> heights) {
  if (!(dx > 0.0) || !std::isfinite(dx) || !std::isfinite(x0)) {
    throw std::invalid_argument("terrain: dx must be finite and > 0, x0 finite");
  }
  if (heights.size() < 2) throw std::invalid_argument("terrain: needs at least two heights");
  for (double h : heights) {
    if (!std::isfinite(h)) throw std::invalid_argument("terrain: heights must be finite");
  }
  x0_ = x0;
  dx_ = dx;
  heights_ = std::make_shared<const std::vector<double>>(std::move(heights));
}

std::span<const double> Terrain::heights() const {
  if (flat()) return {};
  return *heights_;
}

double Terrain::height_at(double x) const {
  if (flat() || !(x > x0_)) return 0.0;
  const std::vector<double>& h = *heights_;
  const double u = (x - x0_) / dx_;
  const std::size_t last = h.size() - 1;
  if (!(u < static_cast<double>(last))) return 0.0;
  const std::size_t i = static_cast<std::size_t>(u);
  const double t = u - static_cast<double>(i);
  return h[i] + t * (h[i + 1] - h[i]);
}

double Terrain::slope_at(double x) const {
  if (flat() || x < x0_) return 0.0;
  const std::vector<double>& h = *heights_;
  const double u = (x - x0_) / dx_;
  const std::size_t last = h.size() - 1;
  if (!(u < static_cast<double>(last))) return 0.0;
  const std::size_t i = static_cast<std::size_t>(u);
  return (h[i + 1] - h[i]) / dx_;
}

double Terrain::max_abs_height() const {
  double m = 0.0;
  for (double h : heights()) m = std::max(m, std::abs(h));
  return m;
}

Terrain generate_terrain(const TerrainParams& params) {
  const std::string why = check_terrain_params(params);
  if (!why.empty()) throw std::invalid_argument(why);
  Terrain flat;
  flat.params_ = params;
  if (params.amplitude == 0.0) return flat;

  int levels = 0;
  while (params.length / static_cast<double>(std::size_t{1} << levels) > params.resolution) {
    ++levels;
  }
  const std::size_t n = std::size_t{1} << levels;  // segments
  std::vector<double> h(n + 1, 0.0);               // both ends stay 0
  SplitMix64 rng(params.seed);
  double scale = 1.0;
  for (std::size_t step = n; step > 1; step /= 2) {
    const std::size_t half = step / 2;
    for (std::size_t i = half; i < n; i += step) {
      h[i] = 0.5 * (h[i - half] + h[i + half]) + scale * rng.symmetric();
    }
    scale *= params.roughness;
  }
  double peak = 0.0;
  for (double v : h) peak = std::max(peak, std::abs(v));
  if (peak > 0.0) {
    const double k = params.amplitude / peak;
    for (double& v : h) v *= k;
  }
  h.front() = 0.0;
  h.back() = 0.0;
  Terrain t(params.start, params.length / static_cast<double>(n), std::move(h));
  t.params_ = params;
  return t;
}

}  // namespace gaitlab
