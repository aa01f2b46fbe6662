// The staged fitness on hand-made State streams.
#include "evolution/fitness.h"

#include <gtest/gtest.h>

#include "tests/support/expect_error.h"

namespace gaitlab {
namespace {

// Three bodies: head (index 0), left foot (1), right foot (2).
RobotDescription three_bodies() {
  RobotDescription r;
  r.name = "toy";
  for (const char* n : {"head", "foot_l", "foot_r"}) {
    BodyDesc b;
    b.name = n;
    r.bodies.push_back(b);
  }
  r.bodies[0].role = BodyRole::kHead;
  r.bodies[1].role = BodyRole::kLeftFoot;
  r.bodies[2].role = BodyRole::kRightFoot;
  return r;
}

State pose(double head_y, double left_x, double right_x, double head_x = 0.0) {
  State s;
  s.bodies.resize(3);
  s.bodies[0].x = head_x;
  s.bodies[0].y = head_y;
  s.bodies[1].x = left_x;
  s.bodies[2].x = right_x;
  return s;
}

constexpr double kDt = 1.0 / 60.0;
constexpr int kEpisodeSteps = 100;  // the control steps of the fed episodes, for end_on_fall

// Hand-made States through the step terms into a FitnessTracker, as the episode loop feeds it.
class Feed {
 public:
  Feed(const RobotDescription& robot, const FitnessConfig& config, Stage stage)
      : terms_(robot, step_terms_config(config)),
        tracker_(robot, config, stage, kDt, kEpisodeSteps) {}
  void begin(const State& s) { tracker_.begin(s, terms_.begin(s)); }
  bool observe(const State& s, double energy = 0.0) {
    const StepTerms& t = terms_.observe(s, energy);
    return tracker_.observe(EpisodeStep{index_++, s, {}, t});
  }
  double head_threshold() const { return terms_.head_threshold(); }
  double fitness() const { return tracker_.fitness(); }
  int foot_switches() const { return tracker_.foot_switches(); }
  int foot_changes() const { return tracker_.foot_changes(); }
  int low_head_steps() const { return tracker_.low_head_steps(); }
  const FitnessTracker& tracker() const { return tracker_; }

