#include "search/step_cycle.h"

#include <gtest/gtest.h>

#include "physics/registry.h"
#include "physics/world.h"
#include "search/error.h"
#include "tests/search/shipped.h"

namespace gaitlab {
namespace {

StepCycleConfig wheel_config() {
  return testing::shipped_search_config("wheel").cycle;
}

std::vector<BodyState> final_bodies(StepCycleProblem& p,
                                    const std::vector<std::uint16_t>& actions) {
  std::vector<BodyState> bodies;
  p.replay(actions, [&](const State& s, int) { bodies = s.bodies; });
  return bodies;
}

void expect_identical(const std::vector<BodyState>& a, const std::vector<BodyState>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_EQ(a[i].y, b[i].y);
    EXPECT_EQ(a[i].angle, b[i].angle);
    EXPECT_EQ(a[i].vx, b[i].vx);
    EXPECT_EQ(a[i].vy, b[i].vy);
    EXPECT_EQ(a[i].omega, b[i].omega);
  }
}

class StepCycleOnEveryBackend : public ::testing::TestWithParam<std::string> {};

// Replay is the search's save and restore: the world of an action sequence made again, in a
// fresh world, is the same to the last bit; and a node made by stepping on from its parent's
// live world (the search's first child) is the node replay makes.
TEST_P(StepCycleOnEveryBackend, ReplayReproducesAWorldBitForBit) {
  const RobotDescription wheel = testing::model("wheel");
  StepCycleProblem p(wheel, GetParam(), world_for(wheel), wheel_config());
  const std::vector<std::uint16_t> actions = {0, 0, 3, 2, 1, 3, 0};
  const std::vector<BodyState> first = final_bodies(p, actions);
  expect_identical(first, final_bodies(p, actions));

  const StepCycleProblem::Node root = p.root();
  std::vector<Successor<StepCycleProblem::Node>> children;
  p.expand(root, children);
  const StepCycleProblem::Node child = children[3].node;
  p.expand(child, children);  // stepped on from the live world of child 3
  const CycleOutcome replayed = p.replay({3, 2});
  EXPECT_EQ(children[2].node.advance, replayed.advance);
  StepCycleProblem::Node again = p.root();
  again.actions = {3};
  p.expand(again, children);  // the root's world replayed, then child 3's
  EXPECT_EQ(children[2].node.advance, replayed.advance);
}

// The wheel's half metre: found by IDA* in at most 100 expansions on every engine (24 to 65
// measured), the cycle rolling it forward at least the goal.
TEST_P(StepCycleOnEveryBackend, IdaStarFindsAWheelCycleWithinItsNodeLimit) {
  const RobotDescription wheel = testing::model("wheel");
  StepCycleProblem p(wheel, GetParam(), world_for(wheel), wheel_config());
  SearchLimits limits;
  limits.nodes = 100;
  const SearchResult<CycleNode> r = ida_star(p, limits);
  ASSERT_EQ(r.status, SearchStatus::kFound);
  const CycleOutcome o = p.replay(p.cycle(r.path.back()));
  EXPECT_GE(o.advance, 0.5);
  EXPECT_FALSE(o.failed);
}

INSTANTIATE_TEST_SUITE_P(Backends, StepCycleOnEveryBackend, ::testing::ValuesIn(backend_names()),
                         [](const auto& test) { return test.param; });

// search/configs/humanoid.toml on Box2D: a cycle the humanoid walks twice in a row with its head
// high, within 1,000 expansions (816 measured, 5 s), judged by exact replay whatever found it.
TEST(StepCycle, TheHumanoidsShippedSearchFindsACycleItWalksTwice) {
  const RobotDescription humanoid = testing::model("humanoid");
  SearchConfig c = testing::shipped_search_config("humanoid");
  resolve_physics(c, humanoid);
  StepCycleProblem p(humanoid, "box2d", world_settings(c, humanoid), c.cycle);
  SearchLimits limits = c.limits;
  limits.nodes = 1000;
  const SearchResult<CycleNode> r = ida_star(p, limits);
  ASSERT_EQ(r.status, SearchStatus::kFound);
  std::vector<std::uint16_t> twice = p.cycle(r.path.back());
  twice.insert(twice.end(), twice.begin(), twice.end());
  const CycleOutcome o = p.replay(twice);
  EXPECT_TRUE(o.head_high);
  EXPECT_FALSE(o.failed);
  EXPECT_GE(o.advance, 2 * c.cycle.goal.advance);
  EXPECT_GE(o.foot_changes, 2 * c.cycle.goal.foot_changes);
}

// The heuristic counts the least actions the centre of mass needs at its bounds: 0.5 m from
// rest at 9.81 m/s^2 takes sqrt(2 0.5 / 9.81) = 0.319 s, 4 actions of 0.1 s (and at least 1
// for a node that is not a goal).
TEST(StepCycle, TheHeuristicIsTheLeastNumberOfActionsAtTheBounds) {
  const RobotDescription wheel = testing::model("wheel");
  StepCycleProblem p(wheel, "box2d", world_for(wheel), wheel_config());
  CycleNode n;
  EXPECT_EQ(p.heuristic(n), 4.0);
  n.com_vx = 3.0;  // at the top speed already: 0.5 / 3 = 0.167 s
  EXPECT_EQ(p.heuristic(n), 2.0);
  n.advance = 0.49;
  EXPECT_EQ(p.heuristic(n), 1.0);
  n.advance = 0.5;
  EXPECT_EQ(p.heuristic(n), 0.0);
  EXPECT_TRUE(p.is_goal(n));
}

TEST(StepCycle, AGoalOfFootChangesNeedsFeet) {
  const RobotDescription wheel = testing::model("wheel");
  StepCycleConfig c = wheel_config();
  c.goal.foot_changes = 2;
  try {
    StepCycleProblem p(wheel, "box2d", world_for(wheel), c);
    FAIL() << "no error";
  } catch (const SearchError& e) {
    EXPECT_STREQ(e.what(),
                 "goal: foot_changes = 2, but robot 'wheel' has no left_foot and right_foot "
                 "bodies (set foot_changes = 0)");
  }
  c = wheel_config();
  c.episode.torque_noise = 1.0;
  EXPECT_THROW(StepCycleProblem(wheel, "box2d", world_for(wheel), c), SearchError);
}

}  // namespace
}  // namespace gaitlab
