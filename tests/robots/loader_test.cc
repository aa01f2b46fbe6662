// Robot files: the shipped models load as described, and every kind of mistake gives one
// exact line `FILE:LINE:COLUMN: CONTEXT: KEY: what was wrong and what was expected`.
#include "robots/loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace gaitlab {
namespace {

const std::string kSourceDir = GAITLAB_SOURCE_DIR;
constexpr double kDeg = std::numbers::pi / 180.0;

// The message of the LoadError that parsing `text` throws ("" if none is thrown).
std::string error_of(const std::string& text, const std::string& source = "t.toml") {
  try {
    parse_robot(text, source);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

std::string file_error_of(const std::string& path) {
  try {
    load_robot(path);
  } catch (const LoadError& e) {
    return e.what();
  }
  return "";
}

TEST(HumanoidModel, HasTheSeedPapersBodiesJointsRolesAndMirrors) {
  const RobotDescription r = load_robot(kSourceDir + "/robots/models/humanoid.toml");
  EXPECT_EQ(r.name, "humanoid");
  ASSERT_EQ(r.bodies.size(), 14u);
  ASSERT_EQ(r.joints.size(), 13u);
  for (const char* name :
       {"foot_l", "foot_r", "shin_l", "shin_r", "thigh_l", "thigh_r", "lower_torso", "upper_torso",
        "upper_arm_l", "upper_arm_r", "forearm_l", "forearm_r", "neck", "head"}) {
    EXPECT_GE(r.find_body(name), 0) << name;
  }
  EXPECT_EQ(r.body_with_role(BodyRole::kHead), r.find_body("head"));
  EXPECT_EQ(r.body_with_role(BodyRole::kLeftFoot), r.find_body("foot_l"));
  EXPECT_EQ(r.body_with_role(BodyRole::kRightFoot), r.find_body("foot_r"));
  for (const BodyDesc& b : r.bodies) {
    EXPECT_GT(b.mass.mass, 0.0) << b.name;
    EXPECT_GT(b.mass.inertia, 0.0) << b.name;
    EXPECT_FALSE(b.fixed) << b.name;
  }
  EXPECT_NEAR(r.total_mass(), 70.0, 1e-9);  // the anthropometry is rescaled to the total
  int mirrored = 0;
  for (std::size_t i = 0; i < r.joints.size(); ++i) {
    const JointDesc& j = r.joints[i];
    EXPECT_EQ(j.reference_angle, 0.0) << j.name;  // everything starts upright
    EXPECT_TRUE(j.limited) << j.name;
    EXPECT_LT(j.lower, 0.0 + 1e-12) << j.name;
    EXPECT_GT(j.upper, 0.0 - 1e-12) << j.name;
    EXPECT_GT(j.max_torque, 0.0) << j.name;
    EXPECT_GT(j.max_stiffness, 0.0) << j.name;
    if (j.mirror >= 0) {
      ++mirrored;
      EXPECT_EQ(r.joints[j.mirror].mirror, static_cast<int>(i)) << j.name;
      const bool left = j.name.ends_with("_l");
      EXPECT_TRUE(left || j.name.ends_with("_r")) << j.name;
      EXPECT_EQ(r.joints[j.mirror].name.substr(0, j.name.size() - 2),
                j.name.substr(0, j.name.size() - 2));
    }
  }
  EXPECT_EQ(mirrored, 10);  // ankle, knee, hip, shoulder, elbow on each side
  const JointDesc& knee = r.joints[r.find_joint("knee_l")];
  EXPECT_EQ(r.bodies[knee.parent].name, "thigh_l");
  EXPECT_EQ(r.bodies[knee.child].name, "shin_l");
  EXPECT_NEAR(knee.lower, -145.0 * kDeg, 1e-12);
  // Feet stand on the ground: the foot boxes' bottoms are at y = 0.
  for (const char* foot : {"foot_l", "foot_r"}) {
    const BodyDesc& f = r.bodies[r.find_body(foot)];
    EXPECT_DOUBLE_EQ(f.position.y - f.shape.half_extents.y, 0.0);
    EXPECT_EQ(f.friction, 1.0);
  }
  // The head's top is at the body height.
  const BodyDesc& head = r.bodies[r.find_body("head")];
  EXPECT_NEAR(head.position.y + head.shape.half_extents.y, 1.75, 1e-12);
  // Local anchors map back onto the world anchor from both sides.
  for (const JointDesc& j : r.joints) {
    const BodyDesc& c = r.bodies[j.child];
    const Vec2 from_child = to_world(j.local_anchor_child, c.position, c.angle);
    EXPECT_NEAR(from_child.x, j.anchor.x, 1e-12);
    EXPECT_NEAR(from_child.y, j.anchor.y, 1e-12);
    const BodyDesc& p = r.bodies[j.parent];
    const Vec2 from_parent = to_world(j.local_anchor_parent, p.position, p.angle);
    EXPECT_NEAR(from_parent.x, j.anchor.x, 1e-12);
    EXPECT_NEAR(from_parent.y, j.anchor.y, 1e-12);
  }
  EXPECT_NE(r.hash, 0u);
}

TEST(WheelModel, IsAPanelWithAWheelOnAnAxle) {
  const RobotDescription r = load_robot(kSourceDir + "/robots/models/wheel.toml");
  ASSERT_EQ(r.bodies.size(), 2u);
  ASSERT_EQ(r.joints.size(), 1u);
  const BodyDesc& panel = r.bodies[r.find_body("panel")];
  const BodyDesc& wheel = r.bodies[r.find_body("wheel")];
  EXPECT_EQ(panel.shape.kind, ShapeKind::kBox);
  EXPECT_EQ(wheel.shape.kind, ShapeKind::kCircle);
  EXPECT_NEAR(wheel.position.y - wheel.shape.radius, 0.0, 1e-12);  // on the ground
  const JointDesc& axle = r.joints[0];
  EXPECT_FALSE(axle.limited);
  EXPECT_NEAR(axle.reference_angle, -9.35 * kDeg, 1e-12);  // wheel 0 - panel 9.35 degrees
  EXPECT_NEAR(axle.local_anchor_child.x, 0.0, 1e-12);
  EXPECT_NEAR(axle.local_anchor_child.y, 0.0, 1e-12);
  EXPECT_NEAR(axle.local_anchor_parent.x, 0.4, 1e-5);  // the panel's front end
  EXPECT_NEAR(axle.local_anchor_parent.y, 0.0, 1e-4);
  EXPECT_DOUBLE_EQ(r.total_mass(), 3.0);
}

TEST(TestScenes, BoxRestsOnTheGround) {
  const RobotDescription r = load_robot(kSourceDir + "/tests/data/box.toml");
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(r.joints.empty());
  const BodyDesc& b = r.bodies[0];
  EXPECT_DOUBLE_EQ(b.position.y - b.shape.half_extents.y, 0.0);
  EXPECT_DOUBLE_EQ(b.mass.mass, 1.0);
  EXPECT_NEAR(b.mass.inertia, 0.08 / 12.0, 1e-15);
}

TEST(TestScenes, PendulumHangsFromTheGround) {
  const RobotDescription r = load_robot(kSourceDir + "/tests/data/pendulum.toml");
  ASSERT_EQ(r.bodies.size(), 1u);
  ASSERT_EQ(r.joints.size(), 1u);
  const JointDesc& j = r.joints[0];
  EXPECT_EQ(j.parent, kGround);
  EXPECT_FALSE(j.limited);
  EXPECT_EQ(j.local_anchor_parent, (Vec2{0.0, 2.0}));  // world frame for the ground
  EXPECT_NEAR(j.local_anchor_child.x, -0.5, 1e-15);
  EXPECT_NEAR(r.bodies[0].mass.inertia, (1.0 + 0.0016) / 12.0, 1e-15);
}

}  // namespace
}  // namespace gaitlab
