// Scoring a controller after a run: what the campaign (scripts/campaign) counts, for one
// episode of the episode loop (control/episode.h), exactly as in evolution (EpisodeRunner)
// but never ended early. From the step terms (control/step_terms.h) after every control step:
//   upright_s      time until the head first drops below head_height_fraction of its start
//                  height (the stand fitness: control_dt times the control steps before the
//                  first low one; the whole episode if it never drops);
//   head_high_s    total time with the head at or above that height;
//   distance_m     centre of mass x at the end minus at the start (mass-weighted over the
//                  movable bodies, each at its own centre of mass);
//   min_x_m        min over bodies of x at the end minus the same at the start (the walk
//                  fitness's progress term);
//   foot_changes   changes of which foot is in front (step_terms.h's rule);
//   steps          the changes that earn the walk fitness's bonus;
//   foot_slip_m    how far the feet slid while loaded (physics/probes.h's foot_slip_m: the
//                  horizontal travel of each loaded foot's material point under its contacts,
//                  both feet): a walk plants its feet, a skate slides them;
//   airborne_s     time with no body touching the ground (a hop);
//   energy_j       the actuators' work over the episode (control/step_terms.h).
// A physics blow-up ends the episode: failed = true, the error kept, the figures so far (and
// distance_m, min_x_m 0). A robot without a head role has no upright_s and head_high_s, one
// without the feet roles no foot changes, steps or slip (0): the wheel robot is scored by its
// distance.
#pragma once

#include <optional>
#include <string>

#include "control/episode.h"
#include "physics/probes.h"
#include "physics/settings.h"

namespace gaitlab {

struct EpisodeScore {
  double seconds = 0.0;  // simulated
  // Empty for a robot without a head (the wheel robot): nothing there can drop.
  std::optional<double> upright_s;
  std::optional<double> head_high_s;
  double distance_m = 0.0;
  double min_x_m = 0.0;
  int foot_changes = 0;
  int steps = 0;
  double foot_slip_m = 0.0;
  double airborne_s = 0.0;
  double energy_j = 0.0;
  bool failed = false;
  std::string error;
};

// Runs one episode of `settings` (noise included, if any) on `episode` with `policy` and
// scores it. `seed` feeds the noise. The episode's step terms (its StepTermsConfig) say what
// a low head, a foot change and a step are.
EpisodeScore score_episode(Episode& episode, Policy& policy, const WorldSettings& world,
                           const EpisodeSettings& settings, std::uint64_t seed = 0);

}  // namespace gaitlab
