// Terrain: a 2D ground profile, the same heights handed to every backend (the seed paper's
// "lost enhancement": "random terrain was generated for each trial ... using a two dimensional
// fractal landscape algorithm where the starting and ending point were set to have the same
// elevation").
//
// A Terrain is a value: heights at a uniform x spacing dx from x0, relative to the world's
// ground_height (WorldSettings::ground_at adds it). Between samples the ground is the straight
// line between them (every backend builds exactly these segments); before x0 and after the
// last sample it is flat at height 0 (the first and last samples are 0, so the profile joins it
// without a step). An empty Terrain (amplitude 0, the default) is flat ground: every backend
// then builds the ground it always built, bit for bit.
//
// Generation (generate_terrain): midpoint displacement on 2^k segments over [start, start +
// length], k the smallest with length / 2^k <= resolution. Both ends are 0. At level l (l = 0
// the single midpoint of the whole span) each new midpoint is the mean of its two neighbours
// plus u * roughness^l, u uniform in [-1, 1); the profile is then scaled so that its largest
// |height| is exactly `amplitude` (so "amplitude 0.05" means: no bump higher, no dip deeper
// than 5 cm). The uniform numbers come from SplitMix64 (Steele, Lea, Flood 2014) seeded with
// the terrain seed, top 53 bits times 2^-53: no std::*_distribution (whose output is
// implementation-defined), so the same (seed, amplitude, length, resolution, roughness, start)
// give the same heights, bit for bit, on every platform and in every backend.
//
// The start pad: the profile begins at x = start (default 0.5 m), so the ground under and
// behind a robot standing at x = 0 (the humanoid's feet span about +-0.15 m) is flat at
// ground_height, where it can stand up before it meets the first bump.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace gaitlab {

struct TerrainParams {
  std::uint64_t seed = 0;
  double amplitude = 0.0;    // m, the largest |height|; 0 = flat ground
  double length = 40.0;      // m of fractal profile
  double resolution = 0.05;  // m, the largest spacing allowed between samples
  double roughness = 0.6;    // displacement factor per level, in (0, 1]: larger is rougher
  double start = 0.5;        // m, x where the profile begins (flat pad before it)
};

// "" when the parameters are usable, otherwise why not ("terrain resolution must be ...").
std::string check_terrain_params(const TerrainParams& params);

class Terrain {
 public:
  Terrain() = default;  // flat
  // Heights at x0, x0 + dx, ...; throws std::invalid_argument unless dx > 0, there are at
  // least two heights and all are finite.
  Terrain(double x0, double dx, std::vector<double> heights);

  bool flat() const { return heights_ == nullptr; }
  double x0() const { return x0_; }
  double dx() const { return dx_; }
  double x_end() const { return flat() ? x0_ : x0_ + dx_ * static_cast<double>(size() - 1); }
  std::size_t size() const { return flat() ? 0 : heights_->size(); }
  std::span<const double> heights() const;
  double x_at(std::size_t i) const { return x0_ + dx_ * static_cast<double>(i); }

  // Height (relative to ground_height) at x: linear between samples, 0 outside.
  double height_at(double x) const;
  // dh/dx at x: the slope of the segment holding x, 0 outside (at a sample, the segment to
  // its right).
  double slope_at(double x) const;
  double max_abs_height() const;

  // What made it (for reports); zero for a hand-made or flat terrain.
  const TerrainParams& params() const { return params_; }

 private:
  friend Terrain generate_terrain(const TerrainParams& params);
  double x0_ = 0.0;
  double dx_ = 0.0;
  std::shared_ptr<const std::vector<double>> heights_;  // shared: copies are cheap
  TerrainParams params_;
};

// The fractal profile above; amplitude 0 gives the flat Terrain. Throws std::invalid_argument
// with check_terrain_params' message on bad parameters.
Terrain generate_terrain(const TerrainParams& params);

}  // namespace gaitlab
