// Hooks into the ODE backend for tests that check ODE itself (tests/physics/ode_test.cc):
// the process-global random state dWorldQuickStep draws from, and ODE's own hinge angle. No
// ODE types, so that no file outside physics/ode/ includes an ODE header.
#pragma once

#include <cstdint>

#include "physics/backend.h"

namespace gaitlab::ode_testing {

// ODE's process-global random seed (dRandGetSeed / dRandSetSeed).
std::uint64_t global_random_seed();
void set_global_random_seed(std::uint64_t seed);

// ODE's own dJointGetHingeAngle of `joint`, mapped to gaitlab's sign convention (child angle -
// parent angle - reference). `backend` must be an ODE backend after reset(). NaN when the
// joint joins two fixed bodies (ODE has no joint for it).
double hinge_angle(const PhysicsBackend& backend, int joint);

}  // namespace gaitlab::ode_testing
