// Take-over episodes: an episode that starts from a state another controller led the robot
// into, so that a controller learns to take over from it (a jump from anywhere in a walk, a
// walk on from wherever a jump lands: the seed paper's switch "regardless of which state the
// robot is in"). The other controller's episode is run once and its states kept; each
// take-over episode starts from one of them, chosen by the episode's seed, at the time it had
// there, so that a controller with a clock takes over in the phase it will meet when it is
// switched in (control/switching_policy.h: the controllers share the episode's clock).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "control/episode.h"

namespace gaitlab {

class TakeOverStarts {
 public:
  // Runs `source`'s episode in `episode` on `world` with `settings` (its stride and noise;
  // `seed` feeds the noise) for `latest` seconds, and keeps the State after each control step
  // from `earliest` to `latest` seconds (0 < earliest <= latest, rounded to control steps).
  // Throws Error when the episode fails (a SimulationError) before `earliest`; when it fails
  // later, the states before the failure are kept.
  TakeOverStarts(Episode& episode, Policy& source, const WorldSettings& world,
                 EpisodeSettings settings, std::uint64_t seed, double earliest, double latest);

  // How many states there are to start from; the source episode's time of each and its bodies.
  int count() const { return static_cast<int>(times_.size()); }
  double time(int index) const { return times_[static_cast<std::size_t>(index)]; }
  std::span<const BodyState> state(int index) const;
  // State `index` as an episode's start: its bodies at its time.
  EpisodeStart start(int index) const { return {state(index), time(index)}; }
  // The state a take-over episode of `seed` starts in: one of count(), uniformly, drawn from a
  // generator of its own seeded by the episode's seed (the episode's noise draws are not
  // changed by it).
  int pick(std::uint64_t seed) const;

 private:
  std::size_t bodies_;
  std::vector<double> times_;      // the source episode's time of each state
  std::vector<BodyState> states_;  // count() x bodies_
};

}  // namespace gaitlab
