// The Box2D 2.4.1 backend.
//
// Choices made here, and why:
// - A fresh b2World per reset: Box2D reproduces a run bit for bit only from a fresh world
//   (contact and proxy order depend on the world's history).
// - Box2D polygons carry a skin (b2_polygonRadius, 1 cm) outside their vertices. So that the
//   collision outline is the described shape, every polygon (box, polygon, the capsule's core)
//   is shrunk inward by its skin: the flat faces sit where the description says, the corners
//   are rounded by the skin radius. The ground is a wide static box whose outline (core plus
//   skin) has its top face exactly at ground_height. A terrain (WorldSettings::terrain) is a
//   b2ChainShape through its samples instead (build_terrain_ground).
// - Mass, centre of mass and inertia come from BodyDesc::mass, never from fixture density
//   (b2MassData.I is about the body origin, hence the m |c|^2 term).
// - Friction and restitution of a contact are set when it begins from mix_friction and
//   mix_restitution (physics/settings.h), which are Box2D's own rules; an infinite friction
//   becomes kMaxFriction, since the solver's friction bound mu * normal_impulse would give
//   inf * 0 = NaN on a contact that carries no load yet.
// - Restitution threshold: WorldSettings::restitution_threshold (1 m/s by default, Box2D's
//   own default): an impact slower than this does not bounce, whatever the restitution.
// - Collisions between bodies follow BodyCollisions (physics/engine_rules.h) with Box2D's own
//   filters, which give exactly its rule: every fixture of a body in group g gets the negative
//   groupIndex -(g + 1) (same group: never), every joint keeps collideConnected false (joined:
//   never), and Box2D never collides two static bodies. A robot is one default group, -1, as
//   it always was (the seed paper's choice): its parts collide only with the ground. Friction
//   and restitution of a contact between two bodies are mixed from both bodies by the same
//   rules as with the ground, and their contacts are read into State::body_contacts.
// - Prismatic joints (the shock absorbers): a b2PrismaticJoint (bodyA the parent, the axis in
//   its frame, the description's limits, no motor); its translation and speed are the joint's
//   position and rate, and its force (Simulation's spring and damper) is applied along the
//   axis at the child's anchor, the reaction on the parent at the same point.
// - Sleeping is off: a sleeping body would hide drift and make results depend on its timer.
// - Continuous collision (Box2D's time of impact) is off by default (box2d.continuous): at 8
// substeps of 1/60 s a body
//   would need about 17 m/s to sink half of the humanoid's thinnest part (7 cm feet and
//   forearms) into the ground in one step; a fall from its height lands at 6 m/s. The TOI
//   pass cost a third of every step (a 40 s episode: 155 ms with it, 103 ms without;
//   evolution_bench). The bare loop (box2d_bare_loop.cc) does the same.
// - Foot anchors (add_anchor): a b2WheelJoint between the ground and the foot, its axis
//   vertical (translation along it is free: no spring, stiffness 0, no limit), anchored at the
//   ground point on the ground and at the foot's point there on the foot; its motor is off, so
//   the foot turns freely about that point. Only the point-to-line constraint remains: the
//   pinned point keeps its x, with Box2D's position correction, so it does not creep. The
//   joint keeps collideConnected so that the foot still stands on the ground's contacts.
//   Box2D's wheel joint cannot bound its perpendicular (horizontal) force, so a finite
//   anchoring.max_force uses a chain instead: a fixture-less slider body on the ground point,
//   held to a horizontal line by a b2PrismaticJoint (axis x) whose motor at zero speed with
//   maxMotorForce = max_force is the bounded horizontal hold, and the same vertical wheel joint
//   from the slider to the foot. (A b2FrictionJoint or b2MotorJoint would bound the force, but
//   they resist vertical motion too, within the same bound; the chain keeps it free.) The
//   slider weighs kSliderMassFraction of the foot: it adds that much horizontal inertia to the
//   foot while the anchor slides, and nothing while it holds. Anchors are made and destroyed
//   only between steps (PhysicsBackend calls DoAddAnchor / DoRemoveAnchor outside DoStep),
//   never in a callback.
#include "physics/box2d/box2d_backend.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "physics/box2d/box2d_options.h"
#include "physics/engine_rules.h"
#include "physics/error.h"
#include "physics/settings.h"

