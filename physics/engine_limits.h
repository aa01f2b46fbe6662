// The last check before an engine sees a description: every backend's reset calls
// validate_for_engines (physics/backend.cc), so that no value reaches an engine that would
// assert on it (ODE's dxNormalize4, Box2D's b2Body::SetMassData) and abort the process. The
// loader holds robot files to the same limits (robots/limits.h) with the file's positions; this
// catches what skips it, a description or settings built in code.
#pragma once

#include "physics/settings.h"
#include "robots/description.h"

namespace gaitlab {

// Throws SimulationError "body 'NAME': mass: expected a mass from 1e-06 to 1e+06 kg, got 1e-08"
// (or joint 'NAME': ..., world: KEY: ...) for the first value out of robots/limits.h's bounds.
void validate_for_engines(const RobotDescription& robot, const WorldSettings& settings);

}  // namespace gaitlab
