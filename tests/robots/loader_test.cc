// Robot files: the shipped models load as described, and every kind of mistake gives one
// exact line `FILE:LINE:COLUMN: CONTEXT: KEY: what was wrong and what was expected`.
#include "robots/loader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "physics/world.h"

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

// The robot's [world] is checked when a world is made from it (physics/world.h).
std::string world_error_of(const std::string& text) {
  try {
    world_for(parse_robot(text, "t.toml"));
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

// A joint's anchor may lie far from both bodies: a 1 kg bob hanging 1 m below its pivot on a
// light link, and a second bob 0.8 m below the first (a double pendulum of point masses).
TEST(TestScenes, BobsOnLongLinksLoad) {
  const RobotDescription r = parse_robot(R"(
[robot]
name = "bobs"
[[body]]
name = "upper"
shape = "circle"
radius = 0.05
position = [0.0, 2.0]
mass = 1.0
[[body]]
name = "lower"
shape = "circle"
radius = 0.05
position = [0.0, 1.2]
mass = 1.0
[[joint]]
name = "pivot"
parent = "ground"
child = "upper"
anchor = [0.0, 3.0]
[[joint]]
name = "link"
parent = "upper"
child = "lower"
anchor = [0.0, 2.0]
)",
                                         "bobs.toml");
  ASSERT_EQ(r.joints.size(), 2u);
  EXPECT_EQ(r.joints[0].local_anchor_child, (Vec2{0.0, 1.0}));
  EXPECT_EQ(r.joints[1].local_anchor_child.y, 0.8);
}

// ---------------------------------------------------------------------------------------------
// Mistakes, each with its exact message. The texts are small robots with one thing wrong.

TEST(LoadErrors, AngleGivenInRadiansAndDegrees) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

angle = 0.5
angle_deg = 30
)"),
            "t.toml:12:13: body 'a': angle_deg: give either angle (radians) or angle_deg "
            "(degrees), not both");
}

TEST(LoadErrors, BodyWrittenAsPlainTable) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[body]
name = "a"
)"),
            "t.toml:4:1: body: expected [[body]] tables, got a table (write [[body]], not [body])");
}

TEST(LoadErrors, GroundAsChild) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j"
parent = "a"
child = "ground"
anchor = [0, 0.2]
)"),
            "t.toml:21:9: joint 'j': child 'ground' is the static ground and cannot be a child; "
            "expected a body name");
}

TEST(LoadErrors, ChildIsItsOwnParent) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j"
parent = "a"
child = "a"
anchor = [0, 0.2]
)"),
            "t.toml:21:9: joint 'j': child 'a' is also the parent; expected two different bodies");
}

TEST(LoadErrors, BodyIsChildOfTwoJoints) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j1"
parent = "a"
child = "b"
anchor = [0, 0.2]

[[joint]]
name = "j2"
parent = "ground"
child = "b"
anchor = [0, 0.2]
)"),
            "t.toml:27:9: joint 'j2': child 'b' is already the child of joint 'j1'; a body hangs "
            "from at most one joint");
}

TEST(LoadErrors, DuplicateBodyName) {
  EXPECT_EQ(
      error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "a"
shape = "box"
)"),
      "t.toml:12:8: body 'a': name: 'a' is already the name of body #1; body names must be unique");
}

TEST(LoadErrors, StringInsideANumberArray) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, "0.1"]
)"),
            "t.toml:14:14: body 'b': size: expected an array of 2 numbers [width, height] (m), got "
            "a string as element 2");
}

TEST(LoadErrors, EmptyBodyArray) {
  EXPECT_EQ(error_of(R"(body = []
[robot]
name = "r"
)"),
            "t.toml:1:8: body: expected at least one [[body]] table");
}

TEST(LoadErrors, UnsupportedFormatVersion) {
  EXPECT_EQ(error_of(R"(format = 2
[robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0
)"),
            "t.toml:1:10: format: version 2 is not supported; expected 1");
}

TEST(LoadErrors, FrictionNegative) {
  EXPECT_EQ(
      error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "circle"
radius = 0.1
position = [0, 1]
mass = 1
friction = -0.1
)"),
      "t.toml:17:12: body 'b': friction: expected a friction coefficient from 0 to 1000 or inf, "
      "got -0.1");
}

