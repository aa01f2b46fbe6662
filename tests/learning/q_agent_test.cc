// The Q-learner's agent on the one episode loop: it acts as the loop's Policy and learns from
// every control step as its observer, with the paper's reward and the fall.
#include "learning/q_agent.h"

#include <gtest/gtest.h>

#include "learning/q_learner.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "tests/support/allocation_counter.h"

namespace gaitlab {
namespace {

const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";

QLearnerParams small_learner() {
  QLearnerParams p;
  p.replay_capacity = 1000;
  p.replay_start = 10;
  p.batch_size = 4;
  return p;
}

QPolicySpec small_policy() {
  QPolicySpec s;
  s.hidden = {8};
  s.ascent = {.restarts = 2, .steps = 3, .rate = 0.25};
  return s;
}

struct Humanoid {
  RobotDescription robot = load_robot(kHumanoid);
  WorldSettings world = world_for(robot);
  Episode episode{robot, make_backend("box2d")};
  QLearner learner{small_policy(), small_learner(), 26, 13, 1};
};

// An untrained network's greedy actions fell the humanoid within a second: with end_on_fall the
// episode ends at that step, a terminal one, and the return is the least x's advance minus one
// fall penalty. Every control step was a transition.
TEST(QAgentTest, LearnsFromEveryStepUntilTheFallEndsTheEpisode) {
  Humanoid s;
  RewardSpec reward;
  reward.fall_penalty = 2.0;
  QAgent agent(s.robot, small_policy().features, small_policy().action, s.learner, reward,
               s.world.control_dt);
  EpisodeSettings length;
  length.seconds = 2.0;
  agent.start_episode(5);
  const EpisodeOutcome outcome = s.episode.run(&agent, s.world, length, 1, {&agent});
  const EpisodeReturn& r = agent.result();
  ASSERT_FALSE(outcome.failed) << outcome.error;
  EXPECT_TRUE(outcome.stopped);
  EXPECT_TRUE(r.fell);
  EXPECT_EQ(r.steps, outcome.steps);
  EXPECT_LT(r.steps, 120);
  EXPECT_EQ(s.learner.transitions(), static_cast<std::uint64_t>(r.steps));
  EXPECT_EQ(r.updates, std::max(0, r.steps - 9));  // from the 10th transition on
  EXPECT_NEAR(r.reward, r.distance - 2.0, 1e-12);
  EXPECT_NEAR(r.upright_s, (r.steps - 1) * s.world.control_dt, 1e-12);
}

// Without end_on_fall the episode runs its time, every step with the head low penalised.
TEST(QAgentTest, WithoutEndOnFallEveryLowStepIsPenalised) {
  Humanoid s;
  RewardSpec reward;
  reward.end_on_fall = false;
  QAgent agent(s.robot, small_policy().features, small_policy().action, s.learner, reward,
               s.world.control_dt);
  EpisodeSettings length;
  length.seconds = 1.0;
  agent.start_episode(5);
  const EpisodeOutcome outcome = s.episode.run(&agent, s.world, length, 1, {&agent});
  const EpisodeReturn& r = agent.result();
  EXPECT_FALSE(outcome.stopped);
  EXPECT_EQ(r.steps, 60);
  const double low_steps = r.distance - r.reward;  // a penalty of 1 per low step
  EXPECT_NEAR(low_steps, std::round(low_steps), 1e-9);
  EXPECT_GT(low_steps, 0.0);
  EXPECT_LE(low_steps, 60.0);
}

TEST(QAgentTest, ActingAndObservingDoNotAllocate) {
  Humanoid s;
  QAgent agent(s.robot, small_policy().features, small_policy().action, s.learner, RewardSpec{},
               s.world.control_dt);
  EpisodeSettings length;
  length.seconds = 0.5;
  agent.start_episode(5);
  s.episode.run(&agent, s.world, length, 1, {&agent});  // fills the replay past replay_start
  const State state = s.episode.simulation().state();
  std::vector<SpringCommand> springs(13);
  StepTerms terms;
  terms.min_x = 0.01;
  testing::AllocationCounter counter;
  agent.act(state, springs, {});
  agent.observe({.index = 1, .state = state, .springs = springs, .terms = terms});
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace gaitlab
