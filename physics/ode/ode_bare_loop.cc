// The throughput scene on bare ODE 0.16, built as physics/ode/ode_backend.cc builds it: each
// body at its centre of mass with dMassSetParameters (the 2D inertia about z, the slab's out of
// plane), finite rotation mode, a box geom extruded by slab_depth and offset to the body
// origin, a Plane2D joint, demo_plane2d's correction after every step; hinges about +z attached
// (child, parent) in the description's pose, with stops; robot-vs-plane contacts with the mixed
// friction, soft ERP/CFM and friction direction 1 in the plane; dWorldStep.
#include <ode/ode.h>
#include <ode/threading_impl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>

#include "physics/bare_loop.h"
#include "physics/ode/ode_backend.h"
#include "physics/ode/ode_options.h"

namespace gaitlab {

namespace {

struct Scene {
  dWorldID world = nullptr;
  dThreadingImplementationID threading = nullptr;
  dSpaceID space = nullptr;
  dGeomID ground = nullptr;
  dJointGroupID contacts = nullptr;
  std::vector<dBodyID> bodies;
  std::vector<dSurfaceParameters> surface;  // per body, against the ground
  std::array<dContact, 16> scratch{};
  ~Scene() {
    if (contacts != nullptr) dJointGroupDestroy(contacts);
    if (ground != nullptr) dGeomDestroy(ground);
    if (space != nullptr) dSpaceDestroy(space);
    if (world != nullptr) dWorldDestroy(world);
    if (threading != nullptr) dThreadingFreeImplementation(threading);
  }
};

void near_callback(void* data, dGeomID o1, dGeomID o2) {
  Scene& s = *static_cast<Scene*>(data);
  const dGeomID g = o1 == s.ground ? o2 : o1;
  const auto index = reinterpret_cast<std::intptr_t>(dGeomGetData(g));
  const int n = dCollide(g, s.ground, 16, &s.scratch[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    dContact& c = s.scratch[static_cast<std::size_t>(i)];
    c.surface = s.surface[static_cast<std::size_t>(index)];
    const double tx = c.geom.normal[1], ty = -c.geom.normal[0];
    const double len = std::hypot(tx, ty);
    if (len > 1e-9) {
      c.fdir1[0] = tx / len;
      c.fdir1[1] = ty / len;
      c.fdir1[2] = 0;
    } else {
      c.surface.mode &= ~dContactFDir1;
    }
    dJointAttach(dJointCreateContact(s.world, s.contacts, &c),
                 s.bodies[static_cast<std::size_t>(index)], nullptr);
  }
}

}  // namespace

BareLoopRun ode_bare_loop(const RobotDescription& robot, const WorldSettings& settings,
                          std::span<const SpringCommand> schedule, int control_steps) {
  check_bare_loop_supported(robot);
  static std::once_flag init;
  std::call_once(init, [] { dInitODE2(0); });
  thread_local const bool allocated = dAllocateODEDataForThread(dAllocateMaskAll) != 0;
  (void)allocated;

  Scene s;
  s.world = dWorldCreate();
  // Its own single-threaded threading object, as the backend gives each world.
  s.threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(s.world, dThreadingImplementationGetFunctions(s.threading),
                                       s.threading);
  s.space = dSimpleSpaceCreate(nullptr);
  s.contacts = dJointGroupCreate(0);
  s.ground = dCreatePlane(nullptr, 0, 1, 0, settings.ground_height);
  dWorldSetGravity(s.world, settings.gravity.x, settings.gravity.y, 0);
  const OdeOptions options = engine_options(ode_option_schema(), settings);
  dWorldSetContactSurfaceLayer(s.world, options.surface_layer);
  dWorldSetContactMaxCorrectingVel(s.world, options.max_correcting_velocity);
  dWorldSetAutoDisableFlag(s.world, 0);

  const double depth = settings.slab_depth;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const BodyDesc& d = robot.bodies[i];
    dSurfaceParameters sp{};
    sp.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM | dContactFDir1;
    const double mu = mix_friction(d.friction, settings.ground_friction);
    sp.mu = std::isinf(mu) ? dInfinity : mu;
    sp.soft_erp = options.contact_erp;
    sp.soft_cfm = options.contact_cfm;
    const double bounce = mix_restitution(d.restitution, settings.ground_restitution);
    if (bounce > 0.0) {
      sp.mode |= dContactBounce;
      sp.bounce = bounce;
      sp.bounce_vel = settings.restitution_threshold;
    }
    s.surface.push_back(sp);

    dBodyID b = dBodyCreate(s.world);
    const double m = d.mass.mass, izz = d.mass.inertia;
    const double out = 0.5 * izz + m * depth * depth / 12.0;
    dMass mass;
    dMassSetParameters(&mass, m, 0, 0, 0, out, out, izz, 0, 0, 0);
    dBodySetMass(b, &mass);
    dBodySetFiniteRotationMode(b, 1);
    const Vec2 com = to_world(d.mass.center, d.position, d.angle);
    dBodySetPosition(b, com.x, com.y, 0);
    const dQuaternion q = {std::cos(0.5 * d.angle), 0, 0, std::sin(0.5 * d.angle)};
    dBodySetQuaternion(b, q);
    dGeomID g = dCreateBox(s.space, 2 * d.shape.half_extents.x, 2 * d.shape.half_extents.y, depth);
    dGeomSetBody(g, b);
    dGeomSetData(g, reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
    dGeomSetOffsetPosition(g, -d.mass.center.x, -d.mass.center.y, 0);
    dJointAttach(dJointCreatePlane2D(s.world, nullptr), b, nullptr);
    s.bodies.push_back(b);
  }

  struct Hinge {
    dJointID joint;
    int parent;  // -1: the ground
    int child;
    double reference;
    double max_torque;
    bool limited;
    double lo, hi;
  };
  std::vector<Hinge> hinges;
  for (const JointDesc& j : robot.joints) {
    dJointID h = dJointCreateHinge(s.world, nullptr);
    dJointAttach(h, s.bodies[static_cast<std::size_t>(j.child)],
                 j.parent == kGround ? nullptr : s.bodies[static_cast<std::size_t>(j.parent)]);
    dJointSetHingeAnchor(h, j.anchor.x, j.anchor.y, 0);
    dJointSetHingeAxis(h, 0, 0, 1);
    if (j.limited) {
      dJointSetHingeParam(h, dParamLoStop, j.lower);
      dJointSetHingeParam(h, dParamHiStop, j.upper);
    }
    hinges.push_back(
        {h, j.parent, j.child, j.reference_angle, j.max_torque, j.limited, j.lower, j.upper});
  }

  // Joint angles from the bodies' unwrapped angles, as the backend reads them:
  // dJointGetHingeAngle() wraps at +-pi, inside the shoulders' range (up to 180 degrees), and a
  // spring fed a wrapped angle throws the body about (measured: the humanoid flew 105 m in 20 s).
  std::vector<double> angle;
  for (const BodyDesc& d : robot.bodies) angle.push_back(d.angle);
  const std::size_t nj = hinges.size();
  std::vector<char> early(nj, 0);
  const double dt = settings.physics_dt();
  const double c = settings.spring_damping;
  const auto control_step = [&](int i) {
    const SpringCommand* springs = schedule.data() + static_cast<std::size_t>(i) * nj;
    for (int sub = 0; sub < settings.substeps; ++sub) {
      dJointGroupEmpty(s.contacts);
      dSpaceCollide2(reinterpret_cast<dGeomID>(s.space), s.ground, &s, &near_callback);
      for (std::size_t j = 0; j < nj; ++j) {
        const Hinge& h = hinges[j];
        const double a = angle[h.child] - (h.parent >= 0 ? angle[h.parent] : 0.0) - h.reference;
        const double w = dBodyGetAngularVel(s.bodies[h.child])[2] -
                         (h.parent >= 0 ? dBodyGetAngularVel(s.bodies[h.parent])[2] : 0.0);
        const double spring = springs[j].stiffness * (springs[j].rest - a) - c * w;
        dJointAddHingeTorque(h.joint, std::clamp(spring, -h.max_torque, h.max_torque));
        if (!h.limited) continue;
        // As the backend does: a stop the joint would pass within this step engages now.
        const double ode_angle = dJointGetHingeAngle(h.joint);
        const double next = ode_angle + dJointGetHingeAngleRate(h.joint) * dt;
        if (ode_angle < h.hi && next > h.hi && ode_angle >= h.lo) {
          dJointSetHingeParam(h.joint, dParamHiStop, ode_angle);
          early[j] = 1;
        } else if (ode_angle > h.lo && next < h.lo && ode_angle <= h.hi) {
          dJointSetHingeParam(h.joint, dParamLoStop, ode_angle);
          early[j] = 1;
        }
      }
      dWorldStep(s.world, dt);
      for (std::size_t j = 0; j < nj; ++j) {
        if (!early[j]) continue;
        dJointSetHingeParam(hinges[j].joint, dParamLoStop, hinges[j].lo);
        dJointSetHingeParam(hinges[j].joint, dParamHiStop, hinges[j].hi);
        early[j] = 0;
      }
      for (std::size_t k = 0; k < s.bodies.size(); ++k) {
        // demo_plane2d: keep only the rotation and the spin about z.
        const dBodyID b = s.bodies[k];
        const dReal* q = dBodyGetQuaternion(b);
        const double len = std::hypot(q[0], q[3]);
        const dQuaternion flat = {q[0] / len, 0, 0, q[3] / len};
        dBodySetQuaternion(b, flat);
        angle[k] +=
            std::remainder(2.0 * std::atan2(flat[3], flat[0]) - angle[k], 2.0 * std::numbers::pi);
        const dReal* w = dBodyGetAngularVel(b);
        dBodySetAngularVel(b, 0, 0, w[2]);
      }
    }
  };

  BareLoopRun out = time_control_steps(control_steps, settings.substeps, control_step);
  for (dBodyID b : s.bodies) {
    const dReal* p = dBodyGetPosition(b);
    out.com.push_back({p[0], p[1]});
  }
  return out;
}

}  // namespace gaitlab
