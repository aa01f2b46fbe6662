// BodyCollisions (physics/engine_rules.h): which bodies collide with each other, the rule every
// backend applies.
#include "physics/engine_rules.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "robots/loader.h"
#include "tests/physics/scenes.h"

namespace gaitlab {
namespace {

using Pairs = std::vector<std::pair<int, int>>;

RobotDescription boxes(int count) {
  RobotDescription r;
  for (int i = 0; i < count; ++i) {
    scenes::add_body(r, "box" + std::to_string(i), scenes::box(0.2, 0.2), 1.0,
                     {0.0, 0.1 + 0.2 * i});
  }
  return r;
}

TEST(BodyCollisions, TheHumanoidsPartsAreOneGroupAndNeverCollide) {
  const RobotDescription r =
      load_robot(std::filesystem::path(GAITLAB_SOURCE_DIR) / "robots/models/humanoid.toml");
  const BodyCollisions c(r);
  EXPECT_EQ(c.group_count(), 1);
  for (std::size_t b = 0; b < r.bodies.size(); ++b) EXPECT_EQ(c.group(static_cast<int>(b)), 0);
  EXPECT_TRUE(c.pairs().empty());
}

TEST(BodyCollisions, SeparateFreeBodiesCollide) {
  const BodyCollisions c(boxes(3));
  EXPECT_EQ(c.group_count(), 3);
  EXPECT_EQ(c.pairs(), (Pairs{{0, 1}, {0, 2}, {1, 2}}));
  EXPECT_TRUE(c.collide(2, 0));
  EXPECT_FALSE(c.collide(1, 1));
}

// A chain is one articulation: its links, joined or not, never collide; a joint to the ground
// joins nothing, so two pendulums on the ground collide.
TEST(BodyCollisions, AnArticulationIsOneDefaultGroup) {
  RobotDescription r = scenes::chain_scene(3, 1.0);
  EXPECT_TRUE(BodyCollisions(r).pairs().empty());
  RobotDescription two = boxes(2);
  scenes::add_joint(two, "a", kGround, 0, {0.0, 0.2});
  scenes::add_joint(two, "b", kGround, 1, {0.0, 0.4});
  EXPECT_EQ(BodyCollisions(two).pairs(), (Pairs{{0, 1}}));
}

TEST(BodyCollisions, AnExplicitGroupIsSharedAndApartFromTheDefaults) {
  RobotDescription r = boxes(4);
  r.bodies[1].collision_group = "stack";
  r.bodies[3].collision_group = "stack";
  const BodyCollisions c(r);
  EXPECT_EQ(c.group(1), c.group(3));
  EXPECT_FALSE(c.collide(1, 3));
  EXPECT_EQ(c.pairs(), (Pairs{{0, 1}, {0, 2}, {0, 3}, {1, 2}, {2, 3}}));
  // Named groups come after the default ones.
  EXPECT_EQ(c.group_count(), 3);
  EXPECT_EQ(c.group(1), 2);
}

// Joined directly: never, whatever their groups; a grandchild in a group of its own collides
// with its grandparent.
TEST(BodyCollisions, BodiesJoinedDirectlyNeverCollide) {
  RobotDescription r = scenes::chain_scene(3, 1.0);
  r.bodies[0].collision_group = "first";
  r.bodies[1].collision_group = "second";
  r.bodies[2].collision_group = "third";
  EXPECT_EQ(BodyCollisions(r).pairs(), (Pairs{{0, 2}}));
}

TEST(BodyCollisions, TwoFixedBodiesNeverCollide) {
  RobotDescription r = boxes(3);
  r.bodies[0].fixed = true;
  r.bodies[1].fixed = true;
  EXPECT_EQ(BodyCollisions(r).pairs(), (Pairs{{0, 2}, {1, 2}}));
}

// The friction and restitution of a contact: sqrt(a b) and the larger, between two bodies as
// with the ground, kept by BodyCollisions for every pair that collides, both ways round.
TEST(ContactMix, TheSameRulesBetweenBodiesAsOnTheGround) {
  RobotDescription r = boxes(2);
  r.bodies[0].friction = 0.5;
  r.bodies[0].restitution = 0.2;
  r.bodies[1].friction = 2.0;
  r.bodies[1].restitution = 0.6;
  const BodyCollisions c(r);
  EXPECT_DOUBLE_EQ(c.mix(0, 1).friction, 1.0);
  EXPECT_DOUBLE_EQ(c.mix(0, 1).restitution, 0.6);
  EXPECT_DOUBLE_EQ(c.mix(1, 0).friction, 1.0);
  WorldSettings ground;
  ground.ground_friction = 0.5;
  ground.ground_restitution = 0.4;
  EXPECT_DOUBLE_EQ(ground_contact(r.bodies[0], ground).friction, 0.5);
  EXPECT_DOUBLE_EQ(ground_contact(r.bodies[0], ground).restitution, 0.4);
  r.bodies[1].friction = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isinf(body_contact(r.bodies[0], r.bodies[1]).friction));
}

}  // namespace
}  // namespace gaitlab