namespace gaitlab {

namespace {

// "Infinite" friction: large enough that no contact in a walker's life reaches the cone, small
// enough that mu times the impulse stays finite.
constexpr float kMaxFriction = 1.0e4f;
// The ground: a static box this wide (half extent, m) and deep.
constexpr float kGroundHalfWidth = static_cast<float>(kGroundHalfLength);
constexpr float kGroundHalfDepth = 10.0f;
// Marks the ground body (and the anchors' sliders) in b2BodyUserData::pointer; robot bodies
// store index + 1.
constexpr std::uintptr_t kGroundTag = 0;
// The slider of a force-limited anchor weighs this fraction of its foot.
constexpr double kSliderMassFraction = 0.05;

b2Vec2 to_b2(Vec2 v) {
  return b2Vec2(static_cast<float>(v.x), static_cast<float>(v.y));
}

float finite_friction(double mu) {
  if (!(mu < static_cast<double>(kMaxFriction))) return kMaxFriction;  // inf (or huge)
  return static_cast<float>(std::max(mu, 0.0));
}

class Box2dBackend final : public PhysicsBackend, private b2ContactListener {
 private:
  std::string_view DoName() const override { return "box2d"; }
  Capabilities DoCapabilities() const override {
    return Capabilities{.foot_anchoring = true, .terrain = true};
  }

  void DoReset(const RobotDescription& robot, const WorldSettings& settings,
               std::span<const BodyState> initial) override;
  void DoReadJoints(std::span<JointState> out) const override;
  void DoStep(std::span<const double> torques, double dt) override;
  void DoReadState(State& out) const override;
  void DoSetExternalForce(int body, Vec2 force) override { forces_[body] = to_b2(force); }
  void DoAddAnchor(int body, Vec2 ground_point) override;
  void DoRemoveAnchor(int body) override;
  double DoAnchorForce(int body) const override;

  // b2ContactListener: a contact between a body and the ground, or two bodies, begins.
  void BeginContact(b2Contact* contact) override;

  void build_ground();
  void build_terrain_ground();
  void build_body(int index, const BodyDesc& desc, const BodyState* start, int group);
  void add_fixtures(b2Body* body, const BodyDesc& desc, int group);
  void build_joint(const JointDesc& desc);
  void apply_slider_force(std::size_t joint, float force);
  int robot_index(const b2Body* body) const;

