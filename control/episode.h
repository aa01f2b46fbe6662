// The one episode loop: a fresh world, its start pose, then control steps (the policy chooses
// springs from what it sees, the Simulation runs the substeps and the foot anchoring), with the
// episode's noise, and after every control step a call to each observer with the State, the
// springs chosen and the step's terms (control/step_terms.h). The fitness of the evolver, the
// scores of evaluate, the trajectory of simulate, the frames of render and robustness's falls
// are observers of this loop; the Q-learners and the live viewer will be too. Nothing else
// steps an episode.
//
// Randomness: every draw of an episode comes from its seed, one generator per kind of noise
// (so turning one on does not change the others' draws): the state noise from
// std::mt19937_64(seed), the feature, torque and pose noise from generators seeded with
// splitmix64(seed ^ a constant of their own).
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "control/step_terms.h"
#include "physics/simulation.h"
#include "robots/description.h"

namespace gaitlab {

// How long an episode is, the noise on what the policy sees and does, and how it starts.
//   state_noise    N(0, s) on every body's x, y, angle, vx, vy, omega in the State the policy
//                  sees (its features are then computed from the noisy State)
//   feature_noise  N(0, s) on each feature the policy sees (sensor noise, after the features)
//   torque_noise   N(0, s) N m extra torque per joint, drawn each control step and held for it
//                  (added after the spring's clamp: a disturbance, not a weaker actuator)
//   pose_noise     the whole robot starts tilted by N(0, s) radians about the point between
//                  its feet (lifted, if need be, so that nothing starts inside the ground)
//   stride         radians; the start pose has the left hip at +stride/2 and the right at
//                  -stride/2, standing on the ground (control/start_pose.h); 0 = the
//                  description's pose. With pose_noise as well, the stride pose is tilted.
struct EpisodeSettings {
  double seconds = 40.0;  // rounded to whole control steps
  double state_noise = 0.0;
  double feature_noise = 0.0;
  double torque_noise = 0.0;
  double pose_noise = 0.0;
  double stride = 0.0;
};

// What acts in an episode: from the State it sees, one spring per joint for the next control
// step. The Controller (a network) is one; the Q-learners' policies will be others.
class Policy {
 public:
  virtual ~Policy() = default;
  // How many features it reads (the size of the feature noise it takes); 0 for none.
  virtual int feature_count() const = 0;
  // The episode's ground, after its reset (terrain features read it).
  virtual void set_ground(const WorldSettings& settings) = 0;
  // `feature_noise` is empty or holds feature_count() values to add to the features.
  virtual void act(const State& seen, std::span<SpringCommand> springs,
                   std::span<const double> feature_noise) = 0;
};

// Where a take-over episode starts (control/take_over.h): a state another episode reached, at
// its time. Empty bodies: the settings' start pose, at time 0.
struct EpisodeStart {
  std::span<const BodyState> bodies;  // one per body
  double time = 0.0;                  // s, the world's clock at the start
};

// One control step as an observer sees it.
struct EpisodeStep {
  int index = 0;                           // 0 for the first control step
  const State& state;                      // the world after the step (not the noisy one)
  std::span<const SpringCommand> springs;  // what the policy chose for the step
  const StepTerms& terms;                  // the step's terms
};

class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  // The State right after the reset, and its terms.
  virtual void begin(const State& initial, const StepTerms& terms) = 0;
  // After each control step; returning false ends the episode there.
  virtual bool observe(const EpisodeStep& step) = 0;
};

struct EpisodeOutcome {
  int steps = 0;         // control steps simulated
  bool stopped = false;  // an observer ended it early
  bool failed = false;   // a SimulationError (a non-finite state) ended it
  std::string error;     // its message
};

// The control steps of an episode of `seconds` at control period `control_dt`: the nearest
// whole number, so an episode that is not a multiple of control_dt runs at most half a step
// longer or shorter (5 s at 1/60 s is 300.00000000000006 steps: a multiple in decimal rarely is
// one in binary). 0 s is no step (the reset alone: EpisodeRunner probes its world so). Throws
// Error when a longer episode is shorter than one control step (it would run none, or one that
// lasts longer than asked: control_dt 10 on a 5 s episode) or has more steps than an int
// counts (NaN and infinities fail both).
int episode_control_steps(double seconds, double control_dt);