TEST(LoadErrors, GravityNotNumbers) {
  EXPECT_EQ(world_error_of(R"([robot]
name = "r"
[world]
gravity = [0, "down"]
[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0
)"),
            "t.toml:4:11: world: gravity: expected an array of 2 numbers from -1000 to 1000, got "
            "\"down\" as "
            "element 2");
}

TEST(LoadErrors, BodyNamedGround) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "ground"
)"),
            "t.toml:12:8: body 'ground': name: 'ground' is reserved for the world's ground; "
            "expected another name");
}

TEST(LoadErrors, LimitsLowerAboveUpper) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j"
parent = "a"
child = "b"
anchor = [0, 0.2]
limits_deg = [30, -30]
)"),
            "t.toml:23:14: joint 'j': limits_deg: lower 30 is not less than upper -30; expected "
            "[lower, upper] with lower < upper");
}

TEST(LoadErrors, LimitsExcludeTheInitialPose) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j"
parent = "a"
child = "b"
anchor = [0, 0.2]
limits = [0.1, 0.5]
)"),
            "t.toml:23:10: joint 'j': limits: [0.1, 0.5] does not contain 0, the initial pose; "
            "limits are relative to the initial pose, expected lower <= 0 <= upper");
}

TEST(LoadErrors, JointsFormALoop) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j1"
parent = "a"
child = "b"
anchor = [0, 0.2]

[[joint]]
name = "j2"
parent = "b"
child = "a"
anchor = [0, 0.2]
)"),
            "t.toml:18:1: joint 'j1': the joints form a loop (from child to parent: 'b' -> 'a' -> "
            "'b'); expected a tree of bodies");
}

TEST(LoadErrors, MassNegative) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "circle"
radius = 0.1
position = [0, 1]
mass = -2.5
)"),
            "t.toml:16:8: body 'b': mass: expected a positive number (kg), got -2.5");
}

TEST(LoadErrors, MirrorNamesNoJoint) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "hip_l"
parent = "a"
child = "b"
anchor = [0, 0.2]
mirror = "hip_r"
)"),
            "t.toml:23:10: joint 'hip_l': mirror: 'hip_r' is not a joint");
}

TEST(LoadErrors, MirrorPartnerNamesAnother) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[body]]
name = "c"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "hip_l"
parent = "a"
child = "b"
anchor = [0, 0.2]
mirror = "hip_r"

[[joint]]
name = "hip_r"
parent = "a"
child = "c"
anchor = [0, 0.2]
mirror = "hip_r"
)"),
            "t.toml:30:10: joint 'hip_l': mirror: joint 'hip_r' names 'hip_r' as its mirror, not "
            "'hip_l'; mirror partners must name each other");
}

TEST(LoadErrors, BodyWithoutName) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
shape = "box"
)"),
            "t.toml:11:1: body #2: name: missing; expected name = \"...\" (a unique body name)");
}

TEST(LoadErrors, NameNotAString) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = 7
)"),
            "t.toml:12:8: body #2: name: expected a string, got an integer");
}

TEST(LoadErrors, NanFriction) {
  EXPECT_EQ(
      error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

friction = nan
)"),
      "t.toml:11:12: body 'a': friction: expected a friction coefficient from 0 to 1000 or inf, "
      "got nan");
}

TEST(LoadErrors, NoBodies) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"
)"),
            "t.toml:1:1: body: missing; expected at least one [[body]] table");
}

TEST(LoadErrors, NoRobotTable) {
  EXPECT_EQ(error_of(R"([[body]]
name = "a"
)"),
            "t.toml:1:1: robot: missing; expected a [robot] table with at least name = \"...\"");
}

TEST(LoadErrors, PolygonWithoutArea) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "p"
shape = "polygon"
vertices = [[0, 0], [1, 0], [2, 0]]
)"),
            "t.toml:14:12: body 'p': vertices: the polygon has an area of 0 m^2, less than 1e-06 "
            "m^2; expected a convex polygon");
}

TEST(LoadErrors, PolygonSelfCrossingStar) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "p"
shape = "polygon"
vertices = [[0, 1], [0.59, -0.81], [-0.95, 0.31], [0.95, 0.31], [-0.59, -0.81]]
)"),
            "t.toml:14:12: body 'p': vertices: the polygon is not convex (point [0.59, -0.81] lies "
            "on or outside the line of the edge from [-0.59, -0.81] to [0.95, 0.31]); expected a "
            "convex polygon");
}

