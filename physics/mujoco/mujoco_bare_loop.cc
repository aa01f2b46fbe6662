// The throughput scene on bare MuJoCo (physics/bare_loop.h): the backend's very model (the same
// MJCF from mujoco_model.h, compiled the same way, started from the same pose), stepped by
// mj_step with the spring torques in qfrc_applied, evaluated at every step from qpos and qvel
// (a hinge's qpos is the joint angle itself). What the backend adds per step and this loop
// leaves out: the input checks, reading MuJoCo's warnings, the State read-out (done here once,
// after the timing, as gaitlab does it, so that the final centres of mass compare bit for bit).
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "physics/geometry.h"
#include "physics/mujoco/mujoco_backend.h"
#include "physics/mujoco/mujoco_model.h"
#include "physics/mujoco/mujoco_options.h"

namespace gaitlab {

BareLoopRun mujoco_bare_loop(const RobotDescription& robot, const WorldSettings& settings,
                             std::span<const SpringCommand> schedule, int control_steps) {
  check_bare_loop_supported(robot);
  const MujocoOptions options = engine_options(mujoco_option_schema(), settings);
  const ModelPtr model = compile_mujoco_model(mujoco_xml(robot, settings, options), settings);
  const MujocoLayout layout = mujoco_layout(robot, *model);
  mjModel* m = model.get();
  const DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  set_mujoco_pose(robot, layout, *m, *d, {});
  mj_forward(m, d);

  const std::size_t nj = robot.joints.size();
  const double dt = settings.physics_dt();
  const double c = settings.spring_damping;
  m->opt.timestep = dt;
  const auto control_step = [&](int i) {
    const SpringCommand* springs = schedule.data() + static_cast<std::size_t>(i) * nj;
    for (int sub = 0; sub < settings.substeps; ++sub) {
      for (std::size_t j = 0; j < nj; ++j) {
        const double a = d->qpos[layout.joint_qpos[j]];
        const double w = d->qvel[layout.joint_dof[j]];
        const double spring = springs[j].stiffness * (springs[j].rest - a) - c * w;
        const double limit = robot.joints[j].max_torque;
        d->qfrc_applied[layout.joint_dof[j]] = std::clamp(spring, -limit, limit);
      }
      engage_stops_early(layout, *m, *d, dt);
      mj_step(m, d);
      restore_stops(layout, *m);
    }
  };

  BareLoopRun out = time_control_steps(control_steps, settings.substeps, control_step);
  // The centres of mass as gaitlab reads them (the final qpos along the tree), so that the two
  // can be compared bit for bit.
  const std::size_t n = robot.bodies.size();
  std::vector<double> angle(n), omega(n);
  std::vector<Vec2> position(n), velocity(n);
  planar_state(layout, *d, angle, omega, position, velocity);
  for (std::size_t b = 0; b < n; ++b) {
    BodyState pose;
    pose.x = position[b].x;
    pose.y = position[b].y;
    pose.angle = angle[b];
    out.com.push_back(center_of_mass(robot.bodies[b], pose));
  }
  return out;
}

}  // namespace gaitlab
