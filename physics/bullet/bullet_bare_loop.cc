// The throughput scene on bare Bullet 3.24 (float64), built as physics/bullet/bullet_backend.cc
// builds it with its default options: btDiscreteDynamicsWorld with the stock sequential-impulse
// solver (10 iterations, split impulse below 1 mm of penetration with turn ERP 0, erp 0.2,
// erp2 0.2, warm starting, SIMD), a thick static box ground with polyhedral features, each body at
// its centre of mass with a btBoxShape of slab_depth (2 mm margin, polyhedral features), an
// isotropic inertia, the planar factors, no deactivation, no implicit gyroscopic force; hinges rbA
// = child, rbB = parent with limits (softness 0.9, bias 1, relaxation 0, stop ERP 0.8) engaged one
// step early as the backend does; spring torques as angular impulses tau dt; one internal step of
// dt per call. The backend's solver subclass is copied in what it does to this scene: each
// contact's friction and restitution set to the robot body's (mixed) values where Bullet turns
// contacts into rows (BareSolver). Its other two changes do nothing here and are left out: the
// bounce without Bullet's speculative term acts only on a contact with restitution (the
// humanoid has none), and joint warm starting is off by default.
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numbers>

#include "physics/bare_loop.h"
#include "physics/bullet/bullet_backend.h"

namespace gaitlab {

namespace {
// The backend's hinge limit parameters: softness, bias 1, no relaxation, stop ERP 0.8.
constexpr double kSoftness = 0.9, kBias = 1.0, kRelaxation = 0.0;

// As the backend's PlanarSolver::convertContacts: the robot body (user index >= 0) carries the
// contact's mixed friction and restitution.
class BareSolver final : public btSequentialImpulseConstraintSolver {
 protected:
  void convertContacts(btPersistentManifold** manifolds, int count,
                       const btContactSolverInfo& info) override {
    for (int i = 0; i < count; ++i) {
      btPersistentManifold* m = manifolds[i];
      const btCollisionObject* robot =
          m->getBody0()->getUserIndex() >= 0 ? m->getBody0() : m->getBody1();
      for (int p = 0; p < m->getNumContacts(); ++p) {
        btManifoldPoint& point = m->getContactPoint(p);
        point.m_combinedFriction = robot->getFriction();
        point.m_combinedRestitution = robot->getRestitution();
      }
    }
    btSequentialImpulseConstraintSolver::convertContacts(manifolds, count, info);
  }
};

btVector3 v3(Vec2 v) {
  return btVector3(v.x, v.y, 0.0);
}
btTransform planar(Vec2 p, double angle) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(v3(p));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), angle));
  return t;
}
}  // namespace

