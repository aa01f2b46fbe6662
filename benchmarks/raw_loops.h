// Bare loops over each engine's own API, for the throughput scenario's overhead figure: the
// same humanoid, built from the same RobotDescription with the same parameters as the gaitlab
// backend (shapes, masses, joints, limits, friction, solver settings), driven by the same
// schedule of springs, with the spring torque k (r - a) - c w, clamped to the joint's strength,
// evaluated at every physics substep from the engine's own joint read-out. No gaitlab layer in
// between: no State, no probes, no checks. Engine headers are included only in raw_<engine>.cc.
//
// Left out, because a bare program would not have them: the backends' input checks, the State
// read-out and its finiteness check (every control step in gaitlab), contact feedback, foot
// anchoring. Kept, because the scene must be the same scene: Box2D's skin correction; ODE's
// demo_plane2d correction and early hinge stops; Bullet's planar factors, torques as impulses,
// split-impulse settings and early hinge limits; joint angles from unwrapped body angles
// (every engine's own hinge angle wraps at +-pi, inside the shoulders' 180-degree range).
// Only box shapes are supported (the humanoid is boxes).
#pragma once

#include <ctime>
#include <span>
#include <string_view>
#include <vector>

#include "physics/settings.h"
#include "physics/simulation.h"
#include "robots/description.h"

namespace gaitlab::bench {

// CPU time of the calling thread, s: on a shared machine it leaves out the time other
// processes had the core, which wall time does not.
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct RawRun {
  double wall_s = 0.0;    // timed part: every control step after the first
  double cpu_s = 0.0;     // the same part's thread CPU time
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
