// The Bullet 3.24 backend: a planar robot in btDiscreteDynamicsWorld.
//
// Precision: the float64 build (bullet-float64.pc, whose Cflags define BT_USE_DOUBLE_PRECISION;
// BT_USE_DOUBLE_PRECISION must be defined identically here and in the library, which the
// pkg-config target guarantees). Why double: every other backend and the State are double, and
// the study compares engines at residuals of 1e-6 and below (out-of-plane z and tilt, joint
// separation, energy drift in passive scenes, bit-exact determinism). In float a body 1 m from
// the origin is resolved to 6e-8 m, a 1/480 s step adds g dt^2 = 4e-5 m, and the hinge rows'
// error terms (differences of nearly equal positions) lose most of their digits; that would
// measure float round-off, not Bullet. Float would be faster (docs/engines.md's 31k steps/s is the
// float build); the cost of double is measured in tests/physics/bullet_test.cc.
//
// Planarity: every body has linear factor (1,1,0) and angular factor (0,0,1); Bullet multiplies
// every force, torque and impulse by them, so z, vz, tilt and the x/y angular velocity stay
// exactly 0 (measured, bullet_test.cc). The rigid body's frame is the body's centre of mass with
// the description's mass and inertia about z; the shape is offset from it (shifted hull points,
// or a compound child for a shape whose centre is not the centre of mass). Read-out converts
// back to the body origin as the description defines it.
//
// Shapes: box -> btBoxShape and polygon -> btConvexHullShape, both extruded to slab_depth along
// z; circle -> btSphereShape and capsule -> btCapsuleShapeX. The ground is flat along z and the
// bodies never tilt, so the lowest point of a sphere or an x-capsule lies in the plane z = 0 and
// its ground contact is exactly the 2D circle's or stadium's (one analytic contact point, like
// Box2D), whereas an extruded cylinder (btCylinderShapeZ) would touch along its rim with
// margin-rounded edges and a contact point wandering along z. Slab depth is irrelevant for them.
//
// Margins: Bullet's default 4 cm margin is taken inside a btBoxShape (its outer size stays
// right but its corners are rounded by the margin: on an 8 cm foot that is half the foot) and
// added outside a btConvexHullShape. We use 2 mm (BulletOptions::margin): large enough for GJK
// to stay robust at these sizes, small enough that feet keep their corners (Box2D's skin is
// 1 cm). Hull vertices are inset by the margin so that the hull plus its margin has the
// polygon's outline again, up to corners rounded by 2 mm.
//
// Terrain: a btBvhTriangleMeshShape through the terrain's samples replaces the ground box
// (terrain_shape); the rest treats it as "the ground" unchanged.
// Contacts: every body with the ground (collision groups: the ground's and the bodies'), and
// bodies with each other as BodyCollisions (physics/engine_rules.h) says: only when the robot
// has a pair that collides (a robot's parts never do, and then its world is what it always
// was) do the bodies' masks take in the bodies' group, with an overlap filter on the
// broadphase's pair cache (BodyPairFilter) that keeps a pair of bodies only if they collide;
// a fixed body is a static btRigidBody that moving bodies meet like any other. Friction and
// restitution between two bodies are mixed from both (PlanarSolver); their contacts are read
// into State::body_contacts. The ground is a thick static box: the
// box-box detector and the polyhedral clipping of convex hulls give a full contact manifold in
// one step. Against a btStaticPlaneShape Bullet's convex-plane algorithm adds only ONE point per
// step (the support vertex; perturbation is off by default), so a flat foot stands on a single
// corner until it rocks onto another; see bullet_test.cc for what that does to the feet.
// Friction and restitution of each contact are set to mix_friction / mix_restitution (Bullet
// would multiply the two bodies' values and clamp the product at 10) in the solver, just before
// Bullet converts the contacts into constraint rows. Infinite friction becomes kLargeFriction.
// Restitution applies only above WorldSettings::restitution_threshold of approach speed (1 m/s
// by default, Box2D's; set as btContactSolverInfo::m_restitutionVelocityThreshold, whose own
// default is 0.2 m/s). A bounce off a contact found at a positive distance is not slowed by
// Bullet's speculative term (PlanarSolver::bounce_without_speculation): the conformance ball
// (e = 0.5, 1 m) rebounded 0.074 m with it, 0.253 m without (analytic 0.25 m).
//
// Joint torques (the cause of the foot skating that the bare-engine measurements left open
// (docs/engines.md)): they are given to Bullet as angular impulses tau dt before each step, not
// with btRigidBody::applyTorque. Bullet 3.24 turns an applied torque into a velocity change
// (btSolverBody::m_externalTorqueImpulse) that its contact and joint rows include in their relative
// velocity but its friction rows do not (setupFrictionConstraint reads the solver body's
// m_angularVelocity alone; forces, in m_externalForceImpulse, are included). An ankle spring turns
// the foot about its centre of mass, 3.5 cm above the sole, which moves the sole sideways by omega
// x r; friction, blind to that velocity, lets it happen, every substep: the humanoid's feet
// travelled 1.1 m and it fell within 2 s (any solver, 10-400 iterations). With impulses: 1.4e-5 m
// in 10 s, standing. Second, smaller cause: Bullet's split-impulse pass (penetration recovery by a
// position-only pseudo-velocity) solves the contact rows without friction or joints, so the turn it
// applies slides the contact points too (4.5e-3 m of foot travel with every penetration split and
// Bullet's turn ERP 0.1); see BulletOptions::split_impulse_threshold and
// split_impulse_turn_erp for the figures behind the defaults (-1 mm, turn ERP 0).
//
// Joints: btHingeConstraint about z with rbA = the child and rbB = the parent (or the ground
// body), frames chosen so that its hinge angle is gaitlab's joint angle (docs/design.md) (child
// angle - parent angle - reference angle): with rbA = parent Bullet's angle has the opposite sign,
// as the bare program measured (docs/engines.md). Limits are hinge limits with relaxation 0 (no
// bounce at the stop). The joint angle and rate that read_joints reports are computed from the
// bodies' (unwrapped) angles, so they do not wrap at +-pi.
//
// Prismatic joints: a btGeneric6DofSpring2Constraint with x free within the limits and the rest
// locked (build_slider); position and rate from the bodies (prismatic_state), the force as an
// impulse at the child's anchor, as the torques are.
//
// Foot anchors (add_anchor): a btGeneric6DofSpring2Constraint from the ground body to the foot
// with its frame at the anchor point (in the foot: the point relative to the centre of mass),
// x locked and everything else free: one solver row, with the joint ERP's position correction.
// A finite max_force clamps that row's impulse to max_force dt; a row at its bound lets its
// ground frame follow the foot (no pull-back). See AnchorConstraint. Made and removed only
// between steps; each body's constraint is kept for the episode and re-used, and the World
// takes the ones in force out of the Bullet world before its bodies are freed.
//
// Determinism: a fresh world (collision configuration, dispatcher, broadphase, solver) per
// reset, SOLVER_RANDMIZE_ORDER off, no sleeping, one thread per world.
#include "physics/bullet/bullet_backend.h"

#include <BulletDynamics/ConstraintSolver/btNNCGConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <utility>
#include <vector>

#include "physics/bullet/bullet_options.h"
#include "physics/engine_messages.h"
#include "physics/engine_rules.h"
#include "physics/error.h"

#ifndef BT_USE_DOUBLE_PRECISION
#error "gaitlab's Bullet backend is built against the float64 Bullet (bullet-float64.pc)"
#endif

