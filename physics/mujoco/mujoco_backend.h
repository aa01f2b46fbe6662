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

// The damping ratio of MuJoCo's contact spring-damper (solref's second number) that bounces at
// restitution e in (0, 1): the contact entered at speed v and let go as soon as it would pull
// leaves at e v (mujoco_backend.cc). Exposed for the tests, without MuJoCo types.
double dampratio_for_restitution(double e);

}  // namespace gaitlab