TEST(LoadErrors, PolygonTooFewPoints) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "p"
shape = "polygon"
vertices = [[0, 0], [1, 0]]
)"),
            "t.toml:14:12: body 'p': vertices: expected 3 to 8 points, got 2");
}

TEST(LoadErrors, PositionWithThreeNumbers) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [1, 2, 3]
)"),
            "t.toml:15:12: body 'b': position: expected an array of 2 numbers [x, y] (m), got 3 "
            "elements");
}

// Two boxes and a joint from `b` to `a`: the joint's own lines (after `[[joint]]` and its
// name "shock", from line 20 on) are `joint`.
std::string two_boxes_and(const std::string& joint) {
  return R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "shock"
)" + joint;
}

TEST(PrismaticJoint, LoadsItsAxisLimitsSpringAndDamper) {
  const RobotDescription r = parse_robot(two_boxes_and(R"(type = "prismatic"
parent = "a"
child = "b"
anchor = [0.0, 0.2]
axis = [0.0, 2.0]
limits = [-0.05, 0.02]
stiffness = 1000.0
rest = -0.01
damping = 20
)"),
                                         "t.toml");
  ASSERT_EQ(r.joints.size(), 1u);
  const JointDesc& j = r.joints[0];
  EXPECT_EQ(j.type, JointType::kPrismatic);
  EXPECT_EQ(j.axis, (Vec2{0.0, 1.0}));  // normalised
  EXPECT_TRUE(j.limited);
  EXPECT_EQ(j.lower, -0.05);
  EXPECT_EQ(j.upper, 0.02);
  EXPECT_EQ(j.stiffness, 1000.0);
  EXPECT_EQ(j.rest, -0.01);
  EXPECT_EQ(j.damping, 20.0);
  EXPECT_FALSE(j.actuated);
  EXPECT_FALSE(j.driven());
  EXPECT_TRUE(r.driven_joints().empty());
}

// The sprung humanoid: humanoid.toml's bodies with each shin split by a passive shock absorber,
// which gives its hash and its joint kinds; the plain humanoid's hash is what it was.
TEST(PrismaticJoint, TheSprungHumanoidHasTwoPassiveShocks) {
  const RobotDescription r = load_robot(kSourceDir + "/robots/models/humanoid-shocks.toml");
  EXPECT_EQ(r.name, "humanoid-shocks");
  EXPECT_EQ(r.bodies.size(), 16u);
  ASSERT_EQ(r.joints.size(), 15u);
  EXPECT_EQ(r.driven_joints().size(), 13u);
  for (const char* name : {"shock_l", "shock_r"}) {
    const int j = r.find_joint(name);
    ASSERT_GE(j, 0) << name;
    EXPECT_TRUE(r.joints[j].prismatic());
    EXPECT_EQ(r.joints[j].stiffness, 31000.0);
    EXPECT_EQ(r.joints[j].damping, 1800.0);
  }
  EXPECT_EQ(r.joints[r.find_joint("shock_l")].mirror, r.find_joint("shock_r"));
  // The weight on each shock, over its stiffness: about 1 cm of sag standing.
  double unsprung = 0.0;
  for (const char* name : {"foot_l", "foot_r", "lower_shin_l", "lower_shin_r"}) {
    unsprung += r.bodies[r.find_body(name)].mass.mass;
  }
  const double sag = 0.5 * (r.total_mass() - unsprung) * 9.81 / 31000.0;
  EXPECT_NEAR(sag, 0.01, 0.0005);
  EXPECT_NEAR(r.total_mass(), 70.0, 1e-3);
}

TEST(LoadErrors, PrismaticJointWithoutAxis) {
  EXPECT_EQ(error_of(two_boxes_and("type = \"prismatic\"\nparent = \"a\"\nchild = \"b\"\n"
                                   "anchor = [0.0, 0.2]\n")),
            "t.toml:18:1: joint 'shock': axis: missing; expected axis = [x, y] (in the parent's "
            "frame)");
}