namespace gaitlab {

namespace {

// Stands in for infinite friction: the friction limit is mu times the normal impulse, so any
// value far above the largest ratio of tangential to normal force in the scene is "infinite".
constexpr double kLargeFriction = 1.0e4;

// Collision groups: the robot's bodies collide with the ground, and with each other only
// where BodyPairFilter lets them.
constexpr int kGroundGroup = 1 << 0;
constexpr int kRobotGroup = 1 << 1;

// Keeps a broadphase pair when Bullet's group and mask test does and, for two bodies of the
// description, when BodyCollisions says they collide.
class BodyPairFilter final : public btOverlapFilterCallback {
 public:
  explicit BodyPairFilter(const BodyCollisions& collisions) : collisions_(collisions) {}

  bool needBroadphaseCollision(btBroadphaseProxy* p0, btBroadphaseProxy* p1) const override {
    if ((p0->m_collisionFilterGroup & p1->m_collisionFilterMask) == 0 ||
        (p1->m_collisionFilterGroup & p0->m_collisionFilterMask) == 0) {
      return false;
    }
    const int a = static_cast<const btCollisionObject*>(p0->m_clientObject)->getUserIndex();
    const int b = static_cast<const btCollisionObject*>(p1->m_clientObject)->getUserIndex();
    return a < 0 || b < 0 || collisions_.collide(a, b);
  }

 private:
  const BodyCollisions& collisions_;
};

// Half thickness of the ground box and its half length along x (m).
constexpr double kGroundHalfThickness = 1.0;

btVector3 bt(Vec2 v) {
  return btVector3(v.x, v.y, 0.0);
}

btTransform planar_transform(Vec2 position, double angle) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(bt(position));
  t.setRotation(btQuaternion(btVector3(0.0, 0.0, 1.0), angle));
  return t;
}

// The angle about z of a rotation (exact when the rotation is about z only).
double planar_angle(const btMatrix3x3& r) {
  return std::atan2(r[1][0], r[0][0]);
}

// Hinge limit parameters (btHingeConstraint::setLimit): softness (Bullet's default), bias 1
// instead of 0.3 and no relaxation (no bounce at the stop); see engage_stops_early.
constexpr double kLimitSoftness = 0.9;
constexpr double kLimitBias = 1.0;
constexpr double kLimitRelaxation = 0.0;
// How far inside the current angle a stop engaged early is put, so that Bullet's limit test
// (strictly past the limit) sees it as reached; it sets a target speed of 1e-9 x 0.8 / dt.
constexpr double kEarlyStopInset = 1.0e-9;

// The hinge rows one btHingeConstraint can have: 3 linear, 2 angular, 1 limit (or motor).
constexpr int kHingeRows = 6;

// Bullet's sequential-impulse solver with three changes, all made where Bullet turns contacts
// and joints into solver rows:
// - each contact's friction and restitution become the mixed values (with the ground: stored on
//   the body's btCollisionObject; between two bodies: mixed from the two descriptions); Bullet
//   would use the product of the two bodies', clamped at 10;
// - a contact that bounces gets its full restitution velocity (bounce_without_speculation);
// - optionally (BulletOptions::joint_warmstarting_factor, off by default), joint rows are
//   warm-started from the impulses of the previous step, as contact rows already are; Bullet
//   starts every joint row at zero impulse. Tried against the foot skating (before its cause
//   was found): it carries the weight (the stored ankle impulse is the shin's weight times dt)
//   but did not stop the skating, so it stays off and Bullet's own behaviour is what is
//   measured.
template <class Base>
class PlanarSolver final : public Base {
 public:
  template <class... Args>
  explicit PlanarSolver(const BodyCollisions& collisions, int hinges, double joint_warmstart,
                        Args&&... args)
      : Base(std::forward<Args>(args)...),
        collisions_(collisions),
        joint_warmstart_(joint_warmstart),
        impulses_(static_cast<std::size_t>(hinges) * kHingeRows, 0.0) {}

 protected:
  void convertContacts(btPersistentManifold** manifolds, int count,
                       const btContactSolverInfo& info) override {
    for (int i = 0; i < count; ++i) {
      btPersistentManifold* m = manifolds[i];
      const int a = m->getBody0()->getUserIndex(), b = m->getBody1()->getUserIndex();
      double friction = 0.0, restitution = 0.0;
      if (a >= 0 && b >= 0) {  // two bodies
        const ContactMix& mix = collisions_.mix(a, b);
        friction = std::isinf(mix.friction) ? kLargeFriction : mix.friction;
        restitution = mix.restitution;
      } else {  // a body and the ground: mixed when the body was made
        const btCollisionObject* robot = a >= 0 ? m->getBody0() : m->getBody1();
        friction = robot->getFriction();
        restitution = robot->getRestitution();
      }
      for (int p = 0; p < m->getNumContacts(); ++p) {
        btManifoldPoint& point = m->getContactPoint(p);
        point.m_combinedFriction = friction;
        point.m_combinedRestitution = restitution;
      }
    }
    const int first = this->m_tmpSolverContactConstraintPool.size();
    Base::convertContacts(manifolds, count, info);
    for (int r = first; r < this->m_tmpSolverContactConstraintPool.size(); ++r) {
      bounce_without_speculation(this->m_tmpSolverContactConstraintPool[r], info);
    }
  }

  // Bullet makes contacts as soon as the bodies are within the contact threshold, and for a
  // contact at a positive distance d it sets the row's target velocity to (restitution
  // velocity) - d / dt, so that a body reaches the surface at the end of the step. With a
  // bounce that is wrong twice: a ball d above the ground at the start of the step rebounds
  // d / dt slower than e v (measured: 1.18 m/s instead of 2.21 m/s from a 1 m drop, e = 0.5, d =
  // 2.1 mm at 1/480 s; rebound 0.074 m instead of 0.25 m), and one further than v dt away is
  // slowed before it arrives, and then bounces off the lower speed. Here, for a contact whose
  // restitution applies (Bullet's own test: approach faster than the threshold): if the body
  // reaches the surface within this step (d <= v dt) the -d/dt is taken out, so it rebounds at
  // e v from where it is (at most v dt above the surface: one step's travel); otherwise the
  // restitution is taken out, so the row only stops the body from passing the surface, as a
  // contact without restitution would. Tuned on tests/physics/conformance_test.cc::
  // RestitutionAndItsThreshold (1.1% short); held out: RestitutionHeldOut (4.1%).
  void bounce_without_speculation(btSolverConstraint& row, const btContactSolverInfo& info) {
    auto* cp = static_cast<btManifoldPoint*>(row.m_originalContactPoint);
    if (cp == nullptr || cp->m_combinedRestitution <= 0.0) return;
    const double penetration = cp->getDistance() + info.m_linearSlop;
    if (penetration <= 0.0) return;
    const btSolverBody& a = this->m_tmpSolverBodyPool[row.m_solverBodyIdA];
    const btSolverBody& b = this->m_tmpSolverBodyPool[row.m_solverBodyIdB];
    // The approach speed as setupContactConstraint computes it for the restitution (from the
    // bodies' velocities at the start of the step) ...
    auto point_velocity = [](const btRigidBody* body, const btVector3& point) {
      if (body == nullptr) return btVector3(0, 0, 0);
      return body->getVelocityInLocalPoint(point - body->getWorldTransform().getOrigin());
    };
    const btVector3& n = cp->m_normalWorldOnB;
    const double rel_vel = n.dot(point_velocity(a.m_originalBody, cp->getPositionWorldOnA()) -
                                 point_velocity(b.m_originalBody, cp->getPositionWorldOnB()));
    if (std::abs(rel_vel) < info.m_restitutionVelocityThreshold) return;
    const double restitution = cp->m_combinedRestitution * -rel_vel;
    if (restitution <= 0.0) return;
    // ... and as the row sees it (with this step's gravity).
    const double approach =
        -(row.m_contactNormal1.dot(a.m_linearVelocity + a.m_externalForceImpulse) +
          row.m_relpos1CrossNormal.dot(a.m_angularVelocity + a.m_externalTorqueImpulse) +
          row.m_contactNormal2.dot(b.m_linearVelocity + b.m_externalForceImpulse) +
          row.m_relpos2CrossNormal.dot(b.m_angularVelocity + b.m_externalTorqueImpulse));
    if (penetration <= approach * info.m_timeStep) {
      row.m_rhs += penetration / info.m_timeStep * row.m_jacDiagABInv;
    } else {
      row.m_rhs -= restitution * row.m_jacDiagABInv;
    }
  }

