// State: the engine-neutral picture of a world at one instant, filled by every backend in the
// same conventions (SI, x forward, y up, angles counter-clockwise about +z).
#pragma once

#include <vector>

#include "robots/description.h"

namespace gaitlab {

struct BodyState {
  double x = 0.0, y = 0.0, angle = 0.0;    // position of the body origin, world angle
  double vx = 0.0, vy = 0.0, omega = 0.0;  // velocity of the body origin, angular velocity
  // What a 3D engine lets leak out of the plane: z of the body origin and the tilt, the angle
  // between the body's z axis and the world's. Zero in 2D engines.
  double z = 0.0, tilt = 0.0;
};

struct JointState {
  double angle = 0.0;  // child angle - parent angle - reference angle
  double rate = 0.0;   // its time derivative
};

struct ContactPoint {
  int body = 0;               // index of the robot body touching the ground
  Vec2 point;                 // world position
  double normal_force = 0.0;  // N, the ground's push on the body (>= 0)
};

// A contact between two bodies (each body's contacts with the ground are ContactPoints).
struct BodyContact {
  int body_a = 0, body_b = 0;  // the two bodies, body_a < body_b
  Vec2 point;                  // world position
  double normal_force = 0.0;   // N (>= 0), the push between them at this point
};

struct State {
  double time = 0.0;
  std::vector<BodyState> bodies;
  std::vector<JointState> joints;
  std::vector<ContactPoint> contacts;  // with the ground only
  // Between bodies that collide (physics/engine_rules.h, BodyCollisions), in the last step.
  std::vector<BodyContact> body_contacts;
  std::vector<Vec2> anchors;       // ground points of the foot anchors in force now
  std::vector<int> anchor_bodies;  // the body of each anchor, in the same order
  // N, the horizontal force each anchor put on its foot in the last physics step (+x forward;
  // 0 for an anchor made since), in the same order: what holding the foot took.
  std::vector<double> anchor_forces;

  // Sum of the normal forces on one body.
  double normal_force(int body) const;
  bool in_contact(int body) const;
  // Sum of the normal forces between bodies a and b (either order).
  double normal_force_between(int a, int b) const;
};

}  // namespace gaitlab