TEST(LoadErrors, PrismaticAxisOfNoLength) {
  EXPECT_EQ(
      error_of(two_boxes_and("type = \"prismatic\"\nparent = \"a\"\nchild = \"b\"\n"
                             "anchor = [0.0, 0.2]\naxis = [0, 0]\n")),
      "t.toml:24:8: joint 'shock': axis: the direction [0, 0] has no length; expected [x, y], "
      "not both 0");
}

TEST(LoadErrors, PrismaticLimitsInDegrees) {
  EXPECT_EQ(error_of(two_boxes_and("type = \"prismatic\"\nparent = \"a\"\nchild = \"b\"\n"
                                   "anchor = [0.0, 0.2]\naxis = [0, 1]\nlimits_deg = [-5, 5]\n")),
            "t.toml:25:14: joint 'shock': limits_deg: not used by a prismatic joint (only revolute "
            "joints take limits_deg)");
}

TEST(LoadErrors, AxisOnARevoluteJoint) {
  EXPECT_EQ(error_of(two_boxes_and("parent = \"a\"\nchild = \"b\"\n"
                                   "anchor = [0.0, 0.2]\naxis = [0, 1]\n")),
            "t.toml:23:8: joint 'shock': axis: not used by a revolute joint (only prismatic joints "
            "take axis)");
}

TEST(LoadErrors, PrismaticRestOutsideItsLimits) {
  EXPECT_EQ(error_of(two_boxes_and("type = \"prismatic\"\nparent = \"a\"\nchild = \"b\"\n"
                                   "anchor = [0.0, 0.2]\naxis = [0, 1]\nlimits = [-0.05, 0.02]\n"
                                   "rest = 0.03\n")),
            "t.toml:26:8: joint 'shock': rest: 0.03 m is outside the limits [-0.05, 0.02] m");
}

TEST(LoadErrors, PassivePrismaticJointWithAForceLimit) {
  EXPECT_EQ(
      error_of(two_boxes_and("type = \"prismatic\"\nparent = \"a\"\nchild = \"b\"\n"
                             "anchor = [0.0, 0.2]\naxis = [0, 1]\nmax_force = 100\n")),
      "t.toml:25:13: joint 'shock': max_force: only an actuated prismatic joint takes it; add "
      "actuated = true");
}

TEST(LoadErrors, ActuatedPrismaticJointWithoutLimits) {
  EXPECT_EQ(error_of(two_boxes_and("type = \"prismatic\"\nparent = \"a\"\nchild = \"b\"\n"
                                   "anchor = [0.0, 0.2]\naxis = [0, 1]\nactuated = true\n")),
            "t.toml:25:12: joint 'shock': actuated: an actuated prismatic joint needs limits = "
            "[lower, upper] (m), the range the controller's rest position is chosen in");
}

TEST(LoadErrors, NegativePrismaticDamping) {
  EXPECT_EQ(error_of(two_boxes_and("type = \"prismatic\"\nparent = \"a\"\nchild = \"b\"\n"
                                   "anchor = [0.0, 0.2]\naxis = [0, 1]\ndamping = -1\n")),
            "t.toml:25:11: joint 'shock': damping: expected a number >= 0 (N s/m), got -1");
}

TEST(LoadErrors, UnknownJointType) {
  EXPECT_EQ(error_of(two_boxes_and("type = \"ball\"\n")),
            "t.toml:20:8: joint 'shock': type: unknown joint type 'ball'; expected 'revolute' or "
            "'prismatic'");
}

TEST(LoadErrors, KeyNotUsedByTheShape) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

radius = 0.1
)"),
            "t.toml:11:10: body 'a': radius: not used by shape 'box' (a box takes size)");
}

TEST(LoadErrors, ZeroRadius) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "circle"
radius = 0
)"),
            "t.toml:14:10: body 'b': radius: expected a positive number (m), got 0");
}

TEST(LoadErrors, RestitutionAboveOne) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "circle"
radius = 0.1
position = [0, 1]
mass = 1
restitution = 1.5
)"),
            "t.toml:17:15: body 'b': restitution: expected a restitution from 0 to 1, got 1.5");
}

TEST(LoadErrors, DuplicateRole) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

role = "head"

[[body]]
name = "b"
shape = "circle"
radius = 0.1
position = [0, 1]
mass = 1
role = "head"
)"),
            "t.toml:19:8: body 'b': role: role 'head' is already given to body 'a'; each role goes "
            "to at most one body");
}

