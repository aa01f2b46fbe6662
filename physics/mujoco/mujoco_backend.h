// The MuJoCo 2.2.2 backend (planar as MuJoCo's walker2d: a root of slide x, slide z and a hinge
// about y, hinges at the joints). MuJoCo's headers are included only in this folder's files.
#pragma once

#include <memory>

#include "physics/backend.h"
#include "physics/bare_loop.h"

namespace gaitlab {

std::unique_ptr<PhysicsBackend> make_mujoco_backend();

// The throughput scene on bare MuJoCo, the same model stepped the same way (physics/bare_loop.h;
// mujoco_bare_loop.cc).
BareLoopRun mujoco_bare_loop(const RobotDescription& robot, const WorldSettings& settings,
                             std::span<const SpringCommand> schedule, int control_steps);

}  // namespace gaitlab
