// The episode loop a control step at a time (Episode::begin, advance): the same episode as
// Episode::run, bit for bit, and what it says the policy will see next.
#include "control/episode.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "control/controller_file.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"

namespace gaitlab {
namespace {

const std::string kSource = GAITLAB_SOURCE_DIR;

const RobotDescription& humanoid() {
  static const RobotDescription robot = load_robot(kSource + "/robots/models/humanoid.toml");
  return robot;
}

std::unique_ptr<Policy> walker() {
  const std::string file = kSource + "/robots/controllers/humanoid/walker-1.controller.toml";
  return make_policy(load_controller(file, humanoid()), humanoid());
}

EpisodeSettings noisy(double seconds) {
  EpisodeSettings s;
  s.seconds = seconds;
  s.state_noise = 0.01;
  s.feature_noise = 0.01;
  s.torque_noise = 0.5;
  s.pose_noise = 0.01;
  return s;
}

// Every body's pose and velocity after every step, as numbers.
class Trace final : public EpisodeObserver {
 public:
  void begin(const State& initial, const StepTerms&) override { add(initial); }
  bool observe(const EpisodeStep& step) override {
    add(step.state);
    return step.index + 1 < stop_after;
  }
  void add(const State& s) {
    for (const BodyState& b : s.bodies)
      values.insert(values.end(), {b.x, b.y, b.angle, b.vx, b.vy, b.omega});
  }
  int stop_after = 1 << 30;
  std::vector<double> values;
};

// Wraps a policy and keeps what it was shown: the first body's x and the feature noise.
class Witness final : public Policy {
 public:
  explicit Witness(Policy& inner) : inner_(inner) {}
  int feature_count() const override { return inner_.feature_count(); }
  void set_ground(const WorldSettings& w) override { inner_.set_ground(w); }
  void act(const State& seen, std::span<SpringCommand> springs,
           std::span<const double> noise) override {
    seen_x.push_back(seen.bodies[0].x);
    noise_sum.push_back(noise.empty() ? 0.0 : noise[0] + noise.back());
    inner_.act(seen, springs, noise);
  }
  std::vector<double> seen_x, noise_sum;

 private:
  Policy& inner_;
};

TEST(EpisodeSteps, BeginAndAdvanceAreRunBitForBitOnEveryEngine) {
  const WorldSettings world = world_for(humanoid());
  for (const std::string& backend : backend_names()) {
    SCOPED_TRACE(backend);
    const std::unique_ptr<Policy> a = walker(), b = walker();
    Trace ran, stepped;
    Episode one(humanoid(), make_backend(backend));
    const EpisodeOutcome outcome = one.run(a.get(), world, noisy(1.0), 7, {&ran});
    Episode two(humanoid(), make_backend(backend));
    EpisodeObserver* const observers[] = {&stepped};
    ASSERT_TRUE(two.begin(b.get(), world, noisy(1.0), 7, observers));
    int steps = 0;
    while (two.running()) {
      two.advance();
      ++steps;
    }
    EXPECT_FALSE(two.advance());  // nothing more to run
    EXPECT_EQ(steps, 60);
    EXPECT_EQ(outcome.steps, two.outcome().steps);
    EXPECT_EQ(ran.values, stepped.values);
  }
}

TEST(EpisodeSteps, SeenIsWhatThePolicyIsShownAtTheNextStep) {
  const WorldSettings world = world_for(humanoid());
  const std::unique_ptr<Policy> inner = walker();
  Witness witness(*inner);
  Episode episode(humanoid(), make_backend("box2d"));
  ASSERT_TRUE(episode.begin(&witness, world, noisy(0.5), 3, {}));
  std::vector<double> seen_x, noise_sum;
  while (episode.running()) {
    seen_x.push_back(episode.seen().bodies[0].x);
    const std::span<const double> noise = episode.seen_feature_noise();
    ASSERT_EQ(noise.size(), static_cast<std::size_t>(inner->feature_count()));
    noise_sum.push_back(noise[0] + noise.back());
    episode.advance();
  }
  EXPECT_EQ(seen_x, witness.seen_x);
  EXPECT_EQ(noise_sum, witness.noise_sum);
  // The state noise is in what it saw, not in the world; at the end the world itself.
  EXPECT_NE(witness.seen_x.back(), episode.simulation().state().bodies[0].x);
  EXPECT_EQ(&episode.seen(), &episode.simulation().state());
  EXPECT_TRUE(episode.seen_feature_noise().empty());
}

TEST(EpisodeSteps, AnObserverEndsItAtThatStep) {
  Trace trace;
  trace.stop_after = 5;
  EpisodeObserver* const observers[] = {&trace};
  Episode episode(humanoid(), make_backend("mujoco"));
  ASSERT_TRUE(episode.begin(nullptr, world_for(humanoid()), noisy(1.0), 1, observers));
  int advanced = 0;
  while (episode.advance()) ++advanced;
  EXPECT_EQ(advanced, 4);  // the fifth step ran and ended it
  EXPECT_EQ(episode.outcome().steps, 5);
  EXPECT_TRUE(episode.outcome().stopped);
  EXPECT_FALSE(episode.running());
}

}  // namespace
}  // namespace gaitlab