TEST(LoadErrors, UnknownRole) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

role = "left_hand"
)"),
            "t.toml:11:8: body 'a': role: unknown role 'left_hand'; expected head, left_foot or "
            "right_foot");
}

TEST(LoadErrors, SegmentWithoutRobotHeight) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"
mass = 70

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
segment = "shank"
)"),
            "t.toml:10:11: body 'a': segment: needs the body's total mass and height: expected "
            "mass = M (kg) and height = H (m) in [robot]");
}

TEST(LoadErrors, UnknownSegment) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"
mass = 70
height = 1.75

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
segment = "shin"
)"),
            "t.toml:11:11: body 'a': segment: unknown segment 'shin'; expected one of head, neck, "
            "upper_torso, lower_torso, upper_arm, forearm, thigh, shank, foot");
}

TEST(LoadErrors, UnknownShape) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "sphere"
)"),
            "t.toml:13:9: body 'b': shape: unknown shape 'sphere'; expected box, polygon, circle "
            "or capsule");
}

TEST(LoadErrors, NegativeSize) {
  EXPECT_EQ(
      error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, -0.1]
)"),
      "t.toml:14:8: body 'b': size: expected a positive width and height (m), got [0.2, -0.1]");
}

TEST(LoadErrors, SizeNotAnArray) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = "big"
)"),
            "t.toml:14:8: body 'b': size: expected an array of 2 numbers [width, height] (m), got "
            "a string");
}

TEST(LoadErrors, JointBetweenTwoStaticBodies) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

fixed = true

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
fixed = true

[[joint]]
name = "j"
parent = "a"
child = "b"
anchor = [0, 0.2]
)"),
            "t.toml:23:9: joint 'j': joins 'a' and 'b', which are both static; expected at least "
            "one moving body");
}

TEST(LoadErrors, NegativeStrength) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j"
parent = "a"
child = "b"
anchor = [0, 0.2]
max_torque = -10
)"),
            "t.toml:23:14: joint 'j': max_torque: expected a number >= 0 (N m), got -10");
}

TEST(LoadErrors, SubstepsNotAnInteger) {
  EXPECT_EQ(world_error_of(R"([world]
substeps = 8.0

[robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0
)"),
            "t.toml:2:12: world: substeps: expected an integer from 1 to 10000, got 8.0");
}

TEST(LoadErrors, UnknownKeyListsTheKnownOnes) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j"
colour = "red"
)"),
            "t.toml:20:1: joint 'j': colour: unknown key; expected one of name, type, parent, "
            "child, anchor, limits, limits_deg, max_stiffness, max_torque, mirror, axis, "
            "stiffness, rest, damping, actuated, max_force");
}

TEST(LoadErrors, UnknownTopLevelKey) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[bodys]]
name = "b"
)"),
            "t.toml:11:3: bodys: unknown key (did you mean 'body'?)");
}

TEST(LoadErrors, AngleRadiansAsDegrees) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

angle = 90
)"),
            "t.toml:11:9: body 'a': angle: expected radians, at most 2 pi in size, got 90; for "
            "degrees write angle_deg");
}

TEST(LoadErrors, LimitsRadiansAsDegrees) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "b"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.3]
mass = 1.0

[[joint]]
name = "j"
parent = "a"
child = "b"
anchor = [0, 0.2]
limits = [-45, 30]
)"),
            "t.toml:23:10: joint 'j': limits: [-45, 30] spans more than a full turn; expected "
            "radians within 2 pi (for degrees write limits_deg)");
}

TEST(LoadErrors, HeightInCentimetres) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"
mass = 70
height = 175
)"),
            "t.toml:4:10: robot: height: expected a human height in metres (at most 3), got 175; "
            "centimetres?");
}

TEST(LoadErrors, QuotedInf) {
  EXPECT_EQ(
      error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

friction = "inf"
)"),
      "t.toml:11:12: body 'a': friction: expected a friction coefficient from 0 to 1000 or inf, "
      "got the string \"inf\"; write inf without quotes");
}

