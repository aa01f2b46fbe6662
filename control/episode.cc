#include "control/episode.h"

#include <cmath>
#include <limits>
#include <random>

#include "control/start_pose.h"
#include "physics/error.h"
#include "util/error.h"
#include "util/format.h"
#include "util/interrupt.h"
#include "util/random.h"

namespace gaitlab {

namespace {
// The seeds of the noise generators other than the state noise's (which is `seed` itself).
constexpr std::uint64_t kFeatureNoise = 0x6665617475726573ULL;
constexpr std::uint64_t kTorqueNoise = 0x746F727175657321ULL;
constexpr std::uint64_t kPoseNoise = 0x706F736521212121ULL;
}  // namespace

Episode::Episode(const RobotDescription& robot, std::unique_ptr<PhysicsBackend> backend,
                 const StepTermsConfig& terms)
    : robot_(robot), sim_(std::move(backend)), terms_(robot, terms) {}

void Episode::reset(const WorldSettings& world, const EpisodeSettings& settings, std::uint64_t seed,
                    const EpisodeStart& start) {
  if (!start.bodies.empty()) {
    sim_.reset(robot_, world, start.bodies, start.time);
  } else if (settings.pose_noise > 0.0 || settings.stride != 0.0) {
    // The stride first (legs apart, standing on this episode's ground), then the tilt.
    initial_ = settings.stride != 0.0 ? stride_pose(robot_, world, settings.stride)
                                      : description_pose(robot_);
    if (settings.pose_noise > 0.0) {
      std::mt19937_64 pose_rng(splitmix64(seed ^ kPoseNoise));
      double tilt = 0.0;
      fill_gaussian(pose_rng, settings.pose_noise, std::span<double>(&tilt, 1));
      initial_ = tilted_pose(robot_, world, std::move(initial_), tilt);
    }
    sim_.reset(robot_, world, initial_);
  } else {
    sim_.reset(robot_, world);
  }
}

int episode_control_steps(double seconds, double control_dt) {
  if (seconds == 0.0) return 0;  // the reset alone: a probe that the world can be built
  const double steps = std::round(seconds / control_dt);
  if (!(seconds >= control_dt)) {
    throw Error("an episode of " + format_double(seconds) +
                " s is shorter than one control step (control_dt " + format_double(control_dt) +
                " s)");
  }
  if (!(steps <= std::numeric_limits<int>::max())) {
    throw Error("an episode of " + format_double(seconds) + " s at control_dt " +
                format_double(control_dt) + " s is " + format_double(steps) +
                " control steps, more than the " + std::to_string(std::numeric_limits<int>::max()) +
                " an episode can count");
  }
  return static_cast<int>(steps);
}

EpisodeOutcome Episode::run(Policy* policy, const WorldSettings& world,
                            const EpisodeSettings& settings, std::uint64_t seed,
                            std::span<EpisodeObserver* const> observers,
                            const EpisodeStart& start) {
  if (begin(policy, world, settings, seed, observers, start)) {
    while (advance()) {
    }
  }
  return outcome_;
}

bool Episode::begin(Policy* policy, const WorldSettings& world, const EpisodeSettings& settings,
                    std::uint64_t seed, std::span<EpisodeObserver* const> observers,
                    const EpisodeStart& start) {
  running_ = false;
  outcome_ = {};
  state_rng_.seed(seed);
  feature_rng_.seed(splitmix64(seed ^ kFeatureNoise));
  torque_rng_.seed(splitmix64(seed ^ kTorqueNoise));
  steps_ = episode_control_steps(settings.seconds, world.control_dt);
  try {
    reset(world, settings, seed, start);
  } catch (const std::invalid_argument&) {
    throw;  // the start pose's own problem: a setup error, not the episode's
  } catch (const SimulationError& e) {
    outcome_.failed = true;
    outcome_.error = e.what();
    return false;
  }
  policy_ = policy;
  settings_ = settings;
  observers_.assign(observers.begin(), observers.end());
  const bool feature_noise = policy != nullptr && settings.feature_noise > 0.0;
  feature_noise_.assign(feature_noise ? static_cast<std::size_t>(policy->feature_count()) : 0, 0.0);
  if (policy != nullptr) policy->set_ground(world);
  terms_.set_ground(world);
  const StepTerms& begun = terms_.begin(sim_.state());
  for (EpisodeObserver* o : observers_) o->begin(sim_.state(), begun);
  running_ = steps_ > 0;
  if (running_) draw_step_noise();
  return true;
}

void Episode::draw_step_noise() {
  if (!feature_noise_.empty()) fill_gaussian(feature_rng_, settings_.feature_noise, feature_noise_);
  if (settings_.torque_noise > 0.0)
    fill_gaussian(torque_rng_, settings_.torque_noise, sim_.extra_torques());
  seen_ = &sim_.state();
  if (policy_ != nullptr && settings_.state_noise > 0.0) {
    // What the policy sees: every body's pose and velocity with N(0, noise) added.
    noisy_ = sim_.state();
    draws_.resize(noisy_.bodies.size() * 6);
    fill_gaussian(state_rng_, settings_.state_noise, draws_);
    std::size_t d = 0;
    for (BodyState& b : noisy_.bodies) {
      for (double* v : {&b.x, &b.y, &b.angle, &b.vx, &b.vy, &b.omega}) *v += draws_[d++];
    }
    seen_ = &noisy_;
  }
}

bool Episode::advance() {
  if (!running_) return false;
  running_ = false;  // until the step has gone through
  // A signal the program catches (util/interrupt.h: render, evolve under mpirun) ends the
  // episode within a control step, by an InterruptedError that no result hides.
  throw_if_interrupted();
  try {
    if (policy_ != nullptr) policy_->act(*seen_, sim_.springs(), feature_noise_);
    sim_.step();
    const int k = outcome_.steps++;
    const StepTerms& terms = terms_.observe(sim_.state(), sim_.step_energy());
    const EpisodeStep step{k, sim_.state(), sim_.springs(), terms};
    bool go_on = true;
    for (EpisodeObserver* o : observers_) go_on = o->observe(step) && go_on;
    if (!go_on) {
      outcome_.stopped = true;
      return false;
    }
  } catch (const SimulationError& e) {
    outcome_.failed = true;
    outcome_.error = e.what();
    return false;
  }
  running_ = outcome_.steps < steps_;
  if (running_) draw_step_noise();
  return running_;
}

}  // namespace gaitlab
