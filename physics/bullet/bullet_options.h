// Knobs of the Bullet backend that the study varies (tests/physics/bullet_test.cc measures the
// foot skating under each). make_bullet_backend() uses the defaults below; no Bullet types here.
#pragma once

#include <memory>

#include "physics/backend.h"

namespace gaitlab {

struct BulletOptions {
  // The ground: a thick static box (box-box and polyhedral clipping give a full contact
  // manifold, up to 4 points, in one step) or a btStaticPlaneShape (Bullet's convex-plane
  // algorithm adds only one point, the support vertex, per step).
  bool box_ground = true;
  // Points added per step by perturbing a convex shape against a plane (Bullet's
  // setPlaneConvexMultipointIterations); 0 keeps Bullet's default of a single point.
  int plane_multipoint_iterations = 0;
  int solver_iterations = 10;  // Bullet's default 10
  bool split_impulse = true;
  // Penetration deeper than this (negative, m) is recovered by the split (position-only)
  // impulse, shallower by Baumgarte in the velocity impulse. Bullet's default is -0.04; 0 always
  // splits, so penetration recovery never adds velocity (no bounce, less jitter).
  double split_impulse_threshold = 0.0;
  double contact_erp = 0.2;  // erp2: fraction of the penetration removed per step (default 0.2)
  double joint_erp = 0.2;    // erp: fraction of joint drift removed per step (default 0.2)
  double linear_slop = 0.0;  // m of penetration tolerated without correction (default 0)
  bool two_friction_directions = false;
  bool friction_direction_caching = false;
  double margin = 0.002;  // m, collision margin of the robot's boxes and polygons
};

std::unique_ptr<PhysicsBackend> make_bullet_backend(const BulletOptions& options);

}  // namespace gaitlab
