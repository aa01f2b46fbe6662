// Scoring a controller after a run: what the experiment counts, for one episode.
//
// One episode from the robot's start pose (a fresh world; `initial` when given, e.g. the
// stride_pose() of a run with [episode] stride), `seconds` long, the controller
// acting every control step, exactly as in evolution (EpisodeRunner) but without noise and
// without ending early. Measured from the State after every control step:
//   upright_s      time until the head first drops below head_height_fraction of its start
//                  height (the stand fitness: control_dt times the control steps before the
//                  first low one; the whole episode if it never drops);
//   head_high_s    total time with the head at or above that height;
//   distance_m     centre of mass x at the end minus at the start (mass-weighted over the
//                  movable bodies, each at its own centre of mass);
//   min_x_m        min over bodies of x at the end minus the same at the start (the walk
//                  fitness's progress term);
//   foot_changes   changes of which foot is in front, with the walk fitness's rule
//                  (evolution/fitness.h: |x(left foot) - x(right foot)| must pass
//                  foot_hysteresis; the first order established is not a change);
//   steps          the changes that earn the walk fitness's bonus: the new front foot at
//                  least foot_min_advance ahead of the front foot at the last step.
// A physics blow-up ends the episode: failed = true, the error kept, the figures so far.
#pragma once

#include <string>
#include <vector>

#include "control/controller.h"
#include "physics/simulation.h"
#include "robots/description.h"

namespace gaitlab {

struct ScoreOptions {
  double seconds = 40.0;              // the paper's episode
  double head_height_fraction = 0.9;  // the paper's 90%
  double foot_hysteresis = 0.05;      // m, the fitness's default
  double foot_min_advance = 0.1;      // m, the fitness's default
  std::vector<BodyState> initial;     // the start pose; empty = the description's
};

struct EpisodeScore {
  double seconds = 0.0;  // simulated
  double upright_s = 0.0;
  double head_high_s = 0.0;
  double distance_m = 0.0;
  double min_x_m = 0.0;
  int foot_changes = 0;
  int steps = 0;
  bool failed = false;
  std::string error;
};

// Runs the episode on `sim` (reset here with robot and settings). Throws std::invalid_argument
// if the robot lacks a head or a foot role.
EpisodeScore score_episode(Simulation& sim, const RobotDescription& robot,
                           const WorldSettings& settings, Controller& controller,
                           const ScoreOptions& options);

}  // namespace gaitlab