 private:
  StepTermsTracker terms_;
  FitnessTracker tracker_;
  int index_ = 0;
};

TEST(Stage, SwitchesAtGenerationSixty) {
  const FitnessConfig c;
  EXPECT_EQ(stage_for_generation(c, 0), Stage::kStand);
  EXPECT_EQ(stage_for_generation(c, 59), Stage::kStand);
  EXPECT_EQ(stage_for_generation(c, 60), Stage::kWalk);
  EXPECT_EQ(stage_for_generation(c, 1000), Stage::kWalk);
  EXPECT_EQ(stage_name(Stage::kStand), "stand");
  EXPECT_EQ(stage_name(Stage::kWalk), "walk");
}

TEST(Stage, TheJumpObjectiveTakesTheWalksPlace) {
  FitnessConfig c;
  c.objective = Objective::kJump;
  EXPECT_EQ(stage_for_generation(c, 59), Stage::kStand);
  EXPECT_EQ(stage_for_generation(c, 60), Stage::kJump);
  EXPECT_EQ(objective_stage(c), Stage::kJump);
  EXPECT_EQ(stage_name(Stage::kJump), "jump");
}

// The three bodies as boxes: the head 0.2 m square, the feet 0.2 x 0.1 m; `lift` raises the
// whole robot, feet standing on the ground at lift 0.
RobotDescription three_boxes() {
  RobotDescription r = three_bodies();
  r.bodies[0].shape.half_extents = {0.1, 0.1};
  r.bodies[1].shape.half_extents = r.bodies[2].shape.half_extents = {0.1, 0.05};
  return r;
}
State lifted(double lift, double head_y = 1.5) {
  State s = pose(head_y + lift, 0.0, 0.0);
  s.bodies[1].y = s.bodies[2].y = 0.05 + lift;
  return s;
}

// Jumps of the scripted robot: up to `apex` in 10 steps and down again, then `after` steps
// standing with the head at head_y (1.5: high; 1.0: below 90% of it).
double jump_fitness(const FitnessConfig& c, double apex, int after, double head_y = 1.5) {
  const RobotDescription robot = three_boxes();
  Feed t(robot, c, Stage::kJump);
  t.begin(lifted(0.0));
  for (int k = 1; k <= 10; ++k) t.observe(lifted(apex * k / 10.0));
  for (int k = 9; k >= 0; --k) t.observe(lifted(apex * k / 10.0));
  for (int k = 0; k < after; ++k) EXPECT_TRUE(t.observe(lifted(0.0, head_y)));
  EXPECT_NEAR(t.tracker().apex(), apex, 1e-12);
  return t.fitness();
}

TEST(JumpFitness, TheApexOfTheLowestPointWhenItLandsAndStands) {
  FitnessConfig c;
  c.objective = Objective::kJump;
  c.landing_seconds = 1.0;  // 60 control steps after the apex
  // 10 steps down from the apex and 50 standing: the whole landing seen, the head high.
  EXPECT_NEAR(jump_fitness(c, 0.3, 50), 0.3, 1e-12);
  EXPECT_NEAR(jump_fitness(c, 0.3, 500), 0.3, 1e-12);
  // Standing still: nothing.
  EXPECT_NEAR(jump_fitness(c, 0.0, 100), 0.0, 1e-12);
}

TEST(JumpFitness, AFallAfterTheApexOrALandingNotSeenPaysAsAFall) {
  FitnessConfig c;
  c.objective = Objective::kJump;
  c.landing_seconds = 1.0;
  c.fall_penalty = 0.01;
  // Landed with the head low for the last 50 steps.
  EXPECT_NEAR(jump_fitness(c, 0.3, 50, 1.0), 0.3 - 0.01 * 50, 1e-12);
  // The episode ends 10 + 20 steps after the apex: the other 30 of the landing are unseen.
  EXPECT_NEAR(jump_fitness(c, 0.3, 20), 0.3 - 0.01 * 30, 1e-12);
}

TEST(JumpFitness, TheCrouchBeforeTheTakeOffIsFree) {
  const RobotDescription robot = three_boxes();
  FitnessConfig c;
  c.objective = Objective::kJump;
  c.landing_seconds = 0.5;
  Feed t(robot, c, Stage::kJump);
  t.begin(lifted(0.0));
  for (int k = 0; k < 20; ++k) t.observe(lifted(0.0, 1.0));  // crouched: the head low
  t.observe(lifted(0.25));
  for (int k = 0; k < 30; ++k) t.observe(lifted(0.0));
  EXPECT_NEAR(t.fitness(), 0.25, 1e-12);
}

// jump_height = "com": the apex is the centre of mass's rise above its start, which a push
// that has not left the ground already earns (the head raised, the feet down: clearance 0).
TEST(JumpFitness, TheCentreOfMassRisesBeforeTheFeetLeaveTheGround) {
  RobotDescription robot = three_boxes();
  for (BodyDesc& b : robot.bodies) b.mass.mass = 1.0;
  FitnessConfig c;
  c.objective = Objective::kJump;
  c.landing_seconds = 0.5;
  const double push =
      center_of_mass(robot, lifted(0.0, 1.8)).y - center_of_mass(robot, lifted(0.0)).y;
  ASSERT_GT(push, 0.01);
  for (const JumpHeight h : {JumpHeight::kClearance, JumpHeight::kCenterOfMass}) {
    c.jump_height = h;
    Feed t(robot, c, Stage::kJump);
    t.begin(lifted(0.0));
    t.observe(lifted(0.0, 1.8));
    for (int k = 0; k < 30; ++k) t.observe(lifted(0.0));
    EXPECT_NEAR(t.fitness(), h == JumpHeight::kClearance ? 0.0 : push, 1e-12);
  }
  // A whole-body rise of 0.25 m is 0.25 m either way.
  c.jump_height = JumpHeight::kCenterOfMass;
  Feed t(robot, c, Stage::kJump);
  t.begin(lifted(0.0));
  t.observe(lifted(0.25));
  for (int k = 0; k < 30; ++k) t.observe(lifted(0.0));
  EXPECT_NEAR(t.fitness(), 0.25, 1e-12);
}

TEST(StandFitness, TimeUntilTheHeadFirstDropsBelowNinetyPercent) {
  const RobotDescription robot = three_bodies();
  Feed t(robot, FitnessConfig{}, Stage::kStand);
  t.begin(pose(1.0, 0, 0));
  EXPECT_DOUBLE_EQ(t.head_threshold(), 0.9);
  for (int k = 0; k < 30; ++k) EXPECT_TRUE(t.observe(pose(0.95, 0, 0)));
  EXPECT_TRUE(t.observe(pose(0.9, 0, 0)));  // exactly 90% still counts as above
  EXPECT_FALSE(t.observe(pose(0.89, 0, 0)));
  EXPECT_DOUBLE_EQ(t.fitness(), 31 * kDt);
  // Rising again does not count: "stays" means until the first drop.
  EXPECT_FALSE(t.observe(pose(1.0, 0, 0)));
  EXPECT_DOUBLE_EQ(t.fitness(), 31 * kDt);
}

TEST(StandFitness, NeverDroppingScoresTheWholeEpisode) {
  const RobotDescription robot = three_bodies();
  Feed t(robot, FitnessConfig{}, Stage::kStand);
  t.begin(pose(1.0, 0, 0));
  for (int k = 0; k < 2400; ++k) ASSERT_TRUE(t.observe(pose(1.0, 0, 0)));
  EXPECT_NEAR(t.fitness(), 40.0, 1e-9);
}

TEST(WalkFitness, ProgressMinusPenaltyPlusBonus) {
  const RobotDescription robot = three_bodies();
  FitnessConfig c;
  c.fall_penalty = 0.5;
  c.foot_switch_bonus = 2.0;
  c.foot_switch_hysteresis = 0.05;
  c.foot_switch_min_advance = 0.0;  // every change is a step (the advance rule is tested below)
  Feed t(robot, c, Stage::kWalk);
  t.begin(pose(1.0, 0.0, 0.0, 0.0));      // min x at start: 0
  t.observe(pose(1.0, 0.04, 0.0, 0.1));   // |d| < h: order not yet established
  t.observe(pose(1.0, 0.10, 0.0, 0.1));   // left in front: established, not a change
  t.observe(pose(1.0, -0.03, 0.0, 0.1));  // jitter inside the band: no change
  t.observe(pose(1.0, 0.02, 0.0, 0.1));
  t.observe(pose(0.8, 0.0, 0.2, 0.1));   // right in front: change 1; head low: penalty 1
  t.observe(pose(0.8, 0.3, 0.2, 0.25));  // left in front: change 2; head low: penalty 2
  EXPECT_EQ(t.foot_switches(), 2);
  EXPECT_EQ(t.foot_changes(), 2);
  EXPECT_EQ(t.low_head_steps(), 2);
  // Final minimum x: min(0.25, 0.3, 0.2) = 0.2.
  EXPECT_DOUBLE_EQ(t.fitness(), 0.2 - 0.5 * 2 + 2.0 * 2);
  EXPECT_TRUE(t.observe(pose(0.8, 0.3, 0.2, 0.25)));  // the walk stage never ends early
}

TEST(WalkFitness, OnlyChangesThatMoveTheFrontFootForwardEarnTheBonus) {
  const RobotDescription robot = three_bodies();
  FitnessConfig c;
  c.fall_penalty = 0.0;
  c.foot_switch_bonus = 1.0;
  c.foot_switch_hysteresis = 0.05;
  c.foot_switch_min_advance = 0.125;
  Feed t(robot, c, Stage::kWalk);
  t.begin(pose(1.0, 0.0, 0.0));
  t.observe(pose(1.0, 0.0625, 0.0));  // left in front at 0.0625: established, the mark
  // Shuffling in place: the order flips back and forth, the front foot never gets ahead.
  t.observe(pose(1.0, 0.0, 0.0625));   // right in front at 0.0625: a change, no step
  t.observe(pose(1.0, 0.0625, 0.0));   // left again: a change, no step
  t.observe(pose(1.0, -0.0625, 0.0));  // right in front at 0: a change, no step
  EXPECT_EQ(t.foot_changes(), 3);
  EXPECT_EQ(t.foot_switches(), 0);
  // Walking: each new front foot lands a step ahead of the last one.
  t.observe(pose(1.0, 0.1875, 0.0));   // left at 0.1875 = mark + 0.125: a step, mark 0.1875
  t.observe(pose(1.0, 0.1875, 0.25));  // right at 0.25 < 0.1875 + 0.125: a change, no step
  t.observe(pose(1.0, 0.375, 0.25));   // left at 0.375 >= 0.3125: a step, mark 0.375
  t.observe(pose(1.0, 0.375, 0.5));    // right at 0.5 >= 0.5: a step
  EXPECT_EQ(t.foot_changes(), 7);
  EXPECT_EQ(t.foot_switches(), 3);
  // Final min x 0 (the head stays at x = 0), start 0: no progress, three bonuses.
  EXPECT_DOUBLE_EQ(t.fitness(), 0.0 + 3.0);
  // begin() starts over.
  t.begin(pose(1.0, 0.0, 0.0));
  EXPECT_EQ(t.foot_changes(), 0);
  EXPECT_EQ(t.foot_switches(), 0);
}

// The terms that reward walking, on a scripted stride with a hand-computed fitness. The three
// bodies weigh 1 kg each, so the centre of mass is the mean of their x.
TEST(WalkFitness, EndOnFallCountsEveryStepLeftAsLow) {
  const RobotDescription robot = three_bodies();
  FitnessConfig c;
  c.fall_penalty = 0.5;
  c.foot_switch_bonus = 2.0;
  c.foot_switch_min_advance = 0.0;
  c.end_on_fall = true;
  Feed t(robot, c, Stage::kWalk);
  t.begin(pose(1.0, 0.0, 0.0, 0.0));
  EXPECT_TRUE(t.observe(pose(1.0, 0.10, 0.0, 0.1)));  // left in front: established
  EXPECT_TRUE(t.observe(pose(1.0, 0.1, 0.25, 0.3)));  // right in front: change 1; least x 0.1
  // Step 3 of the 100: the head drops. It and the 97 after it count as low; the episode ends,
  // and what this step would add (the change back to the left foot, least x 0.35) is not counted.
  EXPECT_FALSE(t.observe(pose(0.8, 0.4, 0.35, 0.5)));
  EXPECT_EQ(t.low_head_steps(), 98);
  EXPECT_EQ(t.foot_switches(), 1);
  EXPECT_DOUBLE_EQ(t.fitness(), 0.1 - 0.5 * 98 + 2.0 * 1);
}

TEST(WalkFitness, TermsThatRewardWalking) {
  RobotDescription robot = three_bodies();
  for (BodyDesc& b : robot.bodies) b.mass.mass = 1.0;
  FitnessConfig c;
  c.fall_penalty = 0.0;
  c.foot_switch_bonus = 1.0;
  c.progress = Progress::kPlanted;
  c.planted_speed = 0.05;
  c.airborne_penalty = 0.5;
  c.step_length_bonus = 2.0;
  c.energy_cost = 0.01;
  const auto on_ground = [](State s, std::initializer_list<int> feet, double foot_vx = 0.0) {
    for (int f : feet) {
      s.bodies[static_cast<std::size_t>(f)].vx = foot_vx;
      s.contacts.push_back({f, {s.bodies[static_cast<std::size_t>(f)].x, 0.0}, 100.0});
    }
    return s;
  };
  Feed t(robot, c, Stage::kWalk);
  t.begin(on_ground(pose(1.0, 0.0, 0.0, 0.0), {1, 2}));
  // The left foot planted, the centre of mass 0 -> 0.2: planted progress 0.2; left in front
  // (the first order: the mark, not a change).
  t.observe(on_ground(pose(1.0, 0.3, 0.0, 0.3), {1}), 10.0);
  // In the air: the centre of mass 0.2 -> 0.5 counts for nothing; airborne 1 step; the right
  // foot at 0.6 in front, 0.3 past the mark: a step of length 0.3.
  t.observe(pose(1.0, 0.3, 0.6, 0.6), 20.0);
  // The right foot down but sliding at 1 m/s: 0.5 -> 0.7 counts for nothing.
  t.observe(on_ground(pose(1.0, 0.3, 0.9, 0.9), {2}, 1.0), 0.0);
  EXPECT_NEAR(t.tracker().planted_progress(), 0.2, 1e-15);
  EXPECT_EQ(t.tracker().airborne_steps(), 1);
  EXPECT_EQ(t.foot_switches(), 1);
  EXPECT_NEAR(t.tracker().step_length(), 0.3, 1e-15);
  EXPECT_EQ(t.tracker().energy(), 30.0);
  // 0.2 progress + 1 step - 0.5 x 1 airborne + 2 x 0.3 m of steps - 0.01 x 30 J.
  EXPECT_NEAR(t.fitness(), 0.2 + 1.0 - 0.5 + 0.6 - 0.3, 1e-12);

  // The paper's fitness on the same stride: least x 0 -> 0.3 (the left foot), one step.
  Feed paper(robot, FitnessConfig{}, Stage::kWalk);
  paper.begin(on_ground(pose(1.0, 0.0, 0.0, 0.0), {1, 2}));
  paper.observe(on_ground(pose(1.0, 0.3, 0.0, 0.3), {1}), 10.0);
  paper.observe(pose(1.0, 0.3, 0.6, 0.6), 20.0);
  paper.observe(on_ground(pose(1.0, 0.3, 0.9, 0.9), {2}, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(paper.fitness(), 0.3 + 1.0);
}

TEST(Fitness, NeedsTheRoles) {
  RobotDescription robot = three_bodies();
  robot.bodies[2].role = BodyRole::kNone;
  EXPECT_NO_THROW(FitnessTracker(robot, FitnessConfig{}, Stage::kStand, kDt, kEpisodeSteps));
  EXPECT_THROW_MESSAGE(
      FitnessTracker(robot, FitnessConfig{}, Stage::kWalk, kDt, kEpisodeSteps),
      std::invalid_argument,
      "robot 'toy' needs bodies with roles \"left_foot\" and \"right_foot\" for the walk fitness");
  robot.bodies[0].role = BodyRole::kNone;
  EXPECT_THROW_MESSAGE(FitnessTracker(robot, FitnessConfig{}, Stage::kStand, kDt, kEpisodeSteps),
                       std::invalid_argument,
                       "robot 'toy' has no body with role \"head\"; the fitness needs one");
  // A walk without the terms that read them needs no roles: the least x's progress alone.
  FitnessConfig bare;
  bare.fall_penalty = 0.0;
  bare.foot_switch_bonus = 0.0;
  robot.bodies[1].role = BodyRole::kNone;
  Feed t(robot, bare, Stage::kWalk);
  t.begin(pose(1.0, 0.0, 0.0));
  t.observe(pose(0.2, 0.5, 0.4, 0.6));  // the head low, which nothing reads
  EXPECT_DOUBLE_EQ(t.fitness(), 0.4);
  bare.fall_penalty = 1.0;
  EXPECT_THROW_MESSAGE(FitnessTracker(robot, bare, Stage::kWalk, kDt, kEpisodeSteps),
                       std::invalid_argument,
                       "robot 'toy' has no body with role \"head\"; the fitness needs one");
}

}  // namespace
}  // namespace gaitlab
