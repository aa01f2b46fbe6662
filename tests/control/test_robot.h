// A hand-built 14-body, 13-joint humanoid for the control tests, so that they do not depend on
// the loader or on robots/models/humanoid.toml. Masses and centres are set directly (some
// centres off the body origin, to test that features use the centre of mass). Left joints are
// listed before right ones, to test that sides come from the feet, not from the order.
#pragma once

#include <numbers>
#include <string>
#include <vector>

#include "robots/description.h"

namespace gaitlab::testing {

inline BodyDesc make_body(std::string name, Vec2 position, double mass, Vec2 center = {},
                          BodyRole role = BodyRole::kNone) {
  BodyDesc b;
  b.name = std::move(name);
  b.shape.kind = ShapeKind::kBox;
  b.shape.half_extents = {0.05, 0.1};
  b.position = position;
  b.mass.mass = mass;
  b.mass.center = center;
  b.mass.inertia = 0.01 * mass;
  b.role = role;
  return b;
}

inline JointDesc make_joint(std::string name, int parent, int child, Vec2 anchor, double lower_deg,
                            double upper_deg, double max_stiffness, bool limited = true) {
  JointDesc j;
  j.name = std::move(name);
  j.parent = parent;
  j.child = child;
  j.anchor = anchor;
  j.limited = limited;
  j.lower = lower_deg * std::numbers::pi / 180.0;
  j.upper = upper_deg * std::numbers::pi / 180.0;
  j.max_stiffness = max_stiffness;
  j.max_torque = max_stiffness / 4.0;
  return j;
}

// Body indices of test_humanoid().
enum TestBody {
  kPelvis,
  kChest,
  kNeck,
  kHead,
  kUpperArmL,
  kForearmL,
  kUpperArmR,
  kForearmR,
  kThighL,
  kShinL,
  kFootL,
  kThighR,
  kShinR,
  kFootR
};
// Joint indices of test_humanoid().
enum TestJoint {
  kWaist,
  kNeckJoint,
  kNod,
  kShoulderL,
  kElbowL,
  kShoulderR,
  kElbowR,
  kHipL,
  kKneeL,
  kAnkleL,
  kHipR,
  kKneeR,
  kAnkleR
};

inline RobotDescription test_humanoid() {
  RobotDescription r;
  r.name = "test_humanoid";
  r.source = "test_robot.h";
  r.hash = 0x0123456789abcdefULL;
  r.bodies = {
      make_body("pelvis", {0.0, 1.0}, 10.0, {0.0, 0.02}),
      make_body("chest", {0.0, 1.3}, 20.0, {0.01, 0.05}),
      make_body("neck", {0.0, 1.5}, 1.0),
      make_body("head", {0.0, 1.62}, 5.0, {0.02, 0.03}, BodyRole::kHead),
      make_body("upper_arm_l", {0.0, 1.25}, 2.0),
      make_body("forearm_l", {0.0, 1.0}, 1.5),
      make_body("upper_arm_r", {0.0, 1.25}, 2.0),
      make_body("forearm_r", {0.0, 1.0}, 1.5),
      make_body("thigh_l", {0.0, 0.75}, 7.0, {0.0, 0.01}),
      make_body("shin_l", {0.0, 0.35}, 3.5),
      make_body("foot_l", {0.05, 0.035}, 1.0, {0.03, -0.01}, BodyRole::kLeftFoot),
      make_body("thigh_r", {0.0, 0.75}, 7.0, {0.0, 0.01}),
      make_body("shin_r", {0.0, 0.35}, 3.5),
      make_body("foot_r", {0.05, 0.035}, 1.0, {0.03, -0.01}, BodyRole::kRightFoot),
  };
  r.joints = {
      make_joint("waist", kPelvis, kChest, {0.0, 1.15}, -30, 60, 600),
      make_joint("neck", kChest, kNeck, {0.0, 1.45}, 0, 0, 100, /*limited=*/false),
      make_joint("nod", kNeck, kHead, {0.0, 1.55}, -45, 45, 100),
      make_joint("shoulder_l", kChest, kUpperArmL, {0.0, 1.4}, -90, 180, 300),
      make_joint("elbow_l", kUpperArmL, kForearmL, {0.0, 1.1}, 0, 150, 200),
      make_joint("shoulder_r", kChest, kUpperArmR, {0.0, 1.4}, -90, 180, 300),
      make_joint("elbow_r", kUpperArmR, kForearmR, {0.0, 1.1}, 0, 150, 200),
      make_joint("hip_l", kPelvis, kThighL, {0.0, 0.95}, -30, 120, 800),
      make_joint("knee_l", kThighL, kShinL, {0.0, 0.55}, -150, 0, 800),
      make_joint("ankle_l", kShinL, kFootL, {0.0, 0.07}, -45, 30, 500),
      make_joint("hip_r", kPelvis, kThighR, {0.0, 0.95}, -30, 120, 800),
      make_joint("knee_r", kThighR, kShinR, {0.0, 0.55}, -150, 0, 800),
      make_joint("ankle_r", kShinR, kFootR, {0.0, 0.07}, -45, 30, 500),
  };
  const auto pair = [&r](int a, int b) {
    r.joints[a].mirror = b;
    r.joints[b].mirror = a;
  };
  pair(kShoulderL, kShoulderR);
  pair(kElbowL, kElbowR);
  pair(kHipL, kHipR);
  pair(kKneeL, kKneeR);
  pair(kAnkleL, kAnkleR);
  return r;
}

// The left/right partner of each body of test_humanoid() (itself for the centre line).
inline int mirror_body(int body) {
  switch (body) {
    case kUpperArmL:
      return kUpperArmR;
    case kUpperArmR:
      return kUpperArmL;
    case kForearmL:
      return kForearmR;
    case kForearmR:
      return kForearmL;
    case kThighL:
      return kThighR;
    case kThighR:
      return kThighL;
    case kShinL:
      return kShinR;
    case kShinR:
      return kShinL;
    case kFootL:
      return kFootR;
    case kFootR:
      return kFootL;
    default:
      return body;
  }
}

}  // namespace gaitlab::testing