TEST(LoadErrors, NameWithASpace) {
  EXPECT_EQ(error_of(R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0

[[body]]
name = "left foot"
)"),
            "t.toml:12:8: body #2: name: name \"left foot\" has a character other than letters, "
            "digits, '_', '-' and '.'; expected a plain name like \"knee_l\"");
}

// The same kind of mistakes in real files: the message names the file as given.
TEST(LoadErrorsInFiles, NameTheFileLineAndColumn) {
  const std::string dir = kSourceDir + "/tests/data/bad/";
  EXPECT_EQ(file_error_of(dir + "unknown_parent.toml"),
            dir + "unknown_parent.toml:21:10: joint 'knee_l': parent 'thigh_x' is not a body");
  EXPECT_EQ(file_error_of(dir + "syntax_error.toml"),
            dir +
                "syntax_error.toml:2:7: TOML syntax error: Error while parsing table header: "
                "expected ']', saw '\\n'");
  EXPECT_EQ(file_error_of(dir + "mirror_one_way.toml"),
            dir +
                "mirror_one_way.toml:31:10: joint 'hip_l': mirror: joint 'hip_r' does not name "
                "'hip_l' back; expected mirror = \"hip_l\" in joint 'hip_r'");
  EXPECT_EQ(file_error_of(dir + "misspelt_key.toml"),
            dir + "misspelt_key.toml:15:1: body 'b': sise: unknown key (did you mean 'size'?)");
  EXPECT_EQ(file_error_of(dir + "nonconvex_polygon.toml"),
            dir +
                "nonconvex_polygon.toml:15:12: body 'p': vertices: the polygon is not convex "
                "(point [0, 1] lies on or outside the line of the edge from [1, 0] to "
                "[0.2, 0.2]); expected a convex polygon");
}

TEST(LoadErrorsInFiles, MissingFileAndDirectory) {
  const std::string missing = kSourceDir + "/tests/data/no_such_robot.toml";
  EXPECT_EQ(file_error_of(missing),
            missing +
                ":1:1: file: cannot open (No such file or directory); expected a robot file "
                "(.toml)");
  const std::string dir = kSourceDir + "/tests/data";
  EXPECT_EQ(file_error_of(dir), dir + ":1:1: file: is a directory; expected a robot file (.toml)");
}

// Every message is one line that starts with FILE:LINE:COLUMN.
TEST(LoadErrors, AreOneLineWithAPosition) {
  const std::string text = "[robot]\nname = \"r\"\n[[body]]\nname = \"a\\nb\"\nshape = 3\n";
  const std::string message = error_of(text, "multi.toml");
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  EXPECT_EQ(message,
            "multi.toml:4:8: body #1: name: name \"a\\nb\" has a character other than letters, "
            "digits, '_', '-' and '.'; expected a plain name like \"knee_l\"");
}

// collision_group: a plain name, as body names are.
const char* kGrouped = R"([robot]
name = "r"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.2]
position = [0.0, 0.1]
mass = 1.0
collision_group = GROUP
)";

std::string grouped(const std::string& group) {
  std::string text = kGrouped;
  text.replace(text.find("GROUP"), 5, group);
  return text;
}

TEST(LoadErrors, CollisionGroupEmpty) {
  EXPECT_EQ(error_of(grouped("\"\"")),
            "t.toml:10:19: body 'a': collision_group: expected a non-empty name");
}

TEST(LoadErrors, CollisionGroupNotAPlainName) {
  EXPECT_EQ(error_of(grouped("\"boxes/1\"")),
            "t.toml:10:19: body 'a': collision_group: name \"boxes/1\" has a character other "
            "than letters, digits, '_', '-' and '.'; expected a plain name like \"knee_l\"");
}

TEST(LoadErrors, CollisionGroupNotAString) {
  EXPECT_EQ(error_of(grouped("3")),
            "t.toml:10:19: body 'a': collision_group: expected a string, got an integer");
}

TEST(LoadValid, CollisionGroupIsKeptAndOptional) {
  EXPECT_EQ(parse_robot(grouped("\"stack\""), "t.toml").bodies[0].collision_group, "stack");
  std::string plain = kGrouped;
  plain.erase(plain.find("collision_group"));
  EXPECT_EQ(parse_robot(plain, "t.toml").bodies[0].collision_group, "");
}

