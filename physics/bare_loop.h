// Bare loops over each engine's own API, the yardstick of the overhead figures (bench-physics'
// throughput scenario, evolution_bench): the same humanoid, built from the same
// RobotDescription with the same parameters as the gaitlab backend (shapes, masses, joints,
// limits, friction, solver settings), driven by the same schedule of springs, with the spring
// torque k (r - a) - c w, clamped to the joint's strength, evaluated at every physics substep
// from the engine's own joint read-out. No gaitlab layer in between: no State, no probes, no
// checks. Each engine's loop lives in its folder (physics/<engine>/<engine>_bare_loop.cc, the
// only other file there that includes the engine's headers) and is found through the registry
// (physics/registry.h: bare_loop).
//
// Left out, because a bare program would not have them: the backends' input checks, the State
// read-out and its finiteness check (every control step in gaitlab), contact feedback, foot
// anchoring. Kept, because the scene must be the same scene: Box2D's skin correction; ODE's
// demo_plane2d correction and early hinge stops; Bullet's planar factors, torques as impulses,
// split-impulse settings and early hinge limits; joint angles from unwrapped body angles
// (every engine's own hinge angle wraps at +-pi, inside the shoulders' 180-degree range).
// Where the loop builds the very scene the backend builds it ends where gaitlab does, bit for
// bit (tests/bench/scenarios_test.cc checks it per engine against its bound). Only box shapes
// are supported (the humanoid is boxes).
#pragma once

#include <chrono>
#include <ctime>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics/settings.h"
#include "physics/simulation.h"
#include "robots/description.h"

namespace gaitlab {

// CPU time of the calling thread, s: on a shared machine it leaves out the time other
// processes had the core, which wall time does not.
inline double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct BareLoopRun {
  double wall_s = 0.0;    // timed part: every control step after the first
  double cpu_s = 0.0;     // the same part's thread CPU time
  long timed_steps = 0;   // physics substeps in the timed part
  std::vector<Vec2> com;  // final centre of mass of every body, to compare with gaitlab's
};

// Runs control_step(0), untimed (the first contacts, the solver's warm start), then
// control_step(1 .. control_steps - 1) timed by wall clock and thread CPU time: the timing every
// bare loop shares. The caller fills in `com` from its engine.
template <class ControlStep>
BareLoopRun time_control_steps(int control_steps, int substeps, ControlStep&& control_step) {
  control_step(0);
  const auto start = std::chrono::steady_clock::now();
  const double cpu0 = thread_cpu_seconds();
  for (int i = 1; i < control_steps; ++i) control_step(i);
  BareLoopRun out;
  out.cpu_s = thread_cpu_seconds() - cpu0;
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.timed_steps = static_cast<long>(control_steps - 1) * substeps;
  return out;
}

// schedule holds control_steps * joints springs: those of control step i start at
// i * joints. World creation and the first control step are not timed.
using BareLoop = BareLoopRun (*)(const RobotDescription& robot, const WorldSettings& settings,
                                 std::span<const SpringCommand> schedule, int control_steps);

// Throws std::invalid_argument naming the body when the robot has a shape the bare loops do
// not build (anything but a box) or a fixed body, or naming the joint when it is prismatic (the
// bare loops build hinges only).
inline void check_bare_loop_supported(const RobotDescription& robot) {
  for (const BodyDesc& b : robot.bodies) {
    if (b.shape.kind != ShapeKind::kBox || b.fixed) {
      throw std::invalid_argument("the bare engine loops build moving boxes only; body '" + b.name +
                                  "' of robot '" + robot.name + "' is not one");
    }
  }
  for (const JointDesc& j : robot.joints) {
    if (j.prismatic()) {
      throw std::invalid_argument("the bare engine loops build revolute joints only; joint '" +
                                  j.name + "' of robot '" + robot.name + "' is prismatic");
    }
  }
}

}  // namespace gaitlab