  const RobotDescription* robot_ = nullptr;
  std::optional<BodyCollisions> collisions_;  // which bodies collide, and their contacts' mix
  WorldSettings settings_;
  Box2dOptions options_;
  std::unique_ptr<b2World> world_;
  b2Body* ground_ = nullptr;
  std::vector<b2Body*> bodies_;
  std::vector<b2RevoluteJoint*> joints_;    // per joint; nullptr for a prismatic one
  std::vector<b2PrismaticJoint*> sliders_;  // per joint; nullptr for a revolute one
  std::vector<b2Body*> joint_parent_;       // nullptr for a joint to the ground
  std::vector<b2Body*> joint_child_;
  std::vector<b2Vec2> forces_;  // held external forces, at the centre of mass
  struct AnchorJoints {
    b2Joint* wheel = nullptr;      // ground (or slider) to foot, axis vertical
    b2Body* slider = nullptr;      // only with a finite max_force
    b2Joint* prismatic = nullptr;  // ground to slider, axis x, motor bounded by max_force
  };
  std::vector<AnchorJoints> anchors_;  // per robot body
  double last_dt_ = 0.0;               // of the last step, to turn impulses into forces
};

void Box2dBackend::DoReset(const RobotDescription& robot, const WorldSettings& settings,
                           std::span<const BodyState> initial) {
  world_.reset();  // the old episode's world, before anything of the new one is made
  robot_ = &robot;
  settings_ = settings;
  options_ = engine_options(box2d_option_schema(), settings);
  last_dt_ = 0.0;
  world_ = std::make_unique<b2World>(to_b2(settings.gravity));
  world_->SetAllowSleeping(false);
  world_->SetContinuousPhysics(options_.continuous);
  world_->SetContactListener(this);

  build_ground();
  const std::size_t n = robot.bodies.size();
  bodies_.assign(n, nullptr);
  forces_.assign(n, b2Vec2(0.0f, 0.0f));
  anchors_.assign(n, AnchorJoints{});  // the old world took its joints with it
  const BodyCollisions& collisions = collisions_.emplace(robot);
  if (collisions.group_count() > -std::numeric_limits<int16>::min()) {
    throw SimulationError("backend box2d: robot '" + robot.name + "' has " +
                          std::to_string(collisions.group_count()) +
                          " collision groups; Box2D's filter holds at most 32768");
  }
  for (std::size_t i = 0; i < n; ++i) {
    const int index = static_cast<int>(i);
    build_body(index, robot.bodies[i], initial.empty() ? nullptr : &initial[i],
               collisions.group(index));
  }
  joints_.clear();
  sliders_.clear();
  joint_parent_.clear();
  joint_child_.clear();
  joints_.reserve(robot.joints.size());
  sliders_.reserve(robot.joints.size());
  joint_parent_.reserve(robot.joints.size());
  joint_child_.reserve(robot.joints.size());
  for (const JointDesc& j : robot.joints) build_joint(j);
}

void Box2dBackend::build_ground() {
  b2BodyDef def;
  def.type = b2_staticBody;
  def.position.Set(0.0f, 0.0f);
  def.userData.pointer = kGroundTag;
  ground_ = world_->CreateBody(&def);
  if (!settings_.terrain.flat()) {
    build_terrain_ground();
    return;
  }
  b2PolygonShape box;
  // The box's outline is its core plus the polygon skin: put the core's top face one skin
  // below ground_height so that the outline's top face is at ground_height.
  const float top = static_cast<float>(settings_.ground_height) - b2_polygonRadius;
  box.SetAsBox(kGroundHalfWidth, kGroundHalfDepth, b2Vec2(0.0f, top - kGroundHalfDepth), 0.0f);
  b2FixtureDef fd;
  fd.shape = &box;
  fd.density = 0.0f;
  fd.friction = finite_friction(settings_.ground_friction);
  fd.restitution = static_cast<float>(settings_.ground_restitution);
  fd.restitutionThreshold = static_cast<float>(settings_.restitution_threshold);
  ground_->CreateFixture(&fd);
}

// A terrain: one b2ChainShape through the profile's samples, extended flat to
// +-kGroundHalfWidth. A chain's edges carry the polygon skin (b2_polygonRadius) as their radius,
// so each vertex is moved down along the bisector of its two edges' normals by the skin over
// the cosine of half the kink (the offset polyline's miter point): the skin's outline is then
// the described profile, as with the flat ground's box. Box2D 2.4 chains are one-sided, the
// normal on the right looking along the chain, so the chain runs from +x to -x (normal up).
void Box2dBackend::build_terrain_ground() {
  const Terrain& t = settings_.terrain;
  const double base = settings_.ground_height;
  std::vector<Vec2> line;
  line.reserve(t.size() + 2);
  const double far = kGroundHalfWidth;
  line.push_back({std::min(-far, t.x0() - 1.0), base});
  for (std::size_t i = 0; i < t.size(); ++i) line.push_back({t.x_at(i), base + t.heights()[i]});
  line.push_back({std::max(far, t.x_end() + 1.0), base});
  const double r = b2_polygonRadius;
  const std::size_t n = line.size();
  std::vector<b2Vec2> v(n);
  const auto up_normal = [&](std::size_t i) {  // of segment i -> i + 1
    const Vec2 d = line[i + 1] - line[i];
    const double len = std::hypot(d.x, d.y);
    return Vec2{-d.y / len, d.x / len};
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 n0 = i > 0 ? up_normal(i - 1) : up_normal(i);
    const Vec2 n1 = i + 1 < n ? up_normal(i) : n0;
    Vec2 m = n0 + n1;
    const double len = std::hypot(m.x, m.y);
    m = (1.0 / len) * m;
    const double c = m.x * n1.x + m.y * n1.y;  // cos of half the kink
    // Reversed order: the chain runs from +x to -x.
    v[n - 1 - i] = to_b2(line[i] - (r / c) * m);
  }
  b2ChainShape chain;
  const b2Vec2 prev = v.front() + b2Vec2(1.0f, 0.0f);
  const b2Vec2 next = v.back() - b2Vec2(1.0f, 0.0f);
  chain.CreateChain(v.data(), static_cast<int32>(v.size()), prev, next);
  b2FixtureDef fd;
  fd.shape = &chain;
  fd.density = 0.0f;
  fd.friction = finite_friction(settings_.ground_friction);
  fd.restitution = static_cast<float>(settings_.ground_restitution);
  fd.restitutionThreshold = static_cast<float>(settings_.restitution_threshold);
  ground_->CreateFixture(&fd);
}

void Box2dBackend::build_body(int index, const BodyDesc& desc, const BodyState* start, int group) {
  b2BodyDef def;
  def.type = desc.fixed ? b2_staticBody : b2_dynamicBody;
  def.userData.pointer = static_cast<std::uintptr_t>(index) + 1;
  if (start != nullptr) {
    def.position.Set(static_cast<float>(start->x), static_cast<float>(start->y));
    def.angle = static_cast<float>(start->angle);
  } else {
    def.position = to_b2(desc.position);
    def.angle = static_cast<float>(desc.angle);
  }
  b2Body* body = world_->CreateBody(&def);
  bodies_[index] = body;
  add_fixtures(body, desc, group);
  if (desc.fixed) return;

  b2MassData md;
  md.mass = static_cast<float>(desc.mass.mass);
  md.center = to_b2(desc.mass.center);
  const double c2 =
      desc.mass.center.x * desc.mass.center.x + desc.mass.center.y * desc.mass.center.y;
  md.I = static_cast<float>(desc.mass.inertia + desc.mass.mass * c2);  // about the origin
  body->SetMassData(&md);

  if (start != nullptr) {
    // BodyState's velocity is the origin's; Box2D's is the centre of mass's.
    const float w = static_cast<float>(start->omega);
    const b2Vec2 r = body->GetWorldCenter() - body->GetPosition();
    const b2Vec2 v_origin(static_cast<float>(start->vx), static_cast<float>(start->vy));
    body->SetLinearVelocity(v_origin + b2Cross(w, r));
    body->SetAngularVelocity(w);
  }
}

void Box2dBackend::add_fixtures(b2Body* body, const BodyDesc& desc, int group) {
  const Shape& shape = desc.shape;
  b2FixtureDef fd;
  fd.density = 0.0f;  // mass data is set explicitly
  // Friction and restitution are set per contact in BeginContact; these are placeholders
  // that Box2D mixes in the meantime.
  fd.friction = 0.0f;
  fd.restitution = 0.0f;
  fd.restitutionThreshold = static_cast<float>(settings_.restitution_threshold);
  // Never collide with another body of the same collision group (-1 for a robot's parts).
  fd.filter.groupIndex = static_cast<int16>(-(group + 1));

  const auto add_box = [&](double hx, double hy, b2Vec2 center) {
    const double r = std::min(static_cast<double>(b2_polygonRadius), 0.5 * std::min(hx, hy));
    b2PolygonShape box;
    box.SetAsBox(static_cast<float>(hx - r), static_cast<float>(hy - r), center, 0.0f);
    box.m_radius = static_cast<float>(r);
    fd.shape = &box;
    body->CreateFixture(&fd);
  };
  const auto add_circle = [&](double radius, b2Vec2 center) {
    b2CircleShape circle;
    circle.m_radius = static_cast<float>(radius);
    circle.m_p = center;
    fd.shape = &circle;
    body->CreateFixture(&fd);
  };

  switch (shape.kind) {
    case ShapeKind::kBox:
      add_box(shape.half_extents.x, shape.half_extents.y, b2Vec2(0.0f, 0.0f));
      break;
    case ShapeKind::kCircle:
      add_circle(shape.radius, b2Vec2(0.0f, 0.0f));
      break;
    case ShapeKind::kCapsule: {
      const float h = static_cast<float>(shape.half_length);
      add_circle(shape.radius, b2Vec2(-h, 0.0f));
      if (shape.half_length > b2_linearSlop) {
        add_circle(shape.radius, b2Vec2(h, 0.0f));
        // The straight part: a box between the cap centres, as thick as the capsule.
        add_box(shape.half_length, shape.radius, b2Vec2(0.0f, 0.0f));
      }
      break;
    }
    case ShapeKind::kPolygon: {
      // The skin is halved until the shrunk polygon is valid; a tiny polygon gets none. Set on
      // tests/physics/conformance_test.cc::ShapesRestOnTheirOutline's thin box and small
      // triangle; held out: ShapesRestOnTheirOutlineHeldOut (every face within 1.5e-8 m). Box2D
      // would assert on a sliver, or edges shorter than the distance below which
      // b2PolygonShape::Set welds two vertices into one (0.5 b2_linearSlop; twice that here).
      const std::optional<InsetPolygon> inset =
          shape.vertices.size() <= b2_maxPolygonVertices
              ? largest_valid_inset(shape.vertices, b2_polygonRadius, 1e-4, b2_linearSlop)
              : std::nullopt;
      if (!inset) {
        throw SimulationError("backend box2d: body '" + desc.name +
                              "': polygon too small or thin for Box2D (edges under " +
                              std::to_string(b2_linearSlop) + " m) or more than " +
                              std::to_string(b2_maxPolygonVertices) + " vertices");
      }
      std::array<b2Vec2, b2_maxPolygonVertices> pts{};
      const std::size_t n = inset->vertices.size();
      for (std::size_t i = 0; i < n; ++i) pts[i] = to_b2(inset->vertices[i]);
      const double r = inset->inset;
      b2PolygonShape poly;
      poly.Set(pts.data(), static_cast<int32>(n));
      poly.m_radius = static_cast<float>(r);
      fd.shape = &poly;
      body->CreateFixture(&fd);
      break;
    }
  }
}

void Box2dBackend::build_joint(const JointDesc& desc) {
  b2Body* parent = desc.parent == kGround ? ground_ : bodies_[desc.parent];
  b2Body* child = bodies_[desc.child];
  joint_parent_.push_back(parent->GetType() == b2_dynamicBody ? parent : nullptr);
  joint_child_.push_back(child->GetType() == b2_dynamicBody ? child : nullptr);
  if (desc.prismatic()) {
    // bodyA = parent, bodyB = child, the axis in A's frame: GetJointTranslation() is then the
    // child's anchor relative to the parent's along the axis, zero in the initial pose.
    b2PrismaticJointDef def;
    def.bodyA = parent;
    def.bodyB = child;
    def.localAnchorA = to_b2(desc.local_anchor_parent);
    def.localAnchorB = to_b2(desc.local_anchor_child);
    def.localAxisA = to_b2(desc.axis);
    def.referenceAngle = static_cast<float>(desc.reference_angle);
    def.enableLimit = desc.limited;
    def.lowerTranslation = static_cast<float>(desc.lower);
    def.upperTranslation = static_cast<float>(desc.upper);
    def.collideConnected = false;
    joints_.push_back(nullptr);
    sliders_.push_back(static_cast<b2PrismaticJoint*>(world_->CreateJoint(&def)));
    return;
  }
  b2RevoluteJointDef def;
  // bodyA = parent, bodyB = child: GetJointAngle() is then child - parent - reference.
  def.bodyA = parent;
  def.bodyB = child;
  def.localAnchorA = to_b2(desc.local_anchor_parent);  // ground frame = world frame
  def.localAnchorB = to_b2(desc.local_anchor_child);
  def.referenceAngle = static_cast<float>(desc.reference_angle);
  def.enableLimit = desc.limited;
  def.lowerAngle = static_cast<float>(desc.lower);
  def.upperAngle = static_cast<float>(desc.upper);
  def.collideConnected = false;
  joints_.push_back(static_cast<b2RevoluteJoint*>(world_->CreateJoint(&def)));
  sliders_.push_back(nullptr);
}

void Box2dBackend::DoAddAnchor(int body, Vec2 ground_point) {
  b2Body* foot = bodies_[body];
  const b2Vec2 p = to_b2(ground_point);
  AnchorJoints& a = anchors_[body];
  b2WheelJointDef wheel;
  wheel.bodyB = foot;
  wheel.localAnchorB = foot->GetLocalPoint(p);
  wheel.localAxisA.Set(0.0f, 1.0f);  // vertical: the foot moves freely up and down
  wheel.enableLimit = false;
  wheel.enableMotor = false;  // no torque: the foot turns freely about the pinned point
  wheel.stiffness = 0.0f;     // no spring along the axis
  wheel.damping = 0.0f;
  wheel.collideConnected = true;  // the foot keeps standing on the ground's contacts
  const double max_force = settings_.anchoring.max_force;
  if (std::isfinite(max_force)) {
    b2BodyDef def;
    def.type = b2_dynamicBody;
    def.position = p;
    def.gravityScale = 0.0f;
    def.userData.pointer = kGroundTag;
    a.slider = world_->CreateBody(&def);
    b2MassData md;
    md.mass = static_cast<float>(kSliderMassFraction * robot_->bodies[body].mass.mass);
    md.center.SetZero();
    md.I = md.mass * 0.01f;  // its rotation is held by the prismatic joint anyway
    a.slider->SetMassData(&md);
    // Moving with the foot's pinned point: a slider made at rest would take momentum from a
    // sliding foot each time its anchor is moved.
    a.slider->SetLinearVelocity(b2Vec2(foot->GetLinearVelocityFromWorldPoint(p).x, 0.0f));
    b2PrismaticJointDef slide;
    slide.bodyA = ground_;
    slide.bodyB = a.slider;
    slide.localAnchorA = p;  // ground frame = world frame
    slide.localAnchorB.SetZero();
    slide.localAxisA.Set(1.0f, 0.0f);
    slide.referenceAngle = 0.0f;
    slide.enableMotor = true;
    slide.motorSpeed = 0.0f;
    slide.maxMotorForce = static_cast<float>(max_force);
    a.prismatic = world_->CreateJoint(&slide);
    wheel.bodyA = a.slider;
    wheel.localAnchorA.SetZero();
  } else {
    wheel.bodyA = ground_;
    wheel.localAnchorA = p;  // ground frame = world frame
  }
  a.wheel = world_->CreateJoint(&wheel);
}

// The wheel joint's reaction on the foot (its body B) is the whole anchor force: with the axis
// vertical and no spring or motor, only the perpendicular (horizontal) row acts.
double Box2dBackend::DoAnchorForce(int body) const {
  const b2Joint* wheel = anchors_[static_cast<std::size_t>(body)].wheel;
  return wheel->GetReactionForce(static_cast<float>(1.0 / last_dt_)).x;
}

void Box2dBackend::DoRemoveAnchor(int body) {
  AnchorJoints& a = anchors_[body];
  if (a.wheel != nullptr) world_->DestroyJoint(a.wheel);
  if (a.prismatic != nullptr) world_->DestroyJoint(a.prismatic);
  if (a.slider != nullptr) world_->DestroyBody(a.slider);
  a = AnchorJoints{};
}

// A prismatic joint's force: along the axis as the parent holds it now, on the child at its
// anchor and the reaction on the parent at the same point, so the pair gets no net torque.
void Box2dBackend::apply_slider_force(std::size_t j, float force) {
  b2PrismaticJoint& s = *sliders_[j];  // 2.4.1 has no const GetBodyA
  const b2Vec2 axis = s.GetBodyA()->GetWorldVector(s.GetLocalAxisA());
  const b2Vec2 at = s.GetAnchorB();
  const b2Vec2 f = force * axis;
  if (joint_child_[j] != nullptr) joint_child_[j]->ApplyForce(f, at, true);
  if (joint_parent_[j] != nullptr) joint_parent_[j]->ApplyForce(-f, at, true);
}

int Box2dBackend::robot_index(const b2Body* body) const {
  const std::uintptr_t tag =
      const_cast<b2Body*>(body)->GetUserData().pointer;  // 2.4.1 has no const getter
  return tag == kGroundTag ? -1 : static_cast<int>(tag - 1);
}

void Box2dBackend::BeginContact(b2Contact* contact) {
  const int ia = robot_index(contact->GetFixtureA()->GetBody());
  const int ib = robot_index(contact->GetFixtureB()->GetBody());
  if (ia < 0 && ib < 0) return;  // ground and an anchor's slider (cannot happen)
  const ContactMix mix =
      ia >= 0 && ib >= 0
          ? collisions_->mix(ia, ib)
          : ground_contact(robot_->bodies[static_cast<std::size_t>(ia >= 0 ? ia : ib)], settings_);
  contact->SetFriction(finite_friction(mix.friction));
  contact->SetRestitution(static_cast<float>(mix.restitution));
  contact->SetRestitutionThreshold(static_cast<float>(settings_.restitution_threshold));
}

void Box2dBackend::DoReadJoints(std::span<JointState> out) const {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (const b2PrismaticJoint* s = sliders_[j]) {
      out[j].angle = s->GetJointTranslation();
      out[j].rate = s->GetJointSpeed();
      continue;
    }
    out[j].angle = joints_[j]->GetJointAngle();
    out[j].rate = joints_[j]->GetJointSpeed();
  }
}

void Box2dBackend::DoStep(std::span<const double> torques, double dt) {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (forces_[i].x != 0.0f || forces_[i].y != 0.0f) {
      bodies_[i]->ApplyForceToCenter(forces_[i], true);
    }
  }
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const float tau = static_cast<float>(torques[j]);
    if (tau == 0.0f) continue;
    if (sliders_[j] != nullptr) {
      apply_slider_force(j, tau);
      continue;
    }
    if (joint_child_[j] != nullptr) joint_child_[j]->ApplyTorque(tau, true);
    if (joint_parent_[j] != nullptr) joint_parent_[j]->ApplyTorque(-tau, true);
  }
  // Forces and torques are cleared by Step (auto clear forces): they act for this step only.
  world_->Step(static_cast<float>(dt), options_.velocity_iterations, options_.position_iterations);
  last_dt_ = dt;
}

