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
// The terms that reward walking rather than hopping or skating (gaitlab's, all off by default):
//   progress = "planted"  replaces the least-x term by the centre of mass's advance summed over
//                         the control steps in which a foot is planted (touches the ground and
//                         its lowest contact point moves slower than planted_speed): a skate or
//                         a hop, whose feet slide or fly, earns no progress;
//             - airborne_penalty * (control steps with no body on the ground)
//             + step_length_bonus * (the steps' lengths, m: each step's advance of the front
//                                    foot past the last step's, so longer steps earn more)
//             - energy_cost * (the actuators' work, J: sum over joints and substeps of
//                              |spring torque x joint rate| dt; a gait that costs less wins)
// The front foot, its changes and the steps that earn the bonus are control/step_terms.h's
// (foot_switch_hysteresis and foot_switch_min_advance are its foot_hysteresis and
// step_min_advance). Measured before the min_advance rule, evolution found feet shuffled in
// place (11 changes in 20 s, 0.1 m of progress, best fitness 11) rather than a walk.
//
// end_on_fall (off by default: the paper's robot may get up again) ends a walk-stage episode at
// the first control step with the head low, counting it and every control step the episode had
// left as steps with the head low, and nothing more of progress, steps or energy: the fitness a
// robot that stays down would get, without simulating the rest. Once a genome can stand, most
// of an evolution's time goes into the full 40 s of genomes that fell early (their lying on the
// ground is simulated to the end); a robot that fell and got up, or crawled on, is no walker.
//
// slip_cost (off by default) subtracts slip_cost * (metres the feet slid while loaded: the
// foot slip evaluate reports, measured by physics/probes.h over the episode as far as it ran);
// EpisodeRunner adds it, since it needs the world's ground (evolution/episode.cc).
//
// Jump stage ([fitness] objective = "jump", in place of the walk stage):
//   fitness = apex - fall_penalty * (control steps with the head low after the apex
//                                    + control steps of landing_seconds after it the episode
//                                      does not show)
// where apex is the highest the robot's lowest point rises above the ground (m, at least 0:
// control/step_terms.h's clearance, its largest value over the episode), or with jump_height
// = "com" the highest its centre of mass rises above its height at the episode's start (a
// measure that grows with the crouch-and-push before the feet leave the ground, where the
// clearance is still 0 and gives evolution nothing to climb). A jump that lands on
// its feet and stands scores its height; one that falls after it, or comes at the episode's
// end where its landing cannot be seen, pays as a fall does. The crouch before the take-off
// may lower the head freely. end_on_fall and slip_cost are the walk's.
//
// A physics blow-up (SimulationError: a non-finite State) ends the episode with -infinity, the
// worst fitness, not the fitness so far: a genome that wins by breaking the engine (bodies
// flung forward) must not be rewarded. The evaluator counts these as failures.
#pragma once

#include <string_view>

#include "control/episode.h"
#include "control/step_terms.h"
#include "evolution/config.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

enum class Stage { kStand, kWalk, kJump };

// "stand" / "walk" / "jump".
std::string_view stage_name(Stage stage);
// kStand for generation < stand_generations, else the objective's stage.
Stage stage_for_generation(const FitnessConfig& config, int generation);
// The stage after the stand stage: kWalk or kJump.
Stage objective_stage(const FitnessConfig& config);

// The roles a stage's fitness reads: the head for the stand and jump stages and for the walk's
// fall terms (fall_penalty > 0, end_on_fall); the feet for the walk's foot terms (a foot switch
// bonus or step length bonus, planted progress, a slip cost). A walk without them (fall_penalty
// 0, foot_switch_bonus 0) is the paper's progress of the least x alone, which a robot without
// roles (the wheel robot) can be evolved on.
bool needs_head(const FitnessConfig& config, Stage stage);
bool needs_feet(const FitnessConfig& config);

// The step terms the fitness counts with, from its config.
StepTermsConfig step_terms_config(const FitnessConfig& config);

// An observer of the episode loop (control/episode.h) that keeps the fitness.
class FitnessTracker final : public EpisodeObserver {
 public:
  // Throws std::invalid_argument if the robot has no head (or, for the walk stage, lacks a
  // left or right foot role).
  // episode_steps: the control steps of the whole episode (end_on_fall counts those left).
  FitnessTracker(const RobotDescription& robot, const FitnessConfig& config, Stage stage,
                 double control_dt, int episode_steps);

  void begin(const State& initial, const StepTerms& terms) override;
  // Returns false once the fitness can no longer change (the head dropped in the stand stage,
  // or in the walk stage with end_on_fall).
  bool observe(const EpisodeStep& step) override;
  // The fitness of what has been observed so far.
  double fitness() const;

  int steps() const { return steps_; }
  int low_head_steps() const { return low_steps_; }
  int foot_switches() const { return switches_; }  // steps: the changes that earn the bonus
  int foot_changes() const { return changes_; }    // every change of the front foot
  int airborne_steps() const { return airborne_steps_; }
  double planted_progress() const { return planted_progress_; }  // m
  double step_length() const { return step_length_; }            // m, all steps together
  double energy() const { return energy_; }                      // J
  double apex() const { return apex_; }  // m, jump: the highest jump_height rose

 private:
  void observe_jump(const StepTerms& t);
  double jump_height(const StepTerms& t) const;

  FitnessConfig config_;
  Stage stage_;
  double control_dt_;
  int episode_steps_;
  double start_min_x_ = 0.0;
  double last_min_x_ = 0.0;
  int steps_ = 0;          // control steps observed
  int upright_steps_ = 0;  // stand: steps before the head first dropped
  bool dropped_ = false;
  int low_steps_ = 0;
  int switches_ = 0;
  int changes_ = 0;
  int airborne_steps_ = 0;
  double planted_progress_ = 0.0;
  double step_length_ = 0.0;
  double energy_ = 0.0;
  double apex_ = 0.0;
  double start_com_y_ = 0.0;  // the centre of mass's height at the start (jump_height = "com")
  int steps_since_apex_ = 0;
  int low_since_apex_ = 0;
};

}  // namespace gaitlab