  void convertJoints(btTypedConstraint** constraints, int count,
                     const btContactSolverInfo& info) override {
    Base::convertJoints(constraints, count, info);
    if (joint_warmstart_ <= 0.0) return;
    for_each_row([&](btSolverConstraint& row, double& stored) {
      const double impulse =
          std::clamp(stored * joint_warmstart_, double(row.m_lowerLimit), double(row.m_upperLimit));
      row.m_appliedImpulse = impulse;
      btSolverBody& a = this->m_tmpSolverBodyPool[row.m_solverBodyIdA];
      btSolverBody& b = this->m_tmpSolverBodyPool[row.m_solverBodyIdB];
      a.internalApplyImpulse(row.m_contactNormal1 * a.internalGetInvMass(), row.m_angularComponentA,
                             impulse);
      b.internalApplyImpulse(row.m_contactNormal2 * b.internalGetInvMass(), row.m_angularComponentB,
                             impulse);
    });
  }

  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int count,
                                         const btContactSolverInfo& info) override {
    if (joint_warmstart_ > 0.0) {
      std::fill(impulses_.begin(), impulses_.end(), 0.0);
      for_each_row([](btSolverConstraint& row, double& stored) { stored = row.m_appliedImpulse; });
    }
    return Base::solveGroupCacheFriendlyFinish(bodies, count, info);
  }

 private:
  // Calls f(row, stored impulse) for every joint row; a hinge's rows are contiguous and in a
  // fixed order, so (hinge id, row within the hinge) names a row from one step to the next.
  template <class F>
  void for_each_row(F f) {
    const btTypedConstraint* current = nullptr;
    int within = 0;
    for (int r = 0; r < this->m_tmpSolverNonContactConstraintPool.size(); ++r) {
      btSolverConstraint& row = this->m_tmpSolverNonContactConstraintPool[r];
      const auto* c = static_cast<const btTypedConstraint*>(row.m_originalContactPoint);
      within = c == current ? within + 1 : 0;
      current = c;
      const int id = c->getUserConstraintId();
      if (id < 0 || within >= kHingeRows) continue;
      f(row, impulses_[static_cast<std::size_t>(id) * kHingeRows + within]);
    }
  }

  const BodyCollisions& collisions_;
  double joint_warmstart_;
  std::vector<double> impulses_;  // per hinge and row: the impulse of the last step
};

// A foot anchor (physics/foot_anchoring.h, docs/design.md): a btGeneric6DofSpring2Constraint
// between the ground (rbA) and the foot (rbB), its frame at the anchor point p with the world's
// axes, that locks x and leaves y, z and the three rotations free. x is the only row: y and
// rotation about z are free by the contract, and z and tilt are already held by the planar linear
// and angular factors, so locking them as well would only add redundant rows for the solver to
// fight over. The locked x row (Bullet's "limit 3": lower == upper) carries Baumgarte position
// correction (the joint ERP, info->erp, times the pin's x error per step), so the pin does not
// creep.
//
// With a finite AnchoringSettings::max_force the row's impulse bounds are clamped to
// +-max_force dt in getInfo2: the anchor holds up to max_force and a foot pushed harder slides,
// resisted by exactly max_force (the row sits at its bound). After a step in which the row
// reached its bound, BulletBackend::slide_anchors moves the ground frame to where the pin is,
// so the position correction does not pull the foot back over the distance it slid (the Box2D
// slider and the ODE anchor behave the same way). Why not the 6DoF2's own motor on x (enableMotor,
// targetVelocity 0, maxMotorForce): its row has no position term at zero target velocity (it
// is velocity-only, so the pin creeps by the solver's residual), and the unit of maxMotorForce
// differs between Bullet versions (an impulse per step in some, divided by fps into a force in
// others). The servo (setServo, servo target 0) would correct the position but also pull a
// foot that slid back to where it was anchored.
class AnchorConstraint final : public btGeneric6DofSpring2Constraint {
 public:
  AnchorConstraint(btRigidBody& ground, btRigidBody& foot, const btTransform& in_ground,
                   const btTransform& in_foot, double max_force, bool lock_out_of_plane)
      : btGeneric6DofSpring2Constraint(ground, foot, in_ground, in_foot), max_force_(max_force) {
    // lower > upper: free; lower == upper: locked.
    const double out = lock_out_of_plane ? 0.0 : 1.0;
    setLinearLowerLimit(btVector3(0.0, 1.0, out));
    setLinearUpperLimit(btVector3(0.0, -1.0, -out));
    setAngularLowerLimit(btVector3(out, out, 1.0));
    setAngularUpperLimit(btVector3(-out, -out, -1.0));
    setUserConstraintId(-1);  // not a hinge (PlanarSolver's joint warm starting skips it)
    // Bullet fills it after each step with the force the rows applied (the x row's is its only
    // x component); getAppliedImpulse() would give only the last row's impulse.
    setJointFeedback(&feedback_);
  }
  AnchorConstraint(const AnchorConstraint&) = delete;
  AnchorConstraint& operator=(const AnchorConstraint&) = delete;

  bool limited() const { return std::isfinite(max_force_); }
  double max_force() const { return max_force_; }

  // Bullet's solver calls this once per step. The rows come angular first (one per locked
  // rotation, none by default), then linear in x, y, z order: the x row follows the angular ones.
  void getInfo2(btConstraintInfo2* info) override {
    btGeneric6DofSpring2Constraint::getInfo2(info);
    if (!limited()) return;
    int row = 0;
    for (const btRotationalLimitMotor2& a : m_angularLimits) row += a.m_currentLimit != 0 ? 1 : 0;
    const int x = row * info->rowskip;
    const double cap = max_force_ / info->fps;
    info->m_lowerLimit[x] = std::max<double>(info->m_lowerLimit[x], -cap);
    info->m_upperLimit[x] = std::min<double>(info->m_upperLimit[x], cap);
  }

  // N, the x force the rows put on the foot (body B) in the last step.
  double force() const { return feedback_.m_appliedForceBodyB.x(); }
  // Whether a limited anchor's x row was at its bound in the last step.
  bool at_bound() const { return anchor_gave_way(force(), max_force_); }