// Loading never crashes and never half-loads: every truncation and every one-line deletion of
// the humanoid either loads completely or throws LoadError.
TEST(LoadErrors, DamagedHumanoidNeverCrashes) {
  std::ifstream in(kSourceDir + "/robots/models/humanoid.toml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  ASSERT_FALSE(text.empty());
  int errors = 0;
  const auto attempt = [&](const std::string& damaged) {
    try {
      const RobotDescription r = parse_robot(damaged, "damaged.toml");
      for (const JointDesc& j : r.joints) {
        ASSERT_GE(j.child, 0);
        ASSERT_LT(j.child, static_cast<int>(r.bodies.size()));
        ASSERT_LT(j.parent, static_cast<int>(r.bodies.size()));
      }
    } catch (const LoadError& e) {
      ++errors;
      const std::string message = e.what();
      ASSERT_EQ(message.rfind("damaged.toml:", 0), 0u) << message;
      ASSERT_EQ(message.find('\n'), std::string::npos) << message;
    }
  };
  for (std::size_t cut = 0; cut < text.size(); cut += 37) attempt(text.substr(0, cut));
  std::vector<std::string> lines;
  std::stringstream split(text);
  for (std::string line; std::getline(split, line);) lines.push_back(line);
  for (std::size_t skip = 0; skip < lines.size(); ++skip) {
    std::string damaged;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      if (i != skip) damaged += lines[i] + "\n";
    }
    attempt(damaged);
  }
  EXPECT_GT(errors, 100);
}

// ---------------------------------------------------------------------------------------------
// What a valid file may say.

constexpr const char* kHeader = "[robot]\nname = \"r\"\n";

TEST(LoadValid, ClockwisePolygonIsStoredCounterClockwise) {
  const RobotDescription r = parse_robot(std::string(kHeader) + R"(
[[body]]
name = "p"
shape = "polygon"
vertices = [[0, 0], [0, 1], [2, 0]]
position = [0, 0]
mass = 3
)",
                                         "t.toml");
  const std::vector<Vec2>& v = r.bodies[0].shape.vertices;
  ASSERT_EQ(v.size(), 3u);
  double twice_area = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % v.size()];
    twice_area += a.x * b.y - a.y * b.x;
  }
  EXPECT_NEAR(twice_area, 2.0, 1e-12);  // positive: counter-clockwise
  EXPECT_NEAR(r.bodies[0].mass.center.x, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(r.bodies[0].mass.inertia, 3.0 * 5.0 / 18.0, 1e-12);
}

TEST(LoadValid, InfiniteFrictionDensityCapsuleRadiansAndWorldDefaults) {
  const RobotDescription r = parse_robot(std::string(kHeader) + R"(
[world]
gravity = [0, -1.62]
control_dt = 0.01
substeps = 4
ground_friction = inf
ground_restitution = 0.5

[[body]]
name = "c"
shape = "capsule"
radius = 0.05
length = 0.4
position = [1, 0.05]
angle = 0.25
density = 10
friction = inf
restitution = 1
)",
                                         "t.toml");
  const BodyDesc& b = r.bodies[0];
  EXPECT_TRUE(std::isinf(b.friction));
  EXPECT_EQ(b.restitution, 1.0);
  EXPECT_EQ(b.angle, 0.25);
  EXPECT_EQ(b.shape.kind, ShapeKind::kCapsule);
  EXPECT_DOUBLE_EQ(b.shape.half_length, 0.2);
  EXPECT_NEAR(b.mass.mass, 10.0 * (0.4 * 0.1 + std::numbers::pi * 0.0025), 1e-12);
  const WorldSettings w = world_for(r);
  EXPECT_EQ(w.gravity, (Vec2{0.0, -1.62}));
  EXPECT_EQ(w.control_dt, 0.01);
  EXPECT_EQ(w.substeps, 4);
  EXPECT_TRUE(std::isinf(w.ground_friction));
  EXPECT_EQ(w.ground_restitution, 0.5);
}

