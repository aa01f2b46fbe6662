// The ODE backend's own options, set as ode.KEY ([world.ode] in a robot file, [physics.ode] in
// an evolution config, --engine-option ode.KEY=VALUE). No ODE types.
#pragma once

#include <limits>

#include "util/schema.h"

namespace gaitlab {

// dWorldStep (a direct LCP solve, ODE's most accurate) or dWorldQuickStep (iterative SOR).
enum class OdeStepper { kWorldStep, kQuickStep };

struct OdeOptions {
  OdeStepper solver = OdeStepper::kWorldStep;
  int quickstep_iterations = 20;  // dWorldSetQuickStepNumIterations, ODE's default 20
  // ODE's soft contact: error reduction (the share of the penetration removed per step) and
  // constraint force mixing (softness); together a spring of ERP / (dt CFM) N/m and a damper of
  // (1 - ERP) / CFM N s/m per contact point (9.6e6 N/m and 8e4 N s/m at 1/480 s).
  double contact_erp = 0.2;
  double contact_cfm = 1e-5;
  double surface_layer = 1e-4;  // m, penetration ODE leaves before pushing out (no jitter)
  // m/s, the fastest a contact pushes a penetrating body out (dWorldSetContactMaxCorrectingVel;
  // ODE's default, no limit). The push-out is what bounces a ball with restitution 0 (11 mm
  // from a 1 m drop at 8 substeps; bench-physics bounce): 0.1 m/s takes it away, and lets the
  // landing sink 7 mm instead of 0.6.
  double max_correcting_velocity = std::numeric_limits<double>::infinity();
};

const Schema<OdeOptions>& ode_option_schema();

}  // namespace gaitlab