void Box2dBackend::DoReadState(State& out) const {
  out.bodies.resize(bodies_.size());
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const b2Body* body = bodies_[i];
    const b2Vec2 p = body->GetPosition();
    const b2Vec2 v = body->GetLinearVelocityFromLocalPoint(b2Vec2(0.0f, 0.0f));
    BodyState& s = out.bodies[i];
    s.x = p.x;
    s.y = p.y;
    s.angle = body->GetAngle();
    s.vx = v.x;
    s.vy = v.y;
    s.omega = body->GetAngularVelocity();
    s.z = 0.0;
    s.tilt = 0.0;
  }
  out.joints.resize(joints_.size());
  DoReadJoints(out.joints);

  out.contacts.clear();
  out.body_contacts.clear();
  out.anchors.clear();
  for (const b2Contact* c = world_->GetContactList(); c != nullptr; c = c->GetNext()) {
    if (!c->IsTouching()) continue;
    const b2Body* a = c->GetFixtureA()->GetBody();
    const b2Body* b = c->GetFixtureB()->GetBody();
    const int ia = robot_index(a), ib = robot_index(b);
    if (ia < 0 && ib < 0) continue;
    const b2Manifold* m = c->GetManifold();
    b2WorldManifold wm;
    wm.Initialize(m, a->GetTransform(), c->GetFixtureA()->GetShape()->m_radius, b->GetTransform(),
                  c->GetFixtureB()->GetShape()->m_radius);
    for (int k = 0; k < m->pointCount; ++k) {
      const Vec2 point{wm.points[k].x, wm.points[k].y};
      const double force = last_dt_ > 0.0 ? m->points[k].normalImpulse / last_dt_ : 0.0;
      if (ia >= 0 && ib >= 0) {
        out.body_contacts.push_back({std::min(ia, ib), std::max(ia, ib), point, force});
      } else {
        out.contacts.push_back({ia >= 0 ? ia : ib, point, force});
      }
    }
  }
}

}  // namespace

std::unique_ptr<PhysicsBackend> make_box2d_backend() {
  return std::make_unique<Box2dBackend>();
}

}  // namespace gaitlab
