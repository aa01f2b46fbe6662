#include "evolution/score.h"

#include <stdexcept>

namespace gaitlab {
namespace {

class Scorer final : public EpisodeObserver {
 public:
  Scorer(const RobotDescription& robot, const WorldSettings& world)
      : dt_(world.control_dt),
        probes_(robot, world),
        has_head_(robot.body_with_role(BodyRole::kHead) >= 0) {}

  void begin(const State& initial, const StepTerms& t) override {
    start_com_ = t.com_x;
    start_min_x_ = t.min_x;
    probes_.observe(initial);
  }
  bool observe(const EpisodeStep& step) override {
    const StepTerms& t = step.terms;
    ++steps_;
    dropped_ = dropped_ || t.head_low;
    upright_steps_ += dropped_ ? 0 : 1;
    high_steps_ += t.head_low ? 0 : 1;
    score_.foot_changes += t.foot_changed ? 1 : 0;
    score_.steps += t.stepped ? 1 : 0;
    airborne_steps_ += t.airborne ? 1 : 0;
    score_.energy_j += t.energy;
    end_com_ = t.com_x;
    end_min_x_ = t.min_x;
    probes_.observe(step.state);
    return true;
  }
  EpisodeScore finish(const EpisodeOutcome& outcome) {
    score_.seconds = steps_ * dt_;
    if (has_head_) {
      score_.upright_s = upright_steps_ * dt_;
      score_.head_high_s = high_steps_ * dt_;
    }
    score_.airborne_s = airborne_steps_ * dt_;
    score_.foot_slip_m = probes_.metrics().foot_slip_m.value_or(0.0);
    score_.failed = outcome.failed;
    score_.error = outcome.error;
    if (!outcome.failed && steps_ > 0) {
      score_.distance_m = end_com_ - start_com_;
      score_.min_x_m = end_min_x_ - start_min_x_;
    }
    return score_;
  }

 private:
  double dt_;
  EpisodeScore score_;
  ArtefactProbes probes_;
  int steps_ = 0, upright_steps_ = 0, high_steps_ = 0, airborne_steps_ = 0;
  bool dropped_ = false;
  bool has_head_;
  double start_com_ = 0.0, start_min_x_ = 0.0, end_com_ = 0.0, end_min_x_ = 0.0;
};

}  // namespace

EpisodeScore score_episode(Episode& episode, Policy& policy, const WorldSettings& world,
                           const EpisodeSettings& settings, std::uint64_t seed) {
  Scorer scorer(episode.robot(), world);
  const EpisodeOutcome outcome = episode.run(&policy, world, settings, seed, {&scorer});
  return scorer.finish(outcome);
}

}  // namespace gaitlab
