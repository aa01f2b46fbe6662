// Knobs of the Bullet backend that the study varies (tests/physics/bullet_test.cc measures the
// foot skating under each). make_bullet_backend() uses the defaults below; no Bullet types here.
#pragma once

#include <memory>

#include "physics/backend.h"

namespace gaitlab {

// Bullet's constraint solvers: projected Gauss-Seidel (btSequentialImpulseConstraintSolver, the
// default), non-smooth nonlinear conjugate gradient (btNNCGConstraintSolver), and a direct
// mixed LCP solve (btMLCPSolver with btDantzigSolver).
enum class BulletSolver { kSequentialImpulse, kNNCG, kDantzig };

struct BulletOptions {
  BulletSolver solver = BulletSolver::kSequentialImpulse;
  // When > 0, every hinge is iterated this many times (btTypedConstraint::
  // setOverrideNumSolverIterations); contacts keep solver_iterations.
  int joint_iterations = 0;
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
  // Joint rows start each step from this fraction of their last impulse; 0 (the default) is
  // Bullet's behaviour, which starts them at zero. Measured: does not stop the skating.
  double joint_warmstarting_factor = 0.0;
  bool warmstarting = true;           // contacts
  double warmstarting_factor = 0.85;  // Bullet's default
  bool interleave_contact_and_friction = false;
  bool two_friction_directions = false;
  bool friction_direction_caching = false;
  double margin = 0.002;  // m, collision margin of the robot's boxes and polygons
  // Linear factor (1,1,0) and angular factor (0,0,1) on every body. Off only to study what the
  // factors do (a z-symmetric scene then stays in the plane by symmetry alone, up to round-off).
  bool planar_factors = true;
};

std::unique_ptr<PhysicsBackend> make_bullet_backend(const BulletOptions& options);

}  // namespace gaitlab