  // Puts the ground frame (its x) where the foot's pinned point is now.
  void follow_pin() {
    const btVector3 pin =
        getRigidBodyB().getCenterOfMassTransform() * getFrameOffsetB().getOrigin();
    getFrameOffsetA().setOrigin(getRigidBodyA().getCenterOfMassTransform().inverse() * pin);
    calculateTransforms();
  }

 private:
  double max_force_;
  btJointFeedback feedback_;
};

// Bullet's warnings (btIDebugDraw::reportErrorWarning: "Overflow in AABB, object removed from
// simulation", once per process) reach the episode's engine messages instead of nobody: Bullet
// reports them only to a world's debug drawer, and this one draws nothing. (The bodies here are
// DISABLE_DEACTIVATION, which Bullet does not take out of the simulation after all: such a body
// flies on, and the blow-up bounds of Simulation::step end the episode.)
class WarningDrawer final : public btIDebugDraw {
 public:
  void reportErrorWarning(const char* text) override { report_engine_message("Bullet", text); }
  void drawLine(const btVector3&, const btVector3&, const btVector3&) override {}
  void drawContactPoint(const btVector3&, const btVector3&, btScalar, int,
                        const btVector3&) override {}
  void draw3dText(const btVector3&, const char*) override {}
  void setDebugMode(int) override {}
  int getDebugMode() const override { return DBG_NoDebug; }
};

// One episode's engine objects. Members are declared in construction order; the destructor
// takes the bodies and constraints out of the world before anything is freed.
struct World {
  std::unique_ptr<BodyCollisions> collisions;  // which bodies collide, and
  std::unique_ptr<BodyPairFilter> filter;      // the pair cache's filter that applies it
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btBroadphaseInterface> broadphase;
  std::unique_ptr<btDantzigSolver> mlcp;  // used by the btMLCPSolver, outlives it
  std::unique_ptr<btConstraintSolver> solver;
  std::unique_ptr<btDiscreteDynamicsWorld> world;
  WarningDrawer warnings;
  std::unique_ptr<btTriangleMesh> terrain_mesh;  // the terrain's triangles, outlive its shape
  std::vector<std::unique_ptr<btCollisionShape>> shapes;  // children before compounds
  std::unique_ptr<btRigidBody> ground;
  std::vector<std::unique_ptr<btRigidBody>> bodies;        // one per description body
  std::vector<std::unique_ptr<btHingeConstraint>> hinges;  // per joint; null for a prismatic
  // Per joint; null for a revolute one.
  std::vector<std::unique_ptr<btGeneric6DofSpring2Constraint>> sliders;
  // Per body: its anchor, made on its first add_anchor and kept (added to and removed from the
  // world) for the rest of the episode, so that anchoring again does not allocate.
  std::vector<std::unique_ptr<AnchorConstraint>> anchors;
  std::vector<char> anchored;  // per body: its anchor is in the world

  World() = default;
  World(const World&) = delete;
  World& operator=(const World&) = delete;
  ~World() {
    if (world) {
      for (std::size_t b = 0; b < anchors.size(); ++b) {
        if (anchored[b]) world->removeConstraint(anchors[b].get());
      }
      for (auto& h : hinges) {
        if (h) world->removeConstraint(h.get());
      }
      for (auto& c : sliders) {
        if (c) world->removeConstraint(c.get());
      }
      for (auto& b : bodies) world->removeRigidBody(b.get());
      if (ground) world->removeRigidBody(ground.get());
    }
    world.reset();
    anchors.clear();
    hinges.clear();
    sliders.clear();
    bodies.clear();
    ground.reset();
    while (!shapes.empty()) shapes.pop_back();  // compounds (added last) first
  }
};

// A terrain (WorldSettings::terrain) as a btBvhTriangleMeshShape: each segment of the profile
// is a quad (two triangles) across the slab, z in +-max(slab_depth, 1) m, normal up, so a body
// at z = 0 meets exactly the profile's segments; the flat ground continues on both sides in 1 m
// quads to at least kGroundHalfLength (physics/engine_rules.h). The mesh's collision margin is 0:
// the surface is the profile itself (the bodies' own margins lie inside their shapes).
btCollisionShape* terrain_shape(World& world, const WorldSettings& settings) {
  const Terrain& t = settings.terrain;
  const double base = settings.ground_height;
  const double d = std::max(settings.slab_depth, 1.0);
  std::vector<btVector3> line;  // (x, y) along the profile, flat margins included
  const double margin = std::max(kGroundHalfLength + t.x0(), kGroundHalfLength - t.x_end());
  for (double x = t.x0() - margin; x < t.x0(); x += 1.0) line.emplace_back(x, base, 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    line.emplace_back(t.x_at(i), base + t.heights()[i], 0.0);
  }
  for (double x = t.x_end() + 1.0; x <= t.x_end() + margin; x += 1.0) {
    line.emplace_back(x, base, 0.0);
  }
  world.terrain_mesh = std::make_unique<btTriangleMesh>(true, false);
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const btVector3 a0(line[i].x(), line[i].y(), -d), a1(line[i].x(), line[i].y(), d);
    const btVector3 b0(line[i + 1].x(), line[i + 1].y(), -d);
    const btVector3 b1(line[i + 1].x(), line[i + 1].y(), d);
    // Counter-clockwise seen from above (+y): normals up.
    world.terrain_mesh->addTriangle(a0, a1, b1);
    world.terrain_mesh->addTriangle(a0, b1, b0);
  }
  auto* mesh = new btBvhTriangleMeshShape(world.terrain_mesh.get(), true);
  mesh->setMargin(0.0);
  return mesh;
}

class BulletBackend final : public PhysicsBackend {
 public:
  explicit BulletBackend(const BulletOptions& options) : base_options_(options) {}

 private:
  std::string_view DoName() const override { return "bullet"; }
  Capabilities DoCapabilities() const override {
    Capabilities c;
    c.three_dimensional = true;
    c.foot_anchoring = true;
    c.terrain = true;
    return c;
  }

  void DoReset(const RobotDescription& robot, const WorldSettings& settings,
               std::span<const BodyState> initial) override;
  void DoReadJoints(std::span<JointState> out) const override;
  void DoStep(std::span<const double> torques, double dt) override;
  void DoReadState(State& out) const override;
  void DoSetExternalForce(int body, Vec2 force) override {
    external_force_[static_cast<std::size_t>(body)] = bt(force);
  }
  void DoAddAnchor(int body, Vec2 ground_point) override;
  void DoRemoveAnchor(int body) override;
  double DoAnchorForce(int body) const override;

  btCollisionShape* make_shape(const BodyDesc& body, const WorldSettings& settings);
  void build_slider(const RobotDescription& robot, std::size_t joint);
  PlanarFrame com_frame(int body) const;
  void apply_slider_force(std::size_t joint, double force, double dt);
  void update_angles();
  void engage_stops_early(double dt);
  void slide_anchors();

  BulletOptions base_options_;     // the constructor's; each episode's bullet.KEY settings on top
  BulletOptions options_;          // of the current episode
  double anchor_max_force_ = 0.0;  // AnchoringSettings::max_force of the episode
  const RobotDescription* robot_ = nullptr;
  std::unique_ptr<World> w_;
  std::vector<btVector3> com_offset_;  // per body: centre of mass in the body frame
  std::vector<btVector3> external_force_;
  std::vector<double> angle_;                    // per body: unwrapped world angle
  std::vector<int> joint_child_, joint_parent_;  // body indices (parent may be kGround)
  std::vector<double> joint_reference_;
  std::vector<double> joint_lower_, joint_upper_;  // limits (Bullet hinge angles), if limited
  std::vector<char> joint_limited_;
  std::vector<char> stop_early_;  // the limit is moved to the current angle for this step
  // Per joint: a prismatic joint's description (null for a revolute one); its anchors from the
  // two bodies' centres of mass (the ground's: the world anchor) are in slider_anchors_.
  std::vector<const JointDesc*> joint_desc_;
  std::vector<std::pair<Vec2, Vec2>> slider_anchors_;  // per joint: (parent's, child's)
  double last_dt_ = 0.0;
};

