// The Bullet 3.24 backend (planar: linear factor (1,1,0), angular factor (0,0,1) on every body).
// Bullet's headers are included only in this folder's .cc files.
#pragma once

#include <memory>

#include "physics/backend.h"

namespace gaitlab {

std::unique_ptr<PhysicsBackend> make_bullet_backend();

}  // namespace gaitlab
