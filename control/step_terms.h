// The per-control-step quantities every objective is made of: the walk fitness of the seed
// paper (progress of the least x, steps with the head low, steps of the feet), the terms that
// reward walking rather than hopping or skating (time airborne, progress while a foot is
// planted, step length, energy), and, later, the rewards of the Q-learners. Computed here,
// once, from the engine-neutral State after each control step, so that the evolver, the
// learners and the programs that score a controller count the same things the same way.
//
//   min_x         least x of any body's origin (the paper's progress: "the final minimum x
//                 position of any body part")
//   com_x         x of the centre of mass of the moving bodies
//   head_low      the head is below head_height_fraction of its start height
//   front_foot    +1 when the left foot is ahead, -1 the right, 0 not yet established. With
//                 d = x(left foot) - x(right foot), the order becomes "left" when
//                 d > foot_hysteresis and "right" when d < -foot_hysteresis; in between it
//                 keeps its previous value, so jitter around d = 0 does not count.
//   foot_changed  the order flipped at this step (the first order established is not a flip)
//   stepped       the flip moved the front foot at least step_min_advance past where the
//                 front foot was at the last step (or when the order was first established);
//                 that position is then the new mark. So a walk's every step counts, feet
//                 shuffled in place earn nothing after the first.
//   step_length   the advance of that step over the last mark (0 when not stepped)
//   airborne      no body touches the ground
//   planted       a foot touches the ground and its lowest contact point moves horizontally
//                 slower than planted_speed: it stands, it does not slide
//   com_dx        com_x now minus com_x at the previous step
//   energy        J, the actuators' work in the step (Simulation::step_energy)
//   clearance     m, how far the robot's lowest point is above the ground: the least, over the
//                 moving bodies, of minus physics/geometry.h's ground_penetration (negative
//                 while a body presses into the ground); measured only when the config asks
//                 (the jump objective), 0 otherwise
#pragma once

#include "physics/settings.h"
#include "physics/state.h"
#include "robots/description.h"

namespace gaitlab {

struct StepTermsConfig {
  double head_height_fraction = 0.9;  // the paper's 90%
  double foot_hysteresis = 0.05;      // m
  double step_min_advance = 0.1;      // m
  double planted_speed = 0.05;        // m/s, a contact point slower than this stands
  bool clearance = false;             // measure the clearance and com_y (the jump objective's)
};

struct StepTerms {
  double min_x = 0.0;
  double com_x = 0.0;
  bool head_low = false;
  int front_foot = 0;
  bool foot_changed = false;
  bool stepped = false;
  double step_length = 0.0;
  bool airborne = false;
  bool planted = false;
  double com_dx = 0.0;
  double energy = 0.0;
  double clearance = 0.0;
  double com_y = 0.0;  // the centre of mass's height (with StepTermsConfig::clearance)
};

class StepTermsTracker {
 public:
  // The head and feet are found by their roles; a robot without them has head_low and the
  // foot terms always false (the objectives that need them check for the roles).
  StepTermsTracker(const RobotDescription& robot, const StepTermsConfig& config);

  // The ground the clearance is measured from (the episode's world, which must outlive the
  // episode); flat ground at height 0 until set.
  void set_ground(const WorldSettings& world) { world_ = &world; }
  // The State right after reset; returns its terms (nothing has happened yet).
  const StepTerms& begin(const State& initial);
  // The State after a control step, and the actuators' work in it.
  const StepTerms& observe(const State& state, double energy);

  const StepTerms& terms() const { return terms_; }
  double head_threshold() const { return head_threshold_; }
  const StepTermsConfig& config() const { return config_; }
  bool has_head() const { return head_ >= 0; }
  bool has_feet() const { return left_ >= 0 && right_ >= 0; }

 private:
  void measure(const State& state);
  bool foot_planted(const State& state, int foot) const;
  double clearance(const State& state) const;

  const RobotDescription& robot_;
  StepTermsConfig config_;
  int head_ = -1, left_ = -1, right_ = -1;
  double head_threshold_ = 0.0;
  double mark_x_ = 0.0;  // x of the front foot at the last step (or when first established)
  const WorldSettings* world_ = &kFlatGround;
  static const WorldSettings kFlatGround;
  StepTerms terms_;
};

// The centre of mass of the robot's moving bodies (each at its own centre of mass), and its x.
Vec2 center_of_mass(const RobotDescription& robot, const State& state);
double center_of_mass_x(const RobotDescription& robot, const State& state);

}  // namespace gaitlab