class Episode {
 public:
  // `robot` must outlive the episode.
  Episode(const RobotDescription& robot, std::unique_ptr<PhysicsBackend> backend,
          const StepTermsConfig& terms = {});

  // Runs one episode of `settings.seconds` in `world` with `policy` acting (nullptr: a passive
  // robot, springs of zero stiffness), `seed` feeding its noise. The start pose's own
  // problems (a stride outside the hips' limits) throw std::invalid_argument before anything
  // runs; a SimulationError during the episode ends it (outcome.failed); a signal caught by
  // util/interrupt.h throws InterruptedError within a control step.
  // `start`, when it has bodies: the episode starts in that state at its time (a take-over
  // episode, control/take_over.h; its control steps run from there), and the settings' stride
  // and pose_noise are not applied.
  EpisodeOutcome run(Policy* policy, const WorldSettings& world, const EpisodeSettings& settings,
                     std::uint64_t seed, std::span<EpisodeObserver* const> observers,
                     const EpisodeStart& start = {});
  EpisodeOutcome run(Policy* policy, const WorldSettings& world, const EpisodeSettings& settings,
                     std::uint64_t seed, std::initializer_list<EpisodeObserver*> observers,
                     const EpisodeStart& start = {}) {
    return run(policy, world, settings, seed,
               std::span<EpisodeObserver* const>(observers.begin(), observers.size()), start);
  }

  // The same loop a control step at a time, for a caller that hands actions in from outside
  // (the Python environment, python/): begin() is run()'s reset, each advance() one of its
  // control steps, and begin() followed by advance() until it returns false is run() itself,
  // with the same random draws in the same order. Each step's noise is drawn at the end of the
  // step before it (at begin() for the first), so that what the policy will see next (seen(),
  // seen_feature_noise()) can be read between steps. The pointers must outlive the episode's
  // steps. begin() returns false when the reset failed (outcome().failed).
  bool begin(Policy* policy, const WorldSettings& world, const EpisodeSettings& settings,
             std::uint64_t seed, std::span<EpisodeObserver* const> observers,
             const EpisodeStart& start = {});
  // One control step; false once the episode has ended (its time, an observer, a failure).
  bool advance();
  // Whether another advance() would run a step.
  bool running() const { return running_; }
  const EpisodeOutcome& outcome() const { return outcome_; }
  // What the policy sees at the next control step: the State with the step's state noise, and
  // the feature noise it will be given (empty without). Once the episode has ended, the State
  // itself and no feature noise.
  const State& seen() const { return running_ && seen_ != nullptr ? *seen_ : sim_.state(); }
  std::span<const double> seen_feature_noise() const {
    return running_ ? std::span<const double>(feature_noise_) : std::span<const double>();
  }

  Simulation& simulation() { return sim_; }
  const Simulation& simulation() const { return sim_; }
  const RobotDescription& robot() const { return robot_; }

 private:
  void reset(const WorldSettings& world, const EpisodeSettings& settings, std::uint64_t seed,
             const EpisodeStart& start);

  // Draws the next control step's noise and sets seen_.
  void draw_step_noise();

  const RobotDescription& robot_;
  Simulation sim_;
  StepTermsTracker terms_;
  State noisy_;                // the State the policy sees when state_noise > 0
  std::vector<double> draws_;  // the state noise of one step
  std::vector<double> feature_noise_;
  std::vector<BodyState> initial_;  // the start pose when stride != 0 or pose_noise > 0
  // The running episode's (begin() to the last advance()).
  Policy* policy_ = nullptr;
  EpisodeSettings settings_;
  std::vector<EpisodeObserver*> observers_;
  std::mt19937_64 state_rng_, feature_rng_, torque_rng_;
  const State* seen_ = nullptr;
  int steps_ = 0;
  bool running_ = false;
  EpisodeOutcome outcome_;
};

}  // namespace gaitlab
