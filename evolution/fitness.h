// The seed paper's staged fitness, computed from the State stream of one episode.
//
// Stand stage (generations 0 .. stand_generations-1, the paper's first 60): how long the head
// stays above head_height_fraction (90%) of its start height, in seconds. The start height is
// the head body's y in the State right after reset. "Stays" means until the first control
// step at which it is below: the fitness is control_dt times the number of control steps
// before that one (so a robot that never drops scores the whole episode, 40 s). Once the head
// has dropped the fitness cannot change, so the episode ends there (observe() returns false).
//
// Walk stage (every later generation):
//   fitness = (min over bodies of x at the end) - (the same at the start)
//             - fall_penalty * (control steps with the head below 90% of its start height)
//             + foot_switch_bonus * (steps: changes of which foot is in front that move the
//                                    front foot forward, see below).
// "x of a body" is its origin's x (the State's x). The paper uses the final minimum x itself;
// subtracting the start value only shifts every genome by the same constant, so the ranking is
// the paper's, and the number reads as metres of progress.
// Front foot: d = x(left foot) - x(right foot). The order becomes "left in front" when
// d > hysteresis and "right in front" when d < -hysteresis; in between it keeps its previous
// value, so jitter around d = 0 does not count. The first time an order is established is not
// a change (the feet start side by side); every later flip is one change (foot_changes()).
// A change earns the bonus (is a step, foot_switches()) only if the foot now in front is at
// least foot_switch_min_advance ahead of where the front foot was at the last step (or when
// the order was first established); then that position is the new mark. So a walk's every
// step counts (the new front foot lands a step length ahead of the old one), while feet
// shuffled back and forth in place, which flip the order as often as they like, earn nothing
// after the first: measured before this rule, evolution found such jitter (11 changes in
// 20 s, 0.1 m of progress, best fitness 11) rather than a walk.
//
// A physics blow-up (SimulationError: a non-finite State) ends the episode with -infinity, the
// worst fitness, not the fitness so far: a genome that wins by breaking the engine (bodies
// flung forward) must not be rewarded. The evaluator counts these as failures.
#pragma once

#include <string_view>

#include "evolution/config.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

enum class Stage { kStand, kWalk };

// "stand" / "walk".
std::string_view stage_name(Stage stage);
// kStand for generation < stand_generations, else kWalk.
Stage stage_for_generation(const FitnessConfig& config, int generation);

class FitnessTracker {
 public:
  // Throws std::invalid_argument if the robot has no head (or, for the walk stage, lacks a
  // left or right foot role).
  FitnessTracker(const RobotDescription& robot, const FitnessConfig& config, Stage stage,
                 double control_dt);

  // The State right after reset.
  void begin(const State& initial);
  // The State after each control step. Returns false once the fitness can no longer change.
  bool observe(const State& state);
  // The fitness of what has been observed so far.
  double fitness() const;

  int steps() const { return steps_; }
  int low_head_steps() const { return low_steps_; }
  int foot_switches() const { return switches_; }  // steps: the changes that earn the bonus
  int foot_changes() const { return changes_; }    // every change of the front foot
  double head_threshold() const { return head_threshold_; }

 private:
  static double min_x(const State& state);

  FitnessConfig config_;
  Stage stage_;
  double control_dt_;
  int head_ = -1, left_foot_ = -1, right_foot_ = -1;
  double head_threshold_ = 0.0;
  double start_min_x_ = 0.0;
  double last_min_x_ = 0.0;
  int steps_ = 0;          // control steps observed
  int upright_steps_ = 0;  // stand: steps before the head first dropped
  bool dropped_ = false;
  int low_steps_ = 0;
  int foot_order_ = 0;  // +1 left in front, -1 right in front, 0 not yet established
  int switches_ = 0;
  int changes_ = 0;
  double mark_x_ = 0.0;  // x of the front foot at the last step (or when first established)
};

}  // namespace gaitlab
