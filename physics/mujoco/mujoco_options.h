// The MuJoCo backend's own options, set as mujoco.KEY ([world.mujoco] in a robot file,
// [physics.mujoco] in an evolution config, --engine-option mujoco.KEY=VALUE; the keys are the
// member names below, mujoco_option_schema()). No MuJoCo types here.
#pragma once

#include "util/schema.h"

namespace gaitlab {

// The integrators of MuJoCo 2.2.2 (mjtIntegrator): semi-implicit Euler, 4th-order Runge-Kutta,
// and Euler implicit in the velocity (damping and the joint springs' c w are not affected: the
// springs are applied forces, evaluated by gaitlab).
enum class MujocoIntegrator { kEuler, kRk4, kImplicit };
// MuJoCo's constraint solvers (mjtSolver): projected Gauss-Seidel on the dual, conjugate
// gradient and Newton on the primal.
enum class MujocoSolver { kPgs, kCg, kNewton };
// Friction cones (mjtCone): a pyramid of 2 (condim 3: 4) edges, or the exact elliptic cone.
enum class MujocoCone { kPyramidal, kElliptic };

struct MujocoOptions {
  MujocoIntegrator integrator = MujocoIntegrator::kEuler;  // the other engines' kind of step
  MujocoSolver solver = MujocoSolver::kNewton;             // MuJoCo's default
  int iterations = 100;                                    // MuJoCo's default
  double tolerance = 1e-8;                                 // MuJoCo's default
  // Iterations of the no-slip solver, a PGS pass without the soft constraints' regularisation
  // that removes the slip MuJoCo's soft friction allows at rest (0: off, MuJoCo's default).
  int noslip_iterations = 10;
  MujocoCone cone = MujocoCone::kElliptic;  // MuJoCo's default
  // Contact softness, the solref and solimp of every contact: a mass-spring-damper of time
  // constant contact_timeconst (s) and damping ratio contact_dampratio, reached with impedance
  // solimp (dmin, dmax, width). MuJoCo's default time constant is 0.02 s; 0.01 s here: at 0.02 s
  // the humanoid held in its start pose by half-strength springs (tests/apps/evaluate_test.cc)
  // rocks back on its soft soles by 3.3 cm in 3 s, at 0.01 s by 1.3 mm (Box2D, ODE, Bullet: 3.5
  // to 5.5 mm); at 0.005 s (2.4 steps of 1/480 s) a box dropped 0.3 m bounces 13 mm. MuJoCo
  // raises a time constant below 2 dt to 2 dt (at 2 substeps and fewer).
  double contact_timeconst = 0.01;
  double contact_dampratio = 1.0;
  // A contact of restitution e > 0 while it bounces: a spring of natural frequency
  // 1 / restitution_timeconst with the damping ratio that bounces at e (mujoco_backend.cc).
  // 0.005 s: 200 /s, a period of 15 steps of 1/480 s, about the stiffness the e = 0.5 contact
  // had when this was MuJoCo's (timeconst, dampratio) pair at 0.02 s.
  double restitution_timeconst = 0.005;
  double contact_dmin = 0.9;  // MuJoCo's default solimp
  double contact_dmax = 0.95;
  double contact_width = 0.001;  // m
  // Ratio of frictional to normal constraint impedance (MuJoCo's impratio, default 1).
  double impratio = 1.0;
};

const Schema<MujocoOptions>& mujoco_option_schema();

}  // namespace gaitlab