BareLoopRun bullet_bare_loop(const RobotDescription& robot, const WorldSettings& settings,
                             std::span<const SpringCommand> schedule, int control_steps) {
  check_bare_loop_supported(robot);
  // Collision groups (not gaitlab's kGround, the parent index of a joint to the ground).
  constexpr int kGroundGroup = 1, kRobotGroup = 2;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  BareSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  world.setGravity(v3(settings.gravity));
  btContactSolverInfo& info = world.getSolverInfo();
  info.m_numIterations = 10;
  info.m_splitImpulse = 1;
  info.m_splitImpulsePenetrationThreshold = -0.001;
  info.m_splitImpulseTurnErp = 0.0;
  info.m_erp = 0.2;
  info.m_erp2 = 0.2;
  info.m_linearSlop = 0.0;
  info.m_restitutionVelocityThreshold = settings.restitution_threshold;
  info.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD;

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> bodies;
  std::vector<std::unique_ptr<btHingeConstraint>> hinges;

  auto* gbox = new btBoxShape(btVector3(1000.0, 1.0, std::max(settings.slab_depth, 1.0)));
  gbox->initializePolyhedralFeatures();
  shapes.emplace_back(gbox);
  btRigidBody::btRigidBodyConstructionInfo gci(0.0, nullptr, gbox);
  gci.m_startWorldTransform = planar({0.0, settings.ground_height - 1.0}, 0.0);
  auto ground = std::make_unique<btRigidBody>(gci);
  ground->setUserIndex(-1);
  ground->setFriction(1.0);
  ground->setRestitution(0.0);
  world.addRigidBody(ground.get(), kGroundGroup, kRobotGroup);

  const double half_depth = 0.5 * settings.slab_depth;
  for (const BodyDesc& d : robot.bodies) {
    const Vec2 h = d.shape.half_extents;
    auto* box = new btBoxShape(btVector3(h.x, h.y, half_depth));
    box->setMargin(std::min(0.002, 0.25 * std::min({h.x, h.y, half_depth})));
    box->initializePolyhedralFeatures();
    shapes.emplace_back(box);
    const double I = d.mass.inertia;
    btRigidBody::btRigidBodyConstructionInfo ci(d.mass.mass, nullptr, box, btVector3(I, I, I));
    ci.m_startWorldTransform = planar(to_world(d.mass.center, d.position, d.angle), d.angle);
    ci.m_friction = mix_friction(d.friction, settings.ground_friction);
    ci.m_restitution = mix_restitution(d.restitution, settings.ground_restitution);
    auto body = std::make_unique<btRigidBody>(ci);
    body->setUserIndex(static_cast<int>(bodies.size()));
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setFlags(body->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
    body->setLinearFactor(btVector3(1, 1, 0));
    body->setAngularFactor(btVector3(0, 0, 1));
    world.addRigidBody(body.get(), kRobotGroup, kGroundGroup);
    bodies.push_back(std::move(body));
  }

  struct Hinge {
    btHingeConstraint* hinge;
    btRigidBody* parent;  // nullptr: the ground
    btRigidBody* child;
    int parent_index;  // -1: the ground
    int child_index;
    double reference;
    double max_torque;
    bool limited;
    double lo, hi;
  };
  std::vector<Hinge> joints;
  for (const JointDesc& j : robot.joints) {
    btRigidBody& child = *bodies[static_cast<std::size_t>(j.child)];
    btTransform fc;
    fc.setIdentity();
    fc.setOrigin(v3(j.local_anchor_child - robot.bodies[j.child].mass.center));
    btRigidBody* parent = ground.get();
    btTransform fp;
    if (j.parent == kGround) {
      fp = ground->getCenterOfMassTransform().inverse() *
           planar(j.local_anchor_parent, j.reference_angle);
    } else {
      parent = bodies[static_cast<std::size_t>(j.parent)].get();
      fp = planar(j.local_anchor_parent - robot.bodies[j.parent].mass.center, j.reference_angle);
    }
    auto hinge = std::make_unique<btHingeConstraint>(child, *parent, fc, fp, false);
    if (j.limited) {
      hinge->setLimit(j.lower, j.upper, kSoftness, kBias, kRelaxation);
      hinge->setParam(BT_CONSTRAINT_STOP_ERP, 0.8);
    }
    world.addConstraint(hinge.get(), false);
    joints.push_back({hinge.get(), j.parent == kGround ? nullptr : parent, &child, j.parent,
                      j.child, j.reference_angle, j.max_torque, j.limited, j.lower, j.upper});
    hinges.push_back(std::move(hinge));
  }

  // Joint angles from the bodies' unwrapped angles, as the backend reads them: getHingeAngle()
  // wraps at +-pi, inside the shoulders' range (up to 180 degrees), and a spring fed a wrapped
  // angle throws the body about.
  std::vector<double> angle;
  for (const BodyDesc& d : robot.bodies) angle.push_back(d.angle);
  const auto update_angles = [&] {
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const btMatrix3x3& r = bodies[b]->getCenterOfMassTransform().getBasis();
      angle[b] += std::remainder(std::atan2(r[1][0], r[0][0]) - angle[b], 2.0 * std::numbers::pi);
    }
  };

  const std::size_t nj = joints.size();
  std::vector<char> early(nj, 0);
  std::vector<double> tau(nj, 0.0);
  const double dt = settings.physics_dt();
  const double c = settings.spring_damping;
  const auto control_step = [&](int i) {
    const SpringCommand* springs = schedule.data() + static_cast<std::size_t>(i) * nj;
    for (int sub = 0; sub < settings.substeps; ++sub) {
      for (std::size_t j = 0; j < nj; ++j) {
        // As the backend does: a limit the joint would pass within this step engages now.
        Hinge& h = joints[j];
        if (!h.limited) continue;
        const double rate = h.child->getAngularVelocity().z() -
                            (h.parent != nullptr ? h.parent->getAngularVelocity().z() : 0.0);
        const double a = h.hinge->getHingeAngle(), next = a + rate * dt;
        if (a < h.hi && next > h.hi && a >= h.lo) {
          h.hinge->setLimit(h.lo, a - 1e-9, kSoftness, kBias, kRelaxation);
          early[j] = 1;
        } else if (a > h.lo && next < h.lo && a <= h.hi) {
          h.hinge->setLimit(a + 1e-9, h.hi, kSoftness, kBias, kRelaxation);
          early[j] = 1;
        }
      }
      // Every spring from the state before this step, as the backend's caller (Simulation)
      // computes them, and only then applied: an impulse changes the angular velocities that
      // the next joint's damping reads.
      for (std::size_t j = 0; j < nj; ++j) {
        const Hinge& h = joints[j];
        const double parent_a = h.parent_index >= 0 ? angle[h.parent_index] : 0.0;
        const double a = angle[h.child_index] - parent_a - h.reference;
        const double parent_w = h.parent != nullptr ? h.parent->getAngularVelocity().z() : 0.0;
        const double w = h.child->getAngularVelocity().z() - parent_w;
        const double spring = springs[j].stiffness * (springs[j].rest - a) - c * w;
        tau[j] = std::clamp(spring, -h.max_torque, h.max_torque);
      }
      for (std::size_t j = 0; j < nj; ++j) {
        // As an angular impulse, as the backend gives it: Bullet's friction rows do not see
        // applyTorque's velocity change (bullet_backend.cc).
        const btVector3 impulse(0, 0, tau[j] * dt);
        joints[j].child->applyTorqueImpulse(impulse);
        if (joints[j].parent != nullptr) joints[j].parent->applyTorqueImpulse(-impulse);
      }
      world.stepSimulation(dt, 0, dt);
      update_angles();
      for (std::size_t j = 0; j < nj; ++j) {
        if (!early[j]) continue;
        joints[j].hinge->setLimit(joints[j].lo, joints[j].hi, kSoftness, kBias, kRelaxation);
        early[j] = 0;
      }
    }
  };

  BareLoopRun out = time_control_steps(control_steps, settings.substeps, control_step);
  for (const auto& b : bodies) {
    const btVector3 p = b->getCenterOfMassPosition();
    out.com.push_back({p.x(), p.y()});
  }

  for (auto& h : hinges) world.removeConstraint(h.get());
  for (auto& b : bodies) world.removeRigidBody(b.get());
  world.removeRigidBody(ground.get());
  return out;
}

}  // namespace gaitlab