std::unique_ptr<PhysicsBackend> make(const BulletOptions& options) {
  return std::make_unique<BulletBackend>(options);
}

btCollisionShape* BulletBackend::make_shape(const BodyDesc& body, const WorldSettings& settings) {
  const Shape& s = body.shape;
  const double half_depth = 0.5 * settings.slab_depth;
  const Vec2 c = body.mass.center;
  auto keep = [&](btCollisionShape* shape) {
    w_->shapes.emplace_back(shape);
    return shape;
  };
  if (s.kind == ShapeKind::kPolygon) {
    // The hull is given about the centre of mass directly (no compound needed).
    auto* hull = new btConvexHullShape();
    keep(hull);
    // Inset by the margin, so that the hull plus its margin has the polygon's outline; a
    // polygon too thin for that gets a smaller margin.
    const std::optional<InsetPolygon> inset =
        largest_valid_inset(s.vertices, options_.margin, 1e-5, 0.0);
    if (!inset) {
      throw SimulationError("backend bullet: body '" + body.name + "': degenerate polygon");
    }
    const double margin = inset->inset;
    for (const Vec2& p : inset->vertices) {
      hull->addPoint(btVector3(p.x - c.x, p.y - c.y, -(half_depth - margin)), false);
      hull->addPoint(btVector3(p.x - c.x, p.y - c.y, half_depth - margin), false);
    }
    hull->recalcLocalAabb();
    hull->setMargin(margin);
    hull->initializePolyhedralFeatures();  // polyhedral clipping against the ground box
    return hull;
  }
  btCollisionShape* shape = nullptr;
  switch (s.kind) {
    case ShapeKind::kBox: {
      auto* box = new btBoxShape(btVector3(s.half_extents.x, s.half_extents.y, half_depth));
      // The margin lives inside the half extents; keep it below a quarter of the thinnest one.
      box->setMargin(std::min(options_.margin,
                              0.25 * std::min({s.half_extents.x, s.half_extents.y, half_depth})));
      box->initializePolyhedralFeatures();
      shape = box;
      break;
    }
    case ShapeKind::kCircle:
      shape = new btSphereShape(s.radius);  // its margin is its radius
      break;
    case ShapeKind::kCapsule:
      shape = new btCapsuleShapeX(s.radius, 2.0 * s.half_length);
      break;
    case ShapeKind::kPolygon:
      break;
  }
  keep(shape);
  if (c.x == 0.0 && c.y == 0.0) return shape;
  auto* compound = new btCompoundShape(false, 1);
  btTransform child;
  child.setIdentity();
  child.setOrigin(btVector3(-c.x, -c.y, 0.0));
  compound->addChildShape(child, shape);
  return keep(compound);
}