TEST(LoadValid, FixedBodyNeedsNoMassAndJointsToTheGround) {
  const RobotDescription r = parse_robot(std::string(kHeader) + R"(
[[body]]
name = "wall"
shape = "box"
size = [0.1, 2]
position = [0, 1]
fixed = true

[[body]]
name = "door"
shape = "box"
size = [1, 0.1]
position = [0.5, 1.95]
angle_deg = 90
mass = 5

[[joint]]
name = "hinge"
parent = "wall"
child = "door"
anchor = [0.0, 1.95]
limits_deg = [-90, 90]
)",
                                         "t.toml");
  EXPECT_TRUE(r.bodies[0].fixed);
  EXPECT_EQ(r.total_mass(), 5.0);  // the fixed body does not count
  const JointDesc& j = r.joints[0];
  EXPECT_NEAR(j.reference_angle, std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(j.lower, -std::numbers::pi / 2, 1e-15);
  EXPECT_EQ(j.max_torque, 0.0);  // a passive joint
  EXPECT_EQ(j.mirror, -1);
}

// ---------------------------------------------------------------------------------------------
// The hash: of the loaded values, not of the text.

const char* kHashed = R"(format = 1
[robot]
name = "h"

[[body]]
name = "a"
shape = "box"
size = [0.2, 0.1]
position = [0.0, 0.05]
mass = 1.0
friction = 1.0

[[body]]
name = "b"
shape = "circle"
radius = 0.1
position = [0.0, 0.3]
mass = 2

[[joint]]
name = "j"
parent = "a"
child = "b"
anchor = [0.0, 0.2]
limits_deg = [-30, 45]
max_torque = 10
)";

// The same robot: other whitespace, comments, key order, 1 vs 1.0 vs 1e-1, defaults spelt out
// (restitution 0, angle 0, type revolute, max_stiffness 0), the format line dropped.
TEST(RobotHash, IsStableAcrossReformatting) {
  const std::string reformatted = R"(# a comment
[robot]   # trailing comment
name="h"
[[body]]
shape="box"
name="a"
mass=1
position=[ 0 , 0.05 ]
size=[0.2,0.1]
friction=1
restitution=0.0
angle_deg=0
[[body]]
name = "b"
position = [0, 0.3]
radius = 1e-1
shape = "circle"
mass = 2.0
[[joint]]
max_torque = 10.0
limits_deg = [-30.0, 45.0]
anchor = [0, 0.2]
child = "b"
parent = "a"
type = "revolute"
name = "j"
max_stiffness = 0
)";
  const std::uint64_t h1 = parse_robot(kHashed, "one.toml").hash;
  const std::uint64_t h2 = parse_robot(reformatted, "two.toml").hash;
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h1, parse_robot(kHashed, "elsewhere/one.toml").hash);  // the file name is not hashed
}

TEST(RobotHash, ChangesWhenAValueChanges) {
  const std::string base = kHashed;
  const std::uint64_t h = parse_robot(base, "t.toml").hash;
  const auto changed = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    return parse_robot(text, "t.toml").hash;
  };
  EXPECT_NE(changed("mass = 2", "mass = 2.001"), h);
  EXPECT_NE(changed("name = \"h\"", "name = \"h2\""), h);
  EXPECT_NE(changed("[-30, 45]", "[-30, 46]"), h);
  EXPECT_NE(changed("max_torque = 10", "max_torque = 11"), h);
  EXPECT_NE(changed("friction = 1.0", "friction = 0.9"), h);
  EXPECT_NE(changed("anchor = [0.0, 0.2]", "anchor = [0.01, 0.2]"), h);
  EXPECT_NE(changed("radius = 0.1", "radius = 0.11"), h);
  EXPECT_NE(changed("mass = 2\n", "mass = 2\ncollision_group = \"g\"\n"), h);
}

// The collision group is hashed only when given, so every file without it keeps its hash: the
// humanoid's is still the one the shipped controllers (evolution/pilots) were made for.
TEST(RobotHash, UnchangedWithoutACollisionGroup) {
  EXPECT_EQ(load_robot(kSourceDir + "/robots/models/humanoid.toml").hash, 0xb63f0734429a9c2bULL);
  const std::string base = kHashed;
  const auto with_group = [&](const std::string& group) {
    std::string text = base;
    text.replace(text.find("mass = 2\n"), 9, "mass = 2\ncollision_group = \"" + group + "\"\n");
    return parse_robot(text, "t.toml").hash;
  };
  EXPECT_NE(with_group("g"), with_group("h"));
  EXPECT_EQ(with_group("g"), with_group("g"));
}

}  // namespace
}  // namespace gaitlab
