// Portable, order-independent random numbers for evolution. Every random draw of a run comes
// from a generator seeded by derive_seed(run seed, stream, generation, index), so what genome
// i of generation g gets does not depend on which thread handled it or in which order, and a
// resumed run draws exactly what the uninterrupted one would have drawn.
//
// Why not std::normal_distribution: its algorithm (and so its output for a given engine state)
// is implementation-defined and differs between libstdc++ and libc++. std::mt19937_64's output
// is fixed by the standard; the uniform and Gaussian transforms here are spelled out.
#pragma once

#include <cstdint>
#include <random>
#include <span>

namespace gaitlab {

// SplitMix64's finaliser (Steele, Lea, Flood 2014; the seeding generator of xoshiro): a
// bijective 64-bit mix whose every output bit depends on every input bit.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

// What a derived seed is for; part of the derivation, so the streams never coincide.
enum class SeedStream : std::uint64_t {
  kInitial = 1,   // the initial genomes (generation 0)
  kMutation = 2,  // the Gaussian noise and the crossover choices of one genome
  kEpisode = 3,   // anything random inside one episode (state, feature, torque, pose noise)
  kTerrain = 4,   // the terrains of one generation (evolution/config.h, TerrainConfig)
  kLearner = 5,   // a learner's draws in one episode (ascent restarts, exploration, batches)
};

// seed = splitmix64(splitmix64(splitmix64(splitmix64(run) ^ stream) ^ generation) ^ index).
constexpr std::uint64_t derive_seed(std::uint64_t run_seed, SeedStream stream,
                                    std::uint64_t generation, std::uint64_t index) {
  std::uint64_t h = splitmix64(run_seed);
  h = splitmix64(h ^ static_cast<std::uint64_t>(stream));
  h = splitmix64(h ^ generation);
  return splitmix64(h ^ index);
}

// A uniform double in [0, 1): the top 53 bits of one 64-bit draw, times 2^-53.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Fills `out` with independent N(0, sigma) draws by the Box-Muller transform, two per pair of
// uniform draws: u1 in (0, 1] (so log(u1) is finite), u2 in [0, 1);
// z0 = sqrt(-2 ln u1) cos(2 pi u2), z1 = sqrt(-2 ln u1) sin(2 pi u2). The bits depend only on
// the engine and the C library's log/cos/sin (the same on every glibc build).
void fill_gaussian(std::mt19937_64& rng, double sigma, std::span<double> out);

// Adds N(0, sigma) to every element of `values` (the mutation step), drawn as fill_gaussian.
void add_gaussian(std::mt19937_64& rng, double sigma, std::span<double> values);

}  // namespace gaitlab
