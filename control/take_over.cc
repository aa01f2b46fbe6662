#include "control/take_over.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "util/error.h"
#include "util/format.h"
#include "util/random.h"

namespace gaitlab {

namespace {

// The seed of the draw of a take-over episode's start, apart from its noise's.
constexpr std::uint64_t kTakeOverStart = 0x74616B656F766572ULL;

// Keeps the State after each control step from step `first` on.
class StateRecorder final : public EpisodeObserver {
 public:
  StateRecorder(int first, std::vector<double>& times, std::vector<BodyState>& states)
      : first_(first), times_(times), states_(states) {}
  void begin(const State&, const StepTerms&) override {}
  bool observe(const EpisodeStep& step) override {
    if (step.index + 1 >= first_) {
      times_.push_back(step.state.time);
      states_.insert(states_.end(), step.state.bodies.begin(), step.state.bodies.end());
    }
    return true;
  }

 private:
  int first_;
  std::vector<double>& times_;
  std::vector<BodyState>& states_;
};

}  // namespace

TakeOverStarts::TakeOverStarts(Episode& episode, Policy& source, const WorldSettings& world,
                               EpisodeSettings settings, std::uint64_t seed, double earliest,
                               double latest)
    : bodies_(episode.robot().bodies.size()) {
  if (!(earliest > 0.0 && earliest <= latest)) {
    throw Error("take-over states from " + format_double(earliest) + " s to " +
                format_double(latest) + " s: the earliest must be > 0 and at most the latest");
  }
  settings.seconds = latest;
  const int first = episode_control_steps(earliest, world.control_dt);
  StateRecorder recorder(first, times_, states_);
  const EpisodeOutcome outcome = episode.run(&source, world, settings, seed, {&recorder});
  if (times_.empty()) {
    throw Error("the controller to take over from failed at " +
                format_double(outcome.steps * world.control_dt) + " s, before the earliest " +
                "take-over time (" + format_double(earliest) + " s): " + outcome.error);
  }
}

std::span<const BodyState> TakeOverStarts::state(int index) const {
  return std::span<const BodyState>(states_).subspan(static_cast<std::size_t>(index) * bodies_,
                                                     bodies_);
}

int TakeOverStarts::pick(std::uint64_t seed) const {
  std::mt19937_64 rng(splitmix64(seed ^ kTakeOverStart));
  const int n = count();
  // floor(u n) with u in [0, 1): every index equally likely up to 2^-53.
  return std::min(n - 1, static_cast<int>(uniform01(rng) * n));
}

}  // namespace gaitlab