void BulletBackend::DoReset(const RobotDescription& robot, const WorldSettings& settings,
                            std::span<const BodyState> initial) {
  w_.reset();  // a fresh world per episode: Bullet reproduces exactly only from one
  robot_ = &robot;
  options_ = base_options_;
  bullet_option_schema().apply(options_, settings.engine.of("bullet"), "bullet");
  auto w = std::make_unique<World>();
  w_ = std::move(w);
  World& world = *w_;

  world.config = std::make_unique<btDefaultCollisionConfiguration>();
  if (options_.plane_multipoint_iterations > 0) {
    world.config->setPlaneConvexMultipointIterations(options_.plane_multipoint_iterations,
                                                     options_.plane_multipoint_iterations);
  }
  world.dispatcher = std::make_unique<btCollisionDispatcher>(world.config.get());
  world.broadphase = std::make_unique<btDbvtBroadphase>();
  world.collisions = std::make_unique<BodyCollisions>(robot);
  const bool bodies_collide = !world.collisions->pairs().empty();
  if (bodies_collide) {
    world.filter = std::make_unique<BodyPairFilter>(*world.collisions);
    world.broadphase->getOverlappingPairCache()->setOverlapFilterCallback(world.filter.get());
  }
  const int hinges = static_cast<int>(robot.joints.size());
  const double warm = options_.joint_warmstarting_factor;
  switch (options_.solver) {
    case BulletSolver::kSequentialImpulse:
      world.solver = std::make_unique<PlanarSolver<btSequentialImpulseConstraintSolver>>(
          *world.collisions, hinges, warm);
      break;
    case BulletSolver::kNNCG:
      world.solver =
          std::make_unique<PlanarSolver<btNNCGConstraintSolver>>(*world.collisions, hinges, warm);
      break;
    case BulletSolver::kDantzig:
      world.mlcp = std::make_unique<btDantzigSolver>();
      world.solver = std::make_unique<PlanarSolver<btMLCPSolver>>(*world.collisions, hinges, 0.0,
                                                                  world.mlcp.get());
      break;
  }
  world.world = std::make_unique<btDiscreteDynamicsWorld>(
      world.dispatcher.get(), world.broadphase.get(), world.solver.get(), world.config.get());
  btDiscreteDynamicsWorld& dw = *world.world;
  dw.setDebugDrawer(&world.warnings);
  dw.setGravity(bt(settings.gravity));

  btContactSolverInfo& info = dw.getSolverInfo();
  info.m_numIterations = options_.solver_iterations;
  info.m_splitImpulse = options_.split_impulse ? 1 : 0;
  info.m_splitImpulsePenetrationThreshold = options_.split_impulse_threshold;
  info.m_splitImpulseTurnErp = options_.split_impulse_turn_erp;
  info.m_erp = options_.joint_erp;     // joints, and contacts resolved without the split
  info.m_erp2 = options_.contact_erp;  // contacts resolved by the split impulse
  info.m_linearSlop = options_.linear_slop;
  info.m_restitutionVelocityThreshold = settings.restitution_threshold;
  info.m_solverMode = SOLVER_SIMD;
  if (options_.warmstarting) info.m_solverMode |= SOLVER_USE_WARMSTARTING;
  info.m_warmstartingFactor = options_.warmstarting_factor;
  if (options_.interleave_contact_and_friction) {
    info.m_solverMode |= SOLVER_INTERLEAVE_CONTACT_AND_FRICTION_CONSTRAINTS;
  }
  if (options_.two_friction_directions) info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS;
  if (options_.friction_direction_caching) {
    info.m_solverMode |= SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
  }

  // The ground.
  {
    btCollisionShape* shape = nullptr;
    btTransform t;
    t.setIdentity();
    if (!settings.terrain.flat()) {
      shape = terrain_shape(world, settings);
    } else if (options_.box_ground) {
      auto* box = new btBoxShape(
          btVector3(kGroundHalfLength, kGroundHalfThickness, std::max(settings.slab_depth, 1.0)));
      box->initializePolyhedralFeatures();
      shape = box;
      t.setOrigin(btVector3(0.0, settings.ground_height - kGroundHalfThickness, 0.0));
    } else {
      shape = new btStaticPlaneShape(btVector3(0.0, 1.0, 0.0), settings.ground_height);
    }
    world.shapes.emplace_back(shape);
    btRigidBody::btRigidBodyConstructionInfo ci(0.0, nullptr, shape, btVector3(0, 0, 0));
    ci.m_startWorldTransform = t;
    world.ground = std::make_unique<btRigidBody>(ci);
    world.ground->setUserIndex(-1);
    // The robot body's collision object carries the contact's mixed values; see PlanarSolver.
    world.ground->setFriction(1.0);
    world.ground->setRestitution(0.0);
    dw.addRigidBody(world.ground.get(), kGroundGroup, kRobotGroup);
  }

  const std::size_t n = robot.bodies.size();
  com_offset_.assign(n, btVector3(0, 0, 0));
  external_force_.assign(n, btVector3(0, 0, 0));
  angle_.assign(n, 0.0);
  world.bodies.reserve(n);
  for (std::size_t b = 0; b < n; ++b) {
    const BodyDesc& desc = robot.bodies[b];
    BodyState pose;
    if (initial.empty()) {
      pose.x = desc.position.x;
      pose.y = desc.position.y;
      pose.angle = desc.angle;
    } else {
      pose = initial[b];
    }
    btCollisionShape* shape = make_shape(desc, settings);
    const double mass = desc.fixed ? 0.0 : desc.mass.mass;
    // x and y entries equal to z: sane and positive (the angular factor blocks them anyway),
    // and an isotropic tensor has no gyroscopic term at all.
    const double inertia = desc.fixed ? 0.0 : desc.mass.inertia;
    btRigidBody::btRigidBodyConstructionInfo ci(mass, nullptr, shape,
                                                btVector3(inertia, inertia, inertia));
    const Vec2 com = to_world(desc.mass.center, {pose.x, pose.y}, pose.angle);
    ci.m_startWorldTransform = planar_transform(com, pose.angle);
    const ContactMix ground = ground_contact(desc, settings);
    ci.m_friction = std::isinf(ground.friction) ? kLargeFriction : ground.friction;
    ci.m_restitution = ground.restitution;
    ci.m_linearDamping = 0.0;
    ci.m_angularDamping = 0.0;
    auto body = std::make_unique<btRigidBody>(ci);
    body->setUserIndex(static_cast<int>(b));
    body->setActivationState(DISABLE_DEACTIVATION);
    body->setFlags(body->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
    if (options_.planar_factors) {
      body->setLinearFactor(btVector3(1.0, 1.0, 0.0));
      body->setAngularFactor(btVector3(0.0, 0.0, 1.0));
    }
    if (!desc.fixed) {
      // Velocity of the centre of mass from that of the origin: v + omega x r.
      const Vec2 r = rotate(desc.mass.center, pose.angle);
      body->setLinearVelocity(
          btVector3(pose.vx - pose.omega * r.y, pose.vy + pose.omega * r.x, 0.0));
      body->setAngularVelocity(btVector3(0.0, 0.0, pose.omega));
    }
    dw.addRigidBody(body.get(), kRobotGroup,
                    bodies_collide ? kGroundGroup | kRobotGroup : kGroundGroup);
    com_offset_[b] = bt(desc.mass.center);
    angle_[b] = pose.angle;
    world.bodies.push_back(std::move(body));
  }

  const std::size_t nj = robot.joints.size();
  joint_child_.assign(nj, 0);
  joint_parent_.assign(nj, kGround);
  joint_reference_.assign(nj, 0.0);
  joint_lower_.assign(nj, 0.0);
  joint_upper_.assign(nj, 0.0);
  joint_limited_.assign(nj, 0);
  stop_early_.assign(nj, 0);
  world.hinges.reserve(nj);
  world.sliders.reserve(nj);
  joint_desc_.assign(nj, nullptr);
  slider_anchors_.assign(nj, {});
  for (std::size_t j = 0; j < nj; ++j) {
    const JointDesc& desc = robot.joints[j];
    joint_child_[j] = desc.child;
    joint_parent_[j] = desc.parent;
    if (desc.prismatic()) {
      build_slider(robot, j);
      world.hinges.emplace_back();
      continue;
    }
    world.sliders.emplace_back();
    btRigidBody& child = *world.bodies[static_cast<std::size_t>(desc.child)];
    const Vec2 child_com = robot.bodies[static_cast<std::size_t>(desc.child)].mass.center;
    btTransform frame_child;
    frame_child.setIdentity();
    frame_child.setOrigin(bt(desc.local_anchor_child - child_com));
    btRigidBody* parent = world.ground.get();
    btTransform frame_parent;
    if (desc.parent == kGround) {
      // The ground body's frame is not the world's: express the world anchor in it.
      frame_parent = world.ground->getCenterOfMassTransform().inverse() *
                     planar_transform(desc.local_anchor_parent, desc.reference_angle);
    } else {
      parent = world.bodies[static_cast<std::size_t>(desc.parent)].get();
      const Vec2 parent_com = robot.bodies[static_cast<std::size_t>(desc.parent)].mass.center;
      frame_parent = planar_transform(desc.local_anchor_parent - parent_com, desc.reference_angle);
    }
    // rbA = child, rbB = parent: Bullet's hinge angle is then child - parent - reference.
    auto hinge =
        std::make_unique<btHingeConstraint>(child, *parent, frame_child, frame_parent, false);
    hinge->setUserConstraintId(static_cast<int>(j));
    if (options_.joint_iterations > 0) {
      hinge->setOverrideNumSolverIterations(options_.joint_iterations);
    }
    if (desc.limited) {
      // Bias 1 and a stop ERP of 0.8: the limit row only starts once the joint is past its
      // limit, and Bullet's defaults (bias 0.3 x ERP 0.2) leave a pendulum driven by 10x its
      // strength 0.07 rad beyond it. Tuned on tests/physics/conformance_test.cc::
      // JointLimitsHold; held out: JointLimitsHoldHeldOut (6.3e-3 rad).
      hinge->setLimit(desc.lower, desc.upper, kLimitSoftness, kLimitBias, kLimitRelaxation);
      hinge->setParam(BT_CONSTRAINT_STOP_ERP, 0.8);
      joint_lower_[j] = desc.lower;
      joint_upper_[j] = desc.upper;
      joint_limited_[j] = 1;
    }
    dw.addConstraint(hinge.get(), false);
    world.hinges.push_back(std::move(hinge));
    joint_reference_[j] = desc.reference_angle;
  }
  world.anchors.resize(n);
  world.anchored.assign(n, 0);
  anchor_max_force_ = settings.anchoring.max_force;
  last_dt_ = settings.physics_dt();
}

// A prismatic joint: a btGeneric6DofSpring2Constraint from the parent (rbA, or the ground body)
// to the child (rbB), both frames at the anchor with their x along the joint's axis (the
// parent's at its axis angle phi, the child's at phi - reference, so that they coincide in the
// initial pose); x free within the limits (lower > upper: free), y, z and the three rotations
// locked. Its position and rate are read from the bodies (prismatic_state), its force given at
// the child's anchor (apply_slider_force). Not a btSliderConstraint: it measures its position
// between the frames' projections and leaves the rotation about the axis to a second limit.
void BulletBackend::build_slider(const RobotDescription& robot, std::size_t j) {
  World& world = *w_;
  const JointDesc& desc = robot.joints[j];
  const double phi = std::atan2(desc.axis.y, desc.axis.x);
  const Vec2 child_com = robot.bodies[static_cast<std::size_t>(desc.child)].mass.center;
  btRigidBody& child = *world.bodies[static_cast<std::size_t>(desc.child)];
  const btTransform frame_child =
      planar_transform(desc.local_anchor_child - child_com, phi - desc.reference_angle);
  btRigidBody* parent = world.ground.get();
  btTransform frame_parent;
  Vec2 parent_anchor = desc.local_anchor_parent;
  if (desc.parent == kGround) {
    frame_parent = world.ground->getCenterOfMassTransform().inverse() *
                   planar_transform(desc.local_anchor_parent, phi);
  } else {
    parent = world.bodies[static_cast<std::size_t>(desc.parent)].get();
    parent_anchor =
        desc.local_anchor_parent - robot.bodies[static_cast<std::size_t>(desc.parent)].mass.center;
    frame_parent = planar_transform(parent_anchor, phi);
  }
  auto c =
      std::make_unique<btGeneric6DofSpring2Constraint>(*parent, child, frame_parent, frame_child);
  c->setUserConstraintId(-1);  // not a hinge: PlanarSolver's joint warm starting skips it
  const double lo = desc.limited ? desc.lower : 1.0, hi = desc.limited ? desc.upper : -1.0;
  c->setLinearLowerLimit(btVector3(lo, 0.0, 0.0));
  c->setLinearUpperLimit(btVector3(hi, 0.0, 0.0));
  c->setAngularLowerLimit(btVector3(0.0, 0.0, 0.0));
  c->setAngularUpperLimit(btVector3(0.0, 0.0, 0.0));
  // The stop as firm as the hinges' (stop ERP 0.8): Bullet's 0.2 lets a limit sink.
  c->setParam(BT_CONSTRAINT_STOP_ERP, 0.8, 0);
  if (options_.joint_iterations > 0) c->setOverrideNumSolverIterations(options_.joint_iterations);
  world.world->addConstraint(c.get(), false);  // collisions: BodyPairFilter, as for hinges
  world.sliders.push_back(std::move(c));
  joint_desc_[j] = &desc;
  slider_anchors_[j] = {parent_anchor, desc.local_anchor_child - child_com};
}

// A body as a PlanarFrame at its centre of mass (the ground, kGround: zeros).
PlanarFrame BulletBackend::com_frame(int body) const {
  PlanarFrame f;
  if (body == kGround) return f;
  const auto b = static_cast<std::size_t>(body);
  const btRigidBody& r = *w_->bodies[b];
  const btVector3& p = r.getCenterOfMassPosition();
  f.position = {p.x(), p.y()};
  f.angle = angle_[b];
  f.velocity = {r.getLinearVelocity().x(), r.getLinearVelocity().y()};
  f.omega = r.getAngularVelocity().z();
  return f;
}

// A prismatic joint's force along the axis as the parent holds it now, at the child's anchor
// on the child and at the same point on the parent (no net torque on the pair); as an impulse
// f dt before the step, as the torques are (torques_as_impulses).
void BulletBackend::apply_slider_force(std::size_t j, double force, double dt) {
  const JointDesc& desc = *joint_desc_[j];
  const PlanarFrame parent = com_frame(joint_parent_[j]);
  const PlanarFrame child = com_frame(joint_child_[j]);
  const Vec2 axis = prismatic_world_axis(desc, parent);
  const Vec2 arm_child = rotate(slider_anchors_[j].second, child.angle);
  const Vec2 at = child.position + arm_child;
  const bool impulses = options_.torques_as_impulses;
  const btVector3 f = bt(force * axis);
  auto apply = [&](btRigidBody& body, const btVector3& push, Vec2 arm) {
    if (body.isStaticObject()) return;
    if (impulses) {
      body.applyImpulse(push * dt, bt(arm));
    } else {
      body.applyForce(push, bt(arm));
    }
  };
  apply(*w_->bodies[static_cast<std::size_t>(joint_child_[j])], f, arm_child);
  if (joint_parent_[j] != kGround) {
    apply(*w_->bodies[static_cast<std::size_t>(joint_parent_[j])], -f, at - parent.position);
  }
}

// The anchor's frame: at p with the world's axes, expressed in the ground body's frame (which is
// not the world's: the ground box's centre is below the surface) and in the foot's (its centre
// of mass), so the foot's point that is at p now is pinned, with zero error to start with.
void BulletBackend::DoAddAnchor(int body, Vec2 ground_point) {
  World& world = *w_;
  const auto b = static_cast<std::size_t>(body);
  btRigidBody& foot = *world.bodies[b];
  btTransform at_p;
  at_p.setIdentity();
  at_p.setOrigin(bt(ground_point));
  const btTransform in_ground = world.ground->getCenterOfMassTransform().inverse() * at_p;
  const btTransform in_foot = foot.getCenterOfMassTransform().inverse() * at_p;
  std::unique_ptr<AnchorConstraint>& anchor = world.anchors[b];
  if (anchor == nullptr) {
    anchor =
        std::make_unique<AnchorConstraint>(*world.ground, foot, in_ground, in_foot,
                                           anchor_max_force_, options_.anchor_locks_out_of_plane);
  } else {
    anchor->setFrames(in_ground, in_foot);
  }
  // false: the foot keeps colliding with the ground it is anchored to.
  world.world->addConstraint(anchor.get(), false);
  world.anchored[b] = 1;
}

void BulletBackend::DoRemoveAnchor(int body) {
  World& world = *w_;
  const auto b = static_cast<std::size_t>(body);
  world.world->removeConstraint(world.anchors[b].get());
  world.anchored[b] = 0;
}

double BulletBackend::DoAnchorForce(int body) const {
  return w_->anchors[static_cast<std::size_t>(body)]->force();
}

// A force-limited anchor whose row reached its bound in the step just taken gave way: its
// ground frame moves to where the pin is now, so that it resists the sliding foot with
// max_force and does not pull it back (see AnchorConstraint).
void BulletBackend::slide_anchors() {
  if (!std::isfinite(anchor_max_force_)) return;
  World& world = *w_;
  for (std::size_t b = 0; b < world.anchored.size(); ++b) {
    if (world.anchored[b] && world.anchors[b]->at_bound()) world.anchors[b]->follow_pin();
  }
}

void BulletBackend::update_angles() {
  for (std::size_t b = 0; b < angle_.size(); ++b) {
    const double a = planar_angle(w_->bodies[b]->getCenterOfMassTransform().getBasis());
    angle_[b] = unwrap_angle(angle_[b], a);
  }
}

void BulletBackend::DoStep(std::span<const double> torques, double dt) {
  World& world = *w_;
  // The spring torques as angular impulses tau dt, not as applyTorque: Bullet's friction rows
  // ignore an external torque's effect on the velocity (see BulletOptions::torques_as_impulses;
  // with applyTorque the humanoid's feet skate 1.1 m and it falls, with impulses a foot moves
  // 1.4e-5 m in 10 s). The result is the same semi-implicit Euler step that Bullet makes of a
  // force (velocity first, then the constraint solve, then the positions), now seen by all rows.
  // applyTorqueImpulse multiplies by the angular factor, as applyTorque does.
  engage_stops_early(dt);
  const bool impulses = options_.torques_as_impulses;
  auto apply = [&](btRigidBody& body, const btVector3& tau) {
    if (impulses) {
      body.applyTorqueImpulse(tau * dt);
    } else {
      body.applyTorque(tau);
    }
  };
  for (std::size_t j = 0; j < torques.size(); ++j) {
    if (joint_desc_[j] != nullptr) {
      if (torques[j] != 0.0) apply_slider_force(j, torques[j], dt);
      continue;
    }
    const btVector3 tau(0.0, 0.0, torques[j]);
    btRigidBody& child = *world.bodies[static_cast<std::size_t>(joint_child_[j])];
    if (!child.isStaticObject()) apply(child, tau);
    if (joint_parent_[j] != kGround) {
      btRigidBody& parent = *world.bodies[static_cast<std::size_t>(joint_parent_[j])];
      if (!parent.isStaticObject()) apply(parent, -tau);
    }
  }
  for (std::size_t b = 0; b < external_force_.size(); ++b) {
    if (!external_force_[b].isZero()) world.bodies[b]->applyCentralForce(external_force_[b]);
  }
  // maxSubSteps = 0: exactly one internal step of dt, no interpolation; forces are cleared
  // after it, so the forces above act for this step only. (External forces, unlike torques,
  // are seen by Bullet's friction rows: m_externalForceImpulse is in every row's velocity.)
  const int steps = world.world->stepSimulation(dt, 0, dt);
  if (steps != 1) throw SimulationError("backend bullet: stepSimulation did not take one step");
  last_dt_ = dt;
  update_angles();
  slide_anchors();
  for (std::size_t j = 0; j < stop_early_.size(); ++j) {
    if (!stop_early_[j]) continue;
    world.hinges[j]->setLimit(joint_lower_[j], joint_upper_[j], kLimitSoftness, kLimitBias,
                              kLimitRelaxation);
    stop_early_[j] = 0;
  }
}

// Bullet's hinge limit engages only once the joint is past it (btAngularLimit::test), so a
// joint that reaches its limit fast overshoots by up to rate dt in that step (0.026 rad
// measured on the conformance pendulum under 300 N m at 1/480 s, bound 0.02). As in the ODE
// backend: when the joint would pass a limit within this step (at its rate before this step's
// torque), the limit is moved to the current angle for this step only: it engages now and
// ends the motion towards it, short of the limit by less than rate dt; the next steps close
// the rest (the torque then overshoots by at most torque dt^2 / I, which the limit removes).
// Tuned on tests/physics/conformance_test.cc::JointLimitsHold; held out: JointLimitsHoldHeldOut
// (torque dt^2 / I = 4.8e-3 rad: 6.3e-3 rad past). Where torque dt^2 / I is large (0.39 rad per
// step, 400 N m on a 0.6 kg link at 1/240 s) the limit is passed by 0.53 rad.
void BulletBackend::engage_stops_early(double dt) {
  for (std::size_t j = 0; j < joint_limited_.size(); ++j) {
    if (!joint_limited_[j]) continue;
    btHingeConstraint& hinge = *w_->hinges[j];
    const auto c = static_cast<std::size_t>(joint_child_[j]);
    double rate = w_->bodies[c]->getAngularVelocity().z();
    if (joint_parent_[j] != kGround) {
      rate -= w_->bodies[static_cast<std::size_t>(joint_parent_[j])]->getAngularVelocity().z();
    }
    const double angle = hinge.getHingeAngle();
    const double lo = joint_lower_[j], hi = joint_upper_[j];
    switch (stop_reached_within_step(angle, rate, dt, lo, hi)) {
      case StopToEngage::kUpper:
        hinge.setLimit(lo, angle - kEarlyStopInset, kLimitSoftness, kLimitBias, kLimitRelaxation);
        stop_early_[j] = 1;
        break;
      case StopToEngage::kLower:
        hinge.setLimit(angle + kEarlyStopInset, hi, kLimitSoftness, kLimitBias, kLimitRelaxation);
        stop_early_[j] = 1;
        break;
      case StopToEngage::kNone:
        break;
    }
  }
}

void BulletBackend::DoReadJoints(std::span<JointState> out) const {
  const World& world = *w_;
  for (std::size_t j = 0; j < out.size(); ++j) {
    if (joint_desc_[j] != nullptr) {
      out[j] =
          prismatic_state(*joint_desc_[j], com_frame(joint_parent_[j]), slider_anchors_[j].first,
                          com_frame(joint_child_[j]), slider_anchors_[j].second);
      continue;
    }
    const auto c = static_cast<std::size_t>(joint_child_[j]);
    double parent_angle = 0.0, parent_omega = 0.0;
    if (joint_parent_[j] != kGround) {
      const auto p = static_cast<std::size_t>(joint_parent_[j]);
      parent_angle = angle_[p];
      parent_omega = world.bodies[p]->getAngularVelocity().z();
    }
    out[j].angle = angle_[c] - parent_angle - joint_reference_[j];
    out[j].rate = world.bodies[c]->getAngularVelocity().z() - parent_omega;
  }
}

void BulletBackend::DoReadState(State& out) const {
  const World& world = *w_;
  const std::size_t n = world.bodies.size();
  out.bodies.resize(n);
  for (std::size_t b = 0; b < n; ++b) {
    const btRigidBody& body = *world.bodies[b];
    const btTransform& t = body.getCenterOfMassTransform();
    const btVector3 origin = t * (-com_offset_[b]);
    const btVector3 r = origin - t.getOrigin();
    const btVector3 v = body.getLinearVelocity() + body.getAngularVelocity().cross(r);
    const btMatrix3x3& basis = t.getBasis();
    BodyState& s = out.bodies[b];
    s.x = origin.x();
    s.y = origin.y();
    s.z = origin.z();
    s.angle = angle_[b];
    s.vx = v.x();
    s.vy = v.y();
    s.omega = body.getAngularVelocity().z();
    // The angle between the body's z axis (basis column 2) and the world's.
    s.tilt = std::atan2(std::hypot(basis[0][2], basis[1][2]), basis[2][2]);
  }
  out.joints.resize(world.hinges.size());
  DoReadJoints(out.joints);

  out.contacts.clear();
  out.body_contacts.clear();
  out.anchors.clear();
  const int manifolds = world.dispatcher->getNumManifolds();
  for (int i = 0; i < manifolds; ++i) {
    const btPersistentManifold* m = world.dispatcher->getManifoldByIndexInternal(i);
    const int a = m->getBody0()->getUserIndex(), b = m->getBody1()->getUserIndex();
    for (int p = 0; p < m->getNumContacts(); ++p) {
      const btManifoldPoint& point = m->getContactPoint(p);
      if (point.getDistance() > 0.0 && point.getAppliedImpulse() <= 0.0) continue;
      const double force = std::max(0.0, point.getAppliedImpulse()) / last_dt_;
      if (a >= 0 && b >= 0) {  // between two bodies: the point midway between their surfaces
        const btVector3 at = 0.5 * (point.getPositionWorldOnA() + point.getPositionWorldOnB());
        out.body_contacts.push_back({std::min(a, b), std::max(a, b), {at.x(), at.y()}, force});
        continue;
      }
      const btVector3& on_robot =
          a >= 0 ? point.getPositionWorldOnA() : point.getPositionWorldOnB();
      out.contacts.push_back({a >= 0 ? a : b, {on_robot.x(), on_robot.y()}, force});
    }
  }
}

}  // namespace

std::unique_ptr<PhysicsBackend> make_bullet_backend() {
  return make(BulletOptions{});
}

std::unique_ptr<PhysicsBackend> make_bullet_backend(const BulletOptions& options) {
  return make(options);
}

}  // namespace gaitlab
