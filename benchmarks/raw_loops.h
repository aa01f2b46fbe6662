// Bare loops over each engine's own API, for the throughput scenario's overhead figure: the
// same humanoid, built from the same RobotDescription with the same parameters as the gaitlab
// backend (shapes, masses, joints, limits, friction, solver settings), driven by the same
// schedule of springs, with the spring torque k (r - a) - c w, clamped to the joint's strength,
// evaluated at every physics substep from the engine's own joint read-out. No gaitlab layer in
// between: no State, no probes, no checks. Engine headers are included only in raw_<engine>.cc.
//
// What is left out on purpose, because a bare program would not have it: the backends' input
// checks and State read-out (every control step in gaitlab), ODE's early engagement of hinge
// stops (physics/ode), contact feedback. What is kept because the scene needs it to be the same
// scene: Box2D's skin correction, ODE's demo_plane2d correction after each step, Bullet's
// planar factors and mixed friction. Only box shapes are supported (the humanoid is boxes).
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "physics/settings.h"
#include "physics/simulation.h"
#include "robots/description.h"

namespace gaitlab::bench {

struct RawRun {
  double wall_s = 0.0;    // timed part: every control step after the first
  long timed_steps = 0;   // physics substeps in the timed part
  std::vector<Vec2> com;  // final centre of mass of every body, to compare with gaitlab's
};

// schedule holds control_steps * joints springs: those of control step i start at
// i * joints. World creation and the first control step are not timed.
using RawLoop = RawRun (*)(const RobotDescription& robot, const WorldSettings& settings,
                           std::span<const SpringCommand> schedule, int control_steps);

// The bare loop of a registered backend, or nullptr when there is none.
RawLoop raw_loop(std::string_view backend);

RawRun raw_box2d(const RobotDescription& robot, const WorldSettings& settings,
                 std::span<const SpringCommand> schedule, int control_steps);
RawRun raw_ode(const RobotDescription& robot, const WorldSettings& settings,
               std::span<const SpringCommand> schedule, int control_steps);
RawRun raw_bullet(const RobotDescription& robot, const WorldSettings& settings,
                  std::span<const SpringCommand> schedule, int control_steps);

// Throws std::invalid_argument naming the body when the robot has a shape the bare loops do
// not build (anything but a box) or a fixed body.
void check_raw_supported(const RobotDescription& robot);

}  // namespace gaitlab::bench
