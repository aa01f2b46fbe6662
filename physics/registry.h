// The backend registry: every engine by name, so that `--backend NAME` works in every program
// and the conformance suite can loop over all of them. Adding an engine is its folder, its line
// in registry.cc and the CMake that finds it.
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "physics/backend.h"
#include "physics/bare_loop.h"
#include "util/schema.h"

namespace gaitlab {

// Names of the registered backends, in a fixed order ("box2d", "ode", "bullet", "mujoco").
const std::vector<std::string>& backend_names();

// A new, empty backend (call reset() to build a world). Throws std::invalid_argument naming
// the known backends if `name` is not one of them.
std::unique_ptr<PhysicsBackend> make_backend(std::string_view name);

// The schema of an engine's own options (ENGINE.KEY), or nullptr if `name` is no engine.
const SchemaBase* engine_option_schema(std::string_view name);

// The backend's bare loop over its engine's own API (physics/bare_loop.h), or nullptr when it
// has none. Throws std::invalid_argument as make_backend does for an unknown name.
BareLoop bare_loop(std::string_view name);

}  // namespace gaitlab
