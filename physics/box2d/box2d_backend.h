// The Box2D 2.4.1 backend. Box2D's headers are included only in this folder's .cc files.
#pragma once

#include <memory>

#include "physics/backend.h"

namespace gaitlab {

std::unique_ptr<PhysicsBackend> make_box2d_backend();

}  // namespace gaitlab
