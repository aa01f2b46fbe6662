// The throughput scene on bare Box2D 2.4.1, built as physics/box2d/box2d_backend.cc builds it:
// a static ground box whose skin-outlined top face is at ground_height, boxes shrunk by their
// skin (b2_polygonRadius) so the outline is the described box, explicit mass data, revolute
// joints bodyA = parent, bodyB = child, robot fixtures in collision group -1, sleeping off.
// Friction and restitution are Box2D's own mixing (sqrt and max), which is what the backend
// sets per contact, so no contact listener is needed.
#include <box2d/box2d.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "physics/bare_loop.h"
#include "physics/box2d/box2d_backend.h"
#include "physics/box2d/box2d_options.h"

namespace gaitlab {

namespace {
b2Vec2 v2(Vec2 v) {
  return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y));
}
}  // namespace

BareLoopRun box2d_bare_loop(const RobotDescription& robot, const WorldSettings& settings,
                            std::span<const SpringCommand> schedule, int control_steps) {
  check_bare_loop_supported(robot);
  const Box2dOptions options = engine_options(box2d_option_schema(), settings);
  auto world = std::make_unique<b2World>(v2(settings.gravity));
  world->SetAllowSleeping(false);
  world->SetContinuousPhysics(options.continuous);  // as the backend (box2d_backend.cc)

  b2BodyDef gd;
  gd.type = b2_staticBody;
  b2Body* ground = world->CreateBody(&gd);
  b2PolygonShape gbox;
  const float top = static_cast<float>(settings.ground_height) - b2_polygonRadius;
  gbox.SetAsBox(1000.0f, 10.0f, b2Vec2(0.0f, top - 10.0f), 0.0f);
  b2FixtureDef gfd;
  gfd.shape = &gbox;
  gfd.friction = static_cast<float>(settings.ground_friction);
  gfd.restitution = static_cast<float>(settings.ground_restitution);
  gfd.restitutionThreshold = static_cast<float>(settings.restitution_threshold);
  ground->CreateFixture(&gfd);

  std::vector<b2Body*> bodies;
  for (const BodyDesc& d : robot.bodies) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = v2(d.position);
    bd.angle = static_cast<float>(d.angle);
    b2Body* body = world->CreateBody(&bd);
    const double hx = d.shape.half_extents.x, hy = d.shape.half_extents.y;
    const double r = std::min(static_cast<double>(b2_polygonRadius), 0.5 * std::min(hx, hy));
    b2PolygonShape box;
    box.SetAsBox(static_cast<float>(hx - r), static_cast<float>(hy - r));
    box.m_radius = static_cast<float>(r);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.density = 0.0f;
    fd.friction = static_cast<float>(d.friction);
    fd.restitution = static_cast<float>(d.restitution);
    fd.restitutionThreshold = static_cast<float>(settings.restitution_threshold);
    fd.filter.groupIndex = -1;
    body->CreateFixture(&fd);
    b2MassData md;
    md.mass = static_cast<float>(d.mass.mass);
    md.center = v2(d.mass.center);
    const double c2 = d.mass.center.x * d.mass.center.x + d.mass.center.y * d.mass.center.y;
    md.I = static_cast<float>(d.mass.inertia + d.mass.mass * c2);
    body->SetMassData(&md);
    bodies.push_back(body);
  }

  struct Hinge {
    b2RevoluteJoint* joint;
    b2Body* parent;  // nullptr: the ground
    b2Body* child;
    double max_torque;
  };
  std::vector<Hinge> hinges;
  for (const JointDesc& j : robot.joints) {
    b2RevoluteJointDef def;
    def.bodyA = j.parent == kGround ? ground : bodies[j.parent];
    def.bodyB = bodies[j.child];
    def.localAnchorA = v2(j.local_anchor_parent);
    def.localAnchorB = v2(j.local_anchor_child);
    def.referenceAngle = static_cast<float>(j.reference_angle);
    def.enableLimit = j.limited;
    def.lowerAngle = static_cast<float>(j.lower);
    def.upperAngle = static_cast<float>(j.upper);
    hinges.push_back({static_cast<b2RevoluteJoint*>(world->CreateJoint(&def)),
                      j.parent == kGround ? nullptr : bodies[j.parent], bodies[j.child],
                      j.max_torque});
  }

  const std::size_t nj = hinges.size();
  const float dt = static_cast<float>(settings.physics_dt());
  const double c = settings.spring_damping;
  const auto control_step = [&](int i) {
    const SpringCommand* springs = schedule.data() + static_cast<std::size_t>(i) * nj;
    for (int s = 0; s < settings.substeps; ++s) {
      for (std::size_t j = 0; j < nj; ++j) {
        const Hinge& h = hinges[j];
        const double a = h.joint->GetJointAngle(), w = h.joint->GetJointSpeed();
        const double spring = springs[j].stiffness * (springs[j].rest - a) - c * w;
        const float tau = static_cast<float>(std::clamp(spring, -h.max_torque, h.max_torque));
        if (tau == 0.0f) continue;
        h.child->ApplyTorque(tau, true);
        if (h.parent != nullptr) h.parent->ApplyTorque(-tau, true);
      }
      world->Step(dt, options.velocity_iterations, options.position_iterations);
    }
  };

  BareLoopRun out = time_control_steps(control_steps, settings.substeps, control_step);
  for (const b2Body* b : bodies) out.com.push_back({b->GetWorldCenter().x, b->GetWorldCenter().y});
  return out;
}

}  // namespace gaitlab
