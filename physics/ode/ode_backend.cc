// The ODE 0.16 backend. How the 2D description becomes an ODE world:
//
// - Bodies. The ODE body sits at the body's centre of mass (ODE requires the centre of mass at
//   the body origin) with exactly the description's mass and moment of inertia about z, set by
//   dMassSetParameters. The out-of-plane entries, which only the Plane2D rows ever see, are
//   those of the 2D shape extruded by slab_depth with the mass split evenly over x and y:
//   Ixx = Iyy = Izz / 2 + m d^2 / 12 (positive and a valid inertia for any shape). The geom is
//   offset from the centre of mass to the description's body origin (dGeomSetOffsetPosition);
//   positions and velocities are converted back to the body origin on read-out.
// - Shapes. box: dCreateBox extruded by slab_depth; polygon: dCreateConvex of the extruded
//   prism; circle: a sphere; capsule: dCreateCapsule along the body's x axis. A circle is a
//   sphere, not a cylinder along z, because a sphere touches the ground plane in one point on
//   z = 0, which is the 2D contact exactly and can push no torque about x or y; a cylinder's
//   rim touches at z = +-d/2, and ODE's cylinder-plane contacts come and go between the two
//   rims as it rolls. The capsule's core lies in z = 0 for the same reason. A fixed body gets
//   no ODE body, only a static geom (body 0) at its pose, in a space of its own that is never
//   collided with the ground (a fixed body never moves); moving bodies of other groups collide
//   with it.
// - Plane. Each moving body has a Plane2D joint. Plane2D holds z (with ERP) and the x/y angular
//   velocities during the solve, but leaves the tilt the integration produces to the
//   application, so after every step the backend does what ODE's demo_plane2d does: the
//   orientation is reset to its pure rotation about z and the x/y angular velocity to zero.
//   BodyState::z and ::tilt report what ODE produced in the last step BEFORE that correction:
//   z of the body origin and the angle between the body's z axis and the world's. z is not
//   touched by the correction (Plane2D's own ERP pulls it back), so it is also the body's z now.
// - Joints. dJointCreateHinge about +z, attached in the description's pose, so ODE's hinge
//   angle is zero there, as gaitlab's joint angle is. ODE's hinge angle is body 1's rotation
//   minus body 2's, and dJointAddHingeTorque(+t) turns body 1 counter-clockwise and body 2
//   clockwise (measured; an earlier note's "B relative to A" did not hold here (docs/engines.md),
//   see tests/physics/ode_test.cc), so each hinge is attached as (child, parent), the ground being
//   0, and then ODE's stops and torques are in gaitlab's convention; a hinge to a fixed child
//   is attached as (parent, 0) with stops and torque negated (not as (0, parent), where ODE's
//   reported angle and its stops' angle differ in sign). The angle and rate read out are computed
//   from the bodies' unwrapped angles (child - parent - reference), as in Box2D, not from ODE's
//   angle, which wraps at pi; a test checks that the two agree. ODE's stops act only within (-pi,
//   pi); a stop the joint would pass within a step is engaged one step early (engage_stops_early),
//   since ODE's engages only once the joint is past it.
// - Prismatic joints: dJointCreateSlider attached as (child, parent) like the hinges, its axis
//   set in the description's pose, stops from the limits (engaged early as the hinges' are), the
//   force by dJointAddSliderForce. The position and rate read out are computed from the bodies
//   (prismatic_state, engine_rules.h): ODE's own position rate leaves out the turn of the axis.
// - Terrain: the ground plane becomes a dGeomHeightfield through the terrain's samples
//   (build_terrain_ground); everything below treats it as "the ground" unchanged.
// - Contacts. dSpaceCollide2 of the moving bodies' space against the ground plane; friction
//   mu = mix_friction, a coefficient (dContactApprox1), infinite as dInfinity; friction
//   direction 1 in the plane, direction 2 along z; soft ERP/CFM from the settings; bounce =
//   mix_restitution above restitution_threshold. Between bodies (BodyCollisions,
//   physics/engine_rules.h): only when the robot has a pair that collides (a robot's parts
//   never do, so its step is what it always was), dSpaceCollide of the moving space with
//   itself and dSpaceCollide2 of it against the fixed bodies' space, each candidate pair kept
//   only if BodyCollisions says it collides, with the same surface mixed from the two bodies
//   (surface_of) but without a friction row along z (both bodies' Plane2D rows hold z; the
//   redundant row made the LCP singular in a stack); these contacts come after the ground's,
//   from a pool of their own. The contact group is emptied at the start of each step, so the
//   contact joints' feedback (a preallocated pool) still holds the last step's forces when the
//   State is read.
// - Determinism and threads. dInitODE2 runs once per process, dAllocateODEDataForThread once
//   per thread that builds or steps a world. dWorldStep uses no random numbers (checked by a
//   test: it leaves ODE's global seed alone), so worlds in several threads at once are
//   independent. dWorldQuickStep reorders its constraint rows with ODE's one process-global
//   seed; each world keeps its own seed (reset per episode) and swaps it in and out around
//   each quickstep under one process-wide mutex, so parallel quickstep episodes stay
//   bit-reproducible, at the price of stepping one quickstep world at a time.
// - Foot anchors (add_anchor). What ODE 0.16 offers, and why none of its named joints is used:
//   an LMotor, or Plane2D's x motor, acts on the centre of mass, so holding x there would also
//   hold the foot's rotation about the pinned point; a PR joint attached to the world
//   (prismatic axis y, rotoide axis z at the point) has the right freedoms, but two of its rows
//   (z and the x/y tilt) duplicate the Plane2D rows, which makes dWorldStep's LCP singular, and
//   it has no force limit, for which it would need a second light body on a slider joint with a
//   force-limited motor (Box2D's chain). What the anchor needs is one constraint row: the
//   velocity along x of the foot's point at p, with the force bounded. ODE has exactly that row
//   in its contact joint: a friction direction. So an anchor is one contact joint per step,
//   made in the contact group after the ground contacts, at the pinned point's current world
//   position (z that of the centre of mass, so the row pushes no torque about x or y), with
//   fdir1 = +x and dContactAxisDep: mu = max_force (without dContactApprox1 the friction
//   bound is the force mu itself, not a coefficient; dInfinity when unlimited) and mu2 = 0 (no
//   second row), and dContactMotion1, the row's target velocity, set to -kAnchorErp err / dt
//   for the pin's x error: ODE's own ERP-style position correction, so the pin does not creep.
//   The contact joint's compulsory normal row (+y) is made inert with dContactMotionN: its
//   target is -kInertNormalVelocity, so it could act only on a point moving down faster than
//   that, and never does: the anchor makes no vertical force. Its torque is the x force at the
//   pin's lever arm, nothing else, so the foot turns freely about the pin. The ground contacts
//   are untouched. It lives for one step, like every contact: DoAddAnchor / DoRemoveAnchor
//   only set a record, and DoReset drops the anchors with the old world. With a finite
//   max_force, a step in which the row reached its bound means the anchor gave way: its
//   reference x moves to where the pin is now, so a foot that slid is held where it stopped,
//   not pulled back (the Box2D slider behaves so).
// The step path allocates nothing and builds no strings.
#include "physics/ode/ode_backend.h"

#include <ode/ode.h>
#include <ode/threading_impl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

#include "physics/engine_messages.h"
#include "physics/engine_rules.h"
#include "physics/error.h"
#include "physics/ode/ode_options.h"
#include "physics/ode/ode_testing.h"

// A step that an ODE assertion interrupts leaves ODE's record of the job it was running referenced
// from nowhere, 80 bytes (the world itself is kept: bury() below); LeakSanitizer is told so in
// every program that links this backend, and in nothing else.
#if defined(__SANITIZE_ADDRESS__)
#define GAITLAB_LEAK_CHECKED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define GAITLAB_LEAK_CHECKED 1
#endif
#endif
#ifdef GAITLAB_LEAK_CHECKED
extern "C" const char* __lsan_default_suppressions() {
  return "leak:dxtemplateThreadingImplementation\n";
}
// Without the table of suppressions used at exit, which would follow a program's one error line.
extern "C" const char* __lsan_default_options() {
  return "print_suppressions=0";
}
#endif

namespace gaitlab {

namespace {

// A convex extruded polygon with 8 vertices has 16 corners; all may touch a flat ground.
constexpr int kMaxContactsPerGeom = 16;
// The quickstep seed every episode starts from.
constexpr unsigned long kEpisodeSeed = 0;
// The share of an anchored pin's x error that its target velocity removes per step.
constexpr double kAnchorErp = 0.2;
// The anchor's contact normal row acts only on a pin moving down faster than this (m/s).
constexpr double kInertNormalVelocity = 1.0e6;

// ODE's message as text (its handlers get printf arguments).
std::string format_ode_message(const char* format, va_list args) {
  std::array<char, 512> text{};
  std::vsnprintf(text.data(), text.size(), format, args);
  return text.data();
}

// ODE's handlers, process-wide (ODE has no others). dMessage (warnings: "LCP internal error",
// a joint attached twice) is counted in the episode's engine messages instead of going to
// stderr; dError and dDebug (a user error, an internal assertion) abort the process once their
// handler returns, so these throw: the episode ends with a SimulationError and its world,
// which the exception left half-stepped, is put aside by the next reset (bury()).
void install_ode_handlers() {
  dSetMessageHandler([](int number, const char* format, va_list args) {
    report_engine_message(
        "ODE", "message " + std::to_string(number) + ": " + format_ode_message(format, args));
  });
  dSetErrorHandler([](int number, const char* format, va_list args) {
    throw SimulationError(one_line_message("backend ode: ODE error " + std::to_string(number),
                                           format_ode_message(format, args)));
  });
  dSetDebugHandler([](int number, const char* format, va_list args) {
    throw SimulationError(
        one_line_message("backend ode: ODE internal error " + std::to_string(number),
                         format_ode_message(format, args)));
  });
}

// dInitODE2 and the handlers once per process; ODE's per-thread data once per thread (released
// by ODE itself when the thread ends, since dInitFlagManualThreadCleanup is not given).
void ensure_ode_thread() {
  static std::once_flag init;
  std::call_once(init, [] {
    install_ode_handlers();
    if (dInitODE2(0) == 0) throw SimulationError("backend ode: dInitODE2 failed");
  });
  thread_local bool allocated = false;
  if (!allocated) {
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0) {
      throw SimulationError("backend ode: dAllocateODEDataForThread failed");
    }
    allocated = true;
  }
}

// Guards ODE's process-global random seed around dWorldQuickStep.
std::mutex& quickstep_seed_mutex() {
  static std::mutex m;
  return m;
}

dReal ode_real(double v) {
  return std::isinf(v) ? dInfinity : static_cast<dReal>(v);
}

// The engine objects of one episode; destroyed together.
struct OdeWorld {
  dWorldID world = nullptr;
  // The world's own (single-threaded) threading object: by default every ODE world shares one
  // process-global instance, which breaks (an internal assertion) when worlds step in several
  // threads at once.
  dThreadingImplementationID threading = nullptr;
  dSpaceID space = nullptr;                  // the robot's moving geoms
  dSpaceID fixed = nullptr;                  // the fixed bodies' static geoms
  dGeomID ground = nullptr;                  // in no space
  dHeightfieldDataID heightfield = nullptr;  // the ground's data, on a terrain
  dJointGroupID contacts = nullptr;
  // An exception (an ODE error or assertion, thrown by the handlers above) left an ODE call of
  // this world half-done: see bury().
  bool abandoned = false;

  OdeWorld() = default;
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;
  ~OdeWorld() {
    if (contacts != nullptr) dJointGroupDestroy(contacts);
    if (ground != nullptr) dGeomDestroy(ground);
    if (heightfield != nullptr) dGeomHeightfieldDataDestroy(heightfield);
    if (space != nullptr) dSpaceDestroy(space);  // destroys the geoms in it
    if (fixed != nullptr) dSpaceDestroy(fixed);
    if (world != nullptr) dWorldDestroy(world);  // and the bodies and joints
    if (threading != nullptr) dThreadingFreeImplementation(threading);
  }
};

// A world that an exception left half-way through an ODE call cannot be destroyed: ODE's destroy
// functions assert on it (its threading object's job list is not empty, "m_job_list == NULL"
// in ~dxtemplateJobListContainer; a space the collision pass left locked), and an assertion's
// handler may neither return (dDebug then aborts) nor throw out of a destructor. So it is kept,
// never touched again, until the process ends: a robot's bodies, geoms and joints, tens of KB,
// and only an engine failure makes one.
void bury(std::unique_ptr<OdeWorld> world) {
  static std::mutex mutex;
  static auto* const graveyard = new std::vector<std::unique_ptr<OdeWorld>>();  // never freed
  const std::lock_guard lock(mutex);
  graveyard->push_back(std::move(world));
}

// Marks `world` abandoned when an exception leaves the scope it guards (the ODE calls of a step).
class AbandonOnThrow {
 public:
  explicit AbandonOnThrow(OdeWorld& world)
      : world_(world), exceptions_(std::uncaught_exceptions()) {}
  ~AbandonOnThrow() {
    if (std::uncaught_exceptions() > exceptions_) world_.abandoned = true;
  }
  AbandonOnThrow(const AbandonOnThrow&) = delete;
  AbandonOnThrow& operator=(const AbandonOnThrow&) = delete;

 private:
  OdeWorld& world_;
  const int exceptions_;
};

// The vertex data of one dCreateConvex; ODE keeps pointers to it, so it lives as long as the
// episode.
struct ConvexData {
  std::vector<dReal> planes;           // nx, ny, nz, d per face
  std::vector<dReal> points;           // x, y, z per corner
  std::vector<unsigned int> polygons;  // per face: corner count, then the corner indices
};

struct BodyRec {
  dBodyID body = nullptr;  // null for a fixed body
  Vec2 center;             // centre of mass in the body frame
  double angle = 0.0;      // unwrapped world angle
  double z = 0.0;          // leak of the last step, before the correction
  double tilt = 0.0;
  Vec2 force;  // external force, applied at every step
  bool pushed = false;
  dSurfaceParameters surface{};  // against the ground
  Vec2 fixed_position;           // pose of a fixed body
};

struct JointRec {
  dJointID joint = nullptr;  // null between two fixed bodies (or a fixed body and the ground)
  int parent = kGround;      // body index, or kGround
  int child = 0;
  double reference = 0.0;
  // +1, or -1 when the child is fixed and the hinge is attached as (parent, 0): ODE's angle,
  // stops and torque are then the negatives of gaitlab's.
  double sign = 1.0;
  bool limited = false;
  double lo = 0.0, hi = 0.0;  // the stops in ODE's sign
  bool early = false;         // a stop is moved to the current angle for this step
  // A prismatic joint: a dJointCreateSlider, its position read from the bodies
  // (prismatic_state) with the anchors from each body's centre of mass.
  const JointDesc* slider = nullptr;
  Vec2 parent_anchor, child_anchor;
};

// A foot anchor: the pinned point and where its x is held.
struct AnchorRec {
  bool active = false;
  Vec2 pin;            // the pinned point, from the centre of mass, in the body frame
  double x_ref = 0.0;  // the pin's x is held here
  dJointFeedback feedback{};
};

struct ContactRec {
  int body = 0;
  int other = -1;  // the other body of a contact between bodies (-1: the ground)
  Vec2 point;
  dVector3 normal{};  // unit, from the ground (the other body) into the body
  dJointFeedback* feedback = nullptr;
};

// A preallocated pool of contact records and their joints' feedback; the first `count` are the
// last step's.
struct ContactPool {
  std::vector<dJointFeedback> feedback;
  std::vector<ContactRec> contacts;
  int count = 0;

  void assign(std::size_t size) {
    feedback.assign(size, dJointFeedback{});
    contacts.assign(size, ContactRec{});
    count = 0;
  }
  bool full() const { return count == static_cast<int>(contacts.size()); }
};

// The contact joint's push on its first body along the contact normal, in the last step (>= 0).
double normal_force(const ContactRec& c) {
  const dReal* f = c.feedback->f1;
  return std::max(0.0, f[0] * c.normal[0] + f[1] * c.normal[1] + f[2] * c.normal[2]);
}

// ODE's contact surface for a contact's mixed friction and restitution (physics/engine_rules.h).
dSurfaceParameters surface_of(const ContactMix& mix, const OdeOptions& options,
                              double restitution_threshold) {
  dSurfaceParameters surface{};
  surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM | dContactFDir1;
  surface.mu = ode_real(mix.friction);
  // Not tuned on a test scene (ODE's usual ERP 0.2, CFM 1e-5); checked on
  // tests/physics/conformance_test.cc::BoxAtRest and held out on BoxAtRestHeldOut,
  // RestitutionHeldOut and DroppedBoxSettlesHeldOut, where a heavy ball's rebound falls 25%
  // short and a cube dropped 1 m bounces 16 mm (physics/ode/conformance.toml: shortfalls).
  surface.soft_erp = options.contact_erp;
  surface.soft_cfm = options.contact_cfm;
  if (mix.restitution > 0.0) {
    surface.mode |= dContactBounce;
    surface.bounce = mix.restitution;
    surface.bounce_vel = restitution_threshold;
  }
  return surface;
}

// A terrain (WorldSettings::terrain) as a dGeomHeightfield: ODE's heightfield is a grid of
// heights over its local x (width) and z (depth), centred on its position, y up, each cell
// split into two triangles. Its x samples are the terrain's, extended flat (height 0) by
// kGroundHalfLength (physics/engine_rules.h) on both sides; two rows along z
// span the slab (+-max(slab_depth, 1) m), so every triangle has the profile's own slope in x
// and none in z, and a body at z = 0 meets exactly the profile's segments. The data is copied
// into ODE; a thickness of 1 m below the lowest sample catches deep penetration.
void build_terrain_ground(OdeWorld& w, const WorldSettings& settings) {
  const Terrain& t = settings.terrain;
  const double margin = std::max(kGroundHalfLength + t.x0(), kGroundHalfLength - t.x_end());
  const auto pad = static_cast<std::size_t>(std::ceil(margin / t.dx()));
  const std::size_t nx = t.size() + 2 * pad;
  std::vector<double> heights(2 * nx, 0.0);
  const std::span<const double> h = t.heights();
  for (std::size_t row = 0; row < 2; ++row) {
    for (std::size_t i = 0; i < h.size(); ++i) heights[row * nx + pad + i] = h[i];
  }
  const double width = t.dx() * static_cast<double>(nx - 1);
  const double depth = 2.0 * std::max(settings.slab_depth, 1.0);
  const double x_lo = t.x0() - t.dx() * static_cast<double>(pad);
  w.heightfield = dGeomHeightfieldDataCreate();
  dGeomHeightfieldDataBuildDouble(w.heightfield, heights.data(), 1, width, depth,
                                  static_cast<int>(nx), 2, 1.0, 0.0, 1.0, 0);
  double lo = 0.0, hi = 0.0;
  for (double v : h) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  dGeomHeightfieldDataSetBounds(w.heightfield, lo, hi);
  w.ground = dCreateHeightfield(nullptr, w.heightfield, 1);
  dGeomSetPosition(w.ground, x_lo + 0.5 * width, settings.ground_height, 0.0);
}

// Where a shape's geom has its origin, in the body's frame: the body origin, except for a
// polygon, whose geom is centred on its vertices' mean. Why: ODE's dxConvex wants the origin
// inside the prism (each face's plane with the origin behind it), and says otherwise on stdout
// ("Plane 2 does not contain the origin"), while a body's origin may lie outside its polygon.
Vec2 geom_origin(const Shape& shape) {
  if (shape.kind != ShapeKind::kPolygon) return {};
  Vec2 sum;
  for (const Vec2& v : shape.vertices) sum = sum + v;
  return (1.0 / static_cast<double>(shape.vertices.size())) * sum;
}

// The geom of a 2D shape extruded by `depth` (see the header comment), in `space`, centred on
// geom_origin(shape); a polygon's vertex data is kept in `convex` (reserved: never moved).
dGeomID make_geom(const Shape& shape, dSpaceID space, double depth,
                  std::vector<ConvexData>& convex) {
  dGeomID geom = nullptr;
  switch (shape.kind) {
    case ShapeKind::kBox:
      geom = dCreateBox(space, 2 * shape.half_extents.x, 2 * shape.half_extents.y, depth);
      break;
    case ShapeKind::kCircle:
      geom = dCreateSphere(space, shape.radius);
      break;
    case ShapeKind::kCapsule:
      geom = dCreateCapsule(space, shape.radius, 2 * shape.half_length);
      break;
    case ShapeKind::kPolygon: {
      // The prism of the polygon between z = -depth/2 and +depth/2, counter-clockwise seen
      // from outside on every face.
      std::vector<Vec2> v = shape.vertices;
      const Vec2 origin = geom_origin(shape);
      for (Vec2& p : v) p = p - origin;
      double area2 = 0.0;
      for (std::size_t i = 0; i < v.size(); ++i) {
        const Vec2 a = v[i], b = v[(i + 1) % v.size()];
        area2 += a.x * b.y - b.x * a.y;
      }
      if (area2 < 0.0) std::reverse(v.begin(), v.end());
      const auto k = static_cast<unsigned int>(v.size());
      const double h = 0.5 * depth;
      ConvexData& c = convex.emplace_back();
      for (const Vec2& p : v) c.points.insert(c.points.end(), {p.x, p.y, h});   // 0..k-1
      for (const Vec2& p : v) c.points.insert(c.points.end(), {p.x, p.y, -h});  // k..2k-1
      c.planes.insert(c.planes.end(), {0, 0, 1, h});
      c.polygons.push_back(k);
      for (unsigned int i = 0; i < k; ++i) c.polygons.push_back(i);
      c.planes.insert(c.planes.end(), {0, 0, -1, h});
      c.polygons.push_back(k);
      for (unsigned int i = k; i-- > 0;) c.polygons.push_back(k + i);
      for (unsigned int i = 0; i < k; ++i) {
        const unsigned int j = (i + 1) % k;
        const Vec2 a = v[i], b = v[j];
        const double ex = b.x - a.x, ey = b.y - a.y;
        const double len = std::hypot(ex, ey);
        const double nx = ey / len, ny = -ex / len;  // outward for a counter-clockwise polygon
        c.planes.insert(c.planes.end(), {nx, ny, 0, nx * a.x + ny * a.y});
        c.polygons.insert(c.polygons.end(), {4u, i, k + i, k + j, j});
      }
      geom =
          dCreateConvex(space, c.planes.data(), k + 2, c.points.data(), 2 * k, c.polygons.data());
      break;
    }
  }
  return geom;
}

// Puts a static geom (no body) at a body pose of the description.
void place_geom(dGeomID geom, const Shape& shape, Vec2 position, double angle) {
  const Vec2 at = to_world(geom_origin(shape), position, angle);
  dGeomSetPosition(geom, at.x, at.y, 0);
  dMatrix3 r;
  dRFromAxisAndAngle(r, 0, 0, 1, angle);
  if (shape.kind == ShapeKind::kCapsule) {
    dMatrix3 along_x, turned;
    dRFromAxisAndAngle(along_x, 0, 1, 0, 0.5 * std::numbers::pi);  // ODE's capsule axis z -> x
    dMultiply0(turned, r, along_x, 3, 3, 3);
    dGeomSetRotation(geom, turned);
  } else {
    dGeomSetRotation(geom, r);
  }
}

class OdeBackend final : public PhysicsBackend {
 public:
  OdeBackend() = default;
  ~OdeBackend() override { release_world(); }
  OdeBackend(const OdeBackend&) = delete;
  OdeBackend& operator=(const OdeBackend&) = delete;

  double ode_hinge_angle(int joint) const {
    const JointRec& j = joints_.at(static_cast<std::size_t>(joint));
    if (j.joint == nullptr || j.slider != nullptr) return std::numeric_limits<double>::quiet_NaN();
    return j.sign * dJointGetHingeAngle(j.joint);
  }

 private:
  std::string_view DoName() const override { return "ode"; }
  Capabilities DoCapabilities() const override {
    return Capabilities{.foot_anchoring = true, .three_dimensional = true, .terrain = true};
  }

  void DoReset(const RobotDescription& robot, const WorldSettings& settings,
               std::span<const BodyState> initial) override;
  void DoReadJoints(std::span<JointState> out) const override;
  void DoStep(std::span<const double> torques, double dt) override;
  void DoReadState(State& out) const override;
  void DoSetExternalForce(int body, Vec2 force) override {
    BodyRec& b = bodies_[static_cast<std::size_t>(body)];
    b.force = force;
    b.pushed = force.x != 0.0 || force.y != 0.0;
  }
  void DoAddAnchor(int body, Vec2 ground_point) override;
  void DoRemoveAnchor(int body) override {
    anchors_[static_cast<std::size_t>(body)].active = false;
  }
  // The anchor row's force on the foot (body 1 of its contact joint) in the last step.
  double DoAnchorForce(int body) const override {
    return anchors_[static_cast<std::size_t>(body)].feedback.f1[0];
  }

  // Destroys the world, or buries it when an exception abandoned it.
  void release_world() {
    if (world_ != nullptr && world_->abandoned) bury(std::move(world_));
    world_.reset();
  }
  void build_body(const BodyDesc& desc, BodyRec& rec, int index, double depth);
  void build_joint(const JointDesc& desc, JointRec& rec);
  void set_body_state(BodyRec& rec, const BodyState& s);
  void hold_to_plane(BodyRec& rec);
  void build_slider(const JointDesc& desc, JointRec& rec, dBodyID parent, dBodyID child);
  void engage_stops_early(JointRec& rec, double dt);
  void set_stops(const JointRec& rec, double lo, double hi);
  PlanarFrame com_frame(int body) const;
  double body_angle(int body) const;
  double body_omega(int body) const;

  static void near_callback(void* data, dGeomID o1, dGeomID o2);
  static void near_bodies_callback(void* data, dGeomID o1, dGeomID o2);
  void collide(dGeomID robot_geom);
  void collide_bodies(dGeomID o1, dGeomID o2);
  // dCollide of o1 with o2 into the contact group, attached to the bodies of `rec`'s index
  // and `other` (-1: the ground), recorded in `pool`.
  void make_contacts(dGeomID o1, dGeomID o2, int body, int other, const dSurfaceParameters& surface,
                     ContactPool& pool);
  Vec2 pin_position(const BodyRec& b, const AnchorRec& a) const;
  void make_anchor_rows(double dt);
  void update_anchor_references();

  std::unique_ptr<OdeWorld> world_;
  std::vector<BodyRec> bodies_;
  std::vector<JointRec> joints_;
  std::vector<AnchorRec> anchors_;  // one per body
  double anchor_max_force_ = 0.0;
  std::vector<ConvexData> convex_;  // reserved once per episode, never reallocated
  ContactPool ground_contacts_;     // with the ground
  ContactPool body_contacts_;       // between bodies
  std::unique_ptr<BodyCollisions> collisions_;
  OdeOptions options_;
  double restitution_threshold_ = 0.0;
  std::array<dContact, kMaxContactsPerGeom> scratch_{};
  bool quickstep_ = false;
  unsigned long seed_ = kEpisodeSeed;  // this world's quickstep seed
};

void OdeBackend::DoReset(const RobotDescription& robot, const WorldSettings& settings,
                         std::span<const BodyState> initial) {
  ensure_ode_thread();
  // Checked before any ODE object is made, so that a bad input never leaves half a world.
  release_world();  // the previous episode's world goes first
  auto w = std::make_unique<OdeWorld>();
  w->world = dWorldCreate();
  w->threading = dThreadingAllocateSelfThreadedImplementation();
  if (w->threading == nullptr) throw SimulationError("backend ode: no threading object");
  dWorldSetStepThreadingImplementation(w->world, dThreadingImplementationGetFunctions(w->threading),
                                       w->threading);
  w->space = dSimpleSpaceCreate(nullptr);
  w->fixed = dSimpleSpaceCreate(nullptr);
  w->contacts = dJointGroupCreate(0);
  // The ground: the plane y = ground_height, normal +y; on a terrain, a heightfield.
  if (settings.terrain.flat()) {
    w->ground = dCreatePlane(nullptr, 0, 1, 0, settings.ground_height);
  } else {
    build_terrain_ground(*w, settings);
  }
  dWorldSetGravity(w->world, settings.gravity.x, settings.gravity.y, 0);
  options_ = engine_options(ode_option_schema(), settings);
  const OdeOptions& options = options_;
  restitution_threshold_ = settings.restitution_threshold;
  collisions_ = std::make_unique<BodyCollisions>(robot);
  dWorldSetContactSurfaceLayer(w->world, options.surface_layer);
  dWorldSetContactMaxCorrectingVel(w->world, options.max_correcting_velocity);
  dWorldSetQuickStepNumIterations(w->world, options.quickstep_iterations);
  dWorldSetAutoDisableFlag(w->world, 0);
  world_ = std::move(w);

  quickstep_ = options.solver == OdeStepper::kQuickStep;
  seed_ = kEpisodeSeed;
  anchor_max_force_ = settings.anchoring.max_force;

  const std::size_t n = robot.bodies.size();
  bodies_.assign(n, BodyRec{});
  anchors_.assign(n, AnchorRec{});  // the old world's anchors went with its contact group
  convex_.clear();
  convex_.reserve(n);
  int moving = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const BodyDesc& desc = robot.bodies[i];
    BodyRec& rec = bodies_[i];
    rec.surface =
        surface_of(ground_contact(desc, settings), options, settings.restitution_threshold);
    build_body(desc, rec, static_cast<int>(i), settings.slab_depth);
    if (rec.body != nullptr) ++moving;
  }

  joints_.assign(robot.joints.size(), JointRec{});
  for (std::size_t j = 0; j < robot.joints.size(); ++j) build_joint(robot.joints[j], joints_[j]);

  // A fixed body stays where the description puts it; `initial` moves only moving bodies.
  // Joints are made in the description's pose (ODE measures hinge angles from the pose at
  // attach time); only then are the bodies moved to the initial pose, if one is given.
  if (!initial.empty()) {
    for (std::size_t i = 0; i < n; ++i) {
      if (bodies_[i].body != nullptr) set_body_state(bodies_[i], initial[i]);
    }
  }

  ground_contacts_.assign(static_cast<std::size_t>(moving) * kMaxContactsPerGeom);
  body_contacts_.assign(collisions_->pairs().size() * kMaxContactsPerGeom);
}

void OdeBackend::build_body(const BodyDesc& desc, BodyRec& rec, int index, double depth) {
  rec.center = desc.mass.center;
  rec.angle = desc.angle;
  rec.fixed_position = desc.position;
  OdeWorld& w = *world_;
  if (desc.fixed) {
    // A static geom (no body) where the description puts it, for moving bodies to meet.
    dGeomID geom = make_geom(desc.shape, w.fixed, depth, convex_);
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::intptr_t>(index)));
    place_geom(geom, desc.shape, desc.position, desc.angle);
    return;
  }
  rec.body = dBodyCreate(w.world);

  const double m = desc.mass.mass;
  const double izz = desc.mass.inertia;
  const double out_of_plane = 0.5 * izz + m * depth * depth / 12.0;
  dMass mass;
  dMassSetParameters(&mass, m, 0, 0, 0, out_of_plane, out_of_plane, izz, 0, 0, 0);
  dBodySetMass(rec.body, &mass);
  // Rotate by exactly omega dt per step (about z, all there is after the correction), as a 2D
  // engine does; ODE's default first-order quaternion update lags by (omega dt)^2 / 12.
  dBodySetFiniteRotationMode(rec.body, 1);

  // The ODE body's origin is the centre of mass; place it from the description's pose.
  const Vec2 com = to_world(desc.mass.center, desc.position, desc.angle);
  dBodySetPosition(rec.body, com.x, com.y, 0);
  const dQuaternion q = {std::cos(0.5 * desc.angle), 0, 0, std::sin(0.5 * desc.angle)};
  dBodySetQuaternion(rec.body, q);

  const Shape& shape = desc.shape;
  dGeomID geom = make_geom(shape, w.space, depth, convex_);
  dGeomSetBody(geom, rec.body);
  dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::intptr_t>(index)));
  // The geom is centred on geom_origin in the description's body frame, whose origin is -center
  // from the centre of mass.
  const Vec2 offset = geom_origin(shape) - desc.mass.center;
  dGeomSetOffsetPosition(geom, offset.x, offset.y, 0);
  if (shape.kind == ShapeKind::kCapsule) {
    dMatrix3 r;
    dRFromAxisAndAngle(r, 0, 1, 0, 0.5 * std::numbers::pi);  // ODE's capsule axis z -> x
    dGeomSetOffsetRotation(geom, r);
  }

  dJointID plane = dJointCreatePlane2D(w.world, nullptr);
  dJointAttach(plane, rec.body, nullptr);
}

void OdeBackend::build_joint(const JointDesc& desc, JointRec& rec) {
  rec.parent = desc.parent;
  rec.child = desc.child;
  rec.reference = desc.reference_angle;
  dBodyID parent =
      desc.parent == kGround ? nullptr : bodies_[static_cast<std::size_t>(desc.parent)].body;
  dBodyID child = bodies_[static_cast<std::size_t>(desc.child)].body;
  if (parent == nullptr && child == nullptr) return;

  if (desc.prismatic()) return build_slider(desc, rec, parent, child);
  // ODE's hinge angle is body 1's rotation minus body 2's, and dJointAddHingeTorque(+t) turns
  // body 1 counter-clockwise and body 2 clockwise (measured; tests/physics/ode_test.cc). So a
  // hinge is attached as (child, parent), the ground being 0. A fixed child is not attached as
  // (0, parent): ODE would swap the bodies and negate the angle it reports but not the one its
  // stops act on; it is attached as (parent, 0), with stops and torque negated instead.
  dJointID h = dJointCreateHinge(world_->world, nullptr);
  if (child != nullptr) {
    dJointAttach(h, child, parent);
    rec.sign = 1.0;
  } else {
    dJointAttach(h, parent, nullptr);
    rec.sign = -1.0;
  }
  dJointSetHingeAnchor(h, desc.anchor.x, desc.anchor.y, 0);
  dJointSetHingeAxis(h, 0, 0, 1);  // ODE takes the hinge angle's zero from this moment
  if (desc.limited) {
    rec.limited = true;
    rec.lo = rec.sign > 0 ? desc.lower : -desc.upper;
    rec.hi = rec.sign > 0 ? desc.upper : -desc.lower;
    dJointSetHingeParam(h, dParamLoStop, rec.lo);
    dJointSetHingeParam(h, dParamHiStop, rec.hi);
  }
  rec.joint = h;
}

// A slider attached as (child, parent), as the hinges are: dJointAddSliderForce(+f) then pushes
// the child along +axis and the parent back, and ODE's slider position, which its stops act
// on, is the child's relative to the parent (a fixed child: (parent, 0), negated). The axis is
// set in the description's pose, where ODE takes the position's zero.
void OdeBackend::build_slider(const JointDesc& desc, JointRec& rec, dBodyID parent, dBodyID child) {
  dJointID s = dJointCreateSlider(world_->world, nullptr);
  if (child != nullptr) {
    dJointAttach(s, child, parent);
    rec.sign = 1.0;
  } else {
    dJointAttach(s, parent, nullptr);
    rec.sign = -1.0;
  }
  const double parent_angle =
      desc.parent == kGround ? 0.0 : bodies_[static_cast<std::size_t>(desc.parent)].angle;
  const Vec2 axis = rotate(desc.axis, parent_angle);
  dJointSetSliderAxis(s, axis.x, axis.y, 0);
  if (desc.limited) {
    rec.limited = true;
    rec.lo = rec.sign > 0 ? desc.lower : -desc.upper;
    rec.hi = rec.sign > 0 ? desc.upper : -desc.lower;
    dJointSetSliderParam(s, dParamLoStop, rec.lo);
    dJointSetSliderParam(s, dParamHiStop, rec.hi);
  }
  rec.slider = &desc;
  rec.parent_anchor =
      desc.parent == kGround
          ? desc.local_anchor_parent
          : desc.local_anchor_parent - bodies_[static_cast<std::size_t>(desc.parent)].center;
  rec.child_anchor = desc.local_anchor_child - bodies_[static_cast<std::size_t>(desc.child)].center;
  rec.joint = s;
}

void OdeBackend::set_body_state(BodyRec& rec, const BodyState& s) {
  const Vec2 arm = rotate(rec.center, s.angle);  // body origin -> centre of mass
  dBodySetPosition(rec.body, s.x + arm.x, s.y + arm.y, 0);
  const dQuaternion q = {std::cos(0.5 * s.angle), 0, 0, std::sin(0.5 * s.angle)};
  dBodySetQuaternion(rec.body, q);
  dBodySetLinearVel(rec.body, s.vx - s.omega * arm.y, s.vy + s.omega * arm.x, 0);
  dBodySetAngularVel(rec.body, 0, 0, s.omega);
  rec.angle = s.angle;
  rec.z = 0.0;
  rec.tilt = 0.0;
}

void OdeBackend::near_callback(void* data, dGeomID o1, dGeomID o2) {
  OdeBackend& self = *static_cast<OdeBackend*>(data);
  self.collide(o1 == self.world_->ground ? o2 : o1);
}

void OdeBackend::near_bodies_callback(void* data, dGeomID o1, dGeomID o2) {
  static_cast<OdeBackend*>(data)->collide_bodies(o1, o2);
}

int body_of_geom(dGeomID geom) {
  return static_cast<int>(reinterpret_cast<std::intptr_t>(dGeomGetData(geom)));
}

void OdeBackend::collide(dGeomID robot_geom) {
  const int index = body_of_geom(robot_geom);
  const BodyRec& rec = bodies_[static_cast<std::size_t>(index)];
  make_contacts(robot_geom, world_->ground, index, -1, rec.surface, ground_contacts_);
}

void OdeBackend::collide_bodies(dGeomID o1, dGeomID o2) {
  const int a = body_of_geom(o1), b = body_of_geom(o2);
  if (!collisions_->collide(a, b)) return;
  dSurfaceParameters surface = surface_of(collisions_->mix(a, b), options_, restitution_threshold_);
  // No friction row along z (mu2 = 0: ODE then makes none): both bodies' Plane2D rows already
  // hold z, and the redundant row made dWorldStep's LCP singular in a stack (three boxes built
  // touching: "LCP internal error, s <= 0" and the stack blown metres apart).
  surface.mode |= dContactMu2;
  surface.mu2 = 0;
  // The moving body first: ODE's normal then points into it, as with the ground.
  if (bodies_[static_cast<std::size_t>(a)].body == nullptr) {
    make_contacts(o2, o1, b, a, surface, body_contacts_);
  } else {
    make_contacts(o1, o2, a, b, surface, body_contacts_);
  }
}

void OdeBackend::make_contacts(dGeomID o1, dGeomID o2, int body, int other,
                               const dSurfaceParameters& surface, ContactPool& pool) {
  const int n = dCollide(o1, o2, kMaxContactsPerGeom, &scratch_[0].geom, sizeof(dContact));
  dBodyID body2 = other < 0 ? nullptr : bodies_[static_cast<std::size_t>(other)].body;
  for (int i = 0; i < n; ++i) {
    if (pool.full()) return;
    dContact& c = scratch_[static_cast<std::size_t>(i)];
    c.surface = surface;
    // Friction direction 1 in the plane of motion, so that direction 2 is z.
    const double tx = c.geom.normal[1], ty = -c.geom.normal[0];
    const double tlen = std::hypot(tx, ty);
    if (tlen > 1e-9) {
      c.fdir1[0] = tx / tlen;
      c.fdir1[1] = ty / tlen;
      c.fdir1[2] = 0;
    } else {
      c.surface.mode &= ~dContactFDir1;
    }
    dJointID joint = dJointCreateContact(world_->world, world_->contacts, &c);
    dJointAttach(joint, bodies_[static_cast<std::size_t>(body)].body, body2);
    ContactRec& out = pool.contacts[static_cast<std::size_t>(pool.count)];
    out.body = body;
    out.other = other;
    out.point = {c.geom.pos[0], c.geom.pos[1]};
    for (int k = 0; k < 3; ++k) out.normal[k] = c.geom.normal[k];
    out.feedback = &pool.feedback[static_cast<std::size_t>(pool.count)];
    dJointSetFeedback(joint, out.feedback);
    ++pool.count;
  }
}

void OdeBackend::DoStep(std::span<const double> torques, double dt) {
  ensure_ode_thread();
  OdeWorld& w = *world_;
  if (w.abandoned) {
    throw SimulationError("backend ode: an ODE error ended the last step; reset the world first");
  }
  const AbandonOnThrow guard(w);
  dJointGroupEmpty(w.contacts);
  ground_contacts_.count = 0;
  body_contacts_.count = 0;
  dSpaceCollide2(reinterpret_cast<dGeomID>(w.space), w.ground, this, &near_callback);
  if (!collisions_->pairs().empty()) {
    dSpaceCollide(w.space, this, &near_bodies_callback);
    dSpaceCollide2(reinterpret_cast<dGeomID>(w.space), reinterpret_cast<dGeomID>(w.fixed), this,
                   &near_bodies_callback);
  }
  make_anchor_rows(dt);

  for (std::size_t j = 0; j < joints_.size(); ++j) {
    JointRec& rec = joints_[j];
    if (rec.joint == nullptr) continue;
    if (rec.slider != nullptr) {
      dJointAddSliderForce(rec.joint, rec.sign * torques[j]);
    } else {
      dJointAddHingeTorque(rec.joint, rec.sign * torques[j]);
    }
    if (rec.limited) engage_stops_early(rec, dt);
  }
  for (const BodyRec& b : bodies_) {
    if (b.pushed && b.body != nullptr) dBodyAddForce(b.body, b.force.x, b.force.y, 0);
  }

  int ok = 0;
  if (quickstep_) {
    std::lock_guard<std::mutex> lock(quickstep_seed_mutex());
    dRandSetSeed(seed_);
    ok = dWorldQuickStep(w.world, dt);
    seed_ = dRandGetSeed();
  } else {
    ok = dWorldStep(w.world, dt);
  }
  if (ok == 0) throw SimulationError("backend ode: the step failed (ODE ran out of memory)");

  for (BodyRec& b : bodies_) {
    if (b.body != nullptr) hold_to_plane(b);
  }
  update_anchor_references();
  for (JointRec& rec : joints_) {
    if (rec.early) {
      set_stops(rec, rec.lo, rec.hi);
      rec.early = false;
    }
  }
}

void OdeBackend::DoAddAnchor(int body, Vec2 ground_point) {
  const BodyRec& b = bodies_[static_cast<std::size_t>(body)];
  AnchorRec& a = anchors_[static_cast<std::size_t>(body)];
  const dReal* p = dBodyGetPosition(b.body);
  const dReal* r = dBodyGetRotation(b.body);  // a pure z rotation after hold_to_plane
  const double dx = ground_point.x - p[0], dy = ground_point.y - p[1];
  a.pin = {r[0] * dx + r[4] * dy, r[1] * dx + r[5] * dy};  // R^T (point - centre of mass)
  a.x_ref = ground_point.x;
  a.feedback = dJointFeedback{};
  a.active = true;
}

Vec2 OdeBackend::pin_position(const BodyRec& b, const AnchorRec& a) const {
  const dReal* p = dBodyGetPosition(b.body);
  const dReal* r = dBodyGetRotation(b.body);
  return {p[0] + r[0] * a.pin.x + r[1] * a.pin.y, p[1] + r[4] * a.pin.x + r[5] * a.pin.y};
}

// One contact joint per anchor, for this step only (see the header comment).
void OdeBackend::make_anchor_rows(double dt) {
  for (std::size_t i = 0; i < anchors_.size(); ++i) {
    AnchorRec& a = anchors_[i];
    if (!a.active) continue;
    const BodyRec& b = bodies_[i];
    const Vec2 pin = pin_position(b, a);
    dContact c{};
    c.surface.mode = dContactAxisDep | dContactFDir1 | dContactMotion1 | dContactMotionN;
    c.surface.mu = ode_real(anchor_max_force_);  // a force bound: no dContactApprox1
    c.surface.mu2 = 0;                           // no second friction row
    c.surface.motion1 = -kAnchorErp * (pin.x - a.x_ref) / dt;
    c.surface.motionN = -kInertNormalVelocity;
    c.geom.pos[0] = pin.x;
    c.geom.pos[1] = pin.y;
    c.geom.pos[2] = dBodyGetPosition(b.body)[2];
    c.geom.normal[1] = 1;
    c.geom.depth = 0;
    c.fdir1[0] = 1;
    dJointID joint = dJointCreateContact(world_->world, world_->contacts, &c);
    dJointAttach(joint, b.body, nullptr);
    dJointSetFeedback(joint, &a.feedback);
  }
}

// A force-limited anchor whose row reached its bound in this step gave way: it holds the pin
// where it is now.
void OdeBackend::update_anchor_references() {
  if (std::isinf(anchor_max_force_)) return;
  for (std::size_t i = 0; i < anchors_.size(); ++i) {
    AnchorRec& a = anchors_[i];
    if (!a.active) continue;
    if (anchor_gave_way(a.feedback.f1[0], anchor_max_force_)) {
      a.x_ref = pin_position(bodies_[i], a).x;
    }
  }
}

// ODE's stop engages only once the joint is past it, so a joint that reaches its stop fast
// overshoots by up to rate dt in that step (0.074 rad measured: a 0.8 m rod under 300 N m
// at 1/480 s). When the joint would pass a stop within this step, the stop is moved to the
// current angle for this step only: it engages now and ends the motion towards it, short of
// the stop by less than rate dt; the next steps close the rest. Inelastic, like ODE's stop
// with no bounce. Tuned on tests/physics/conformance_test.cc::JointLimitsHold; held out:
// JointLimitsHoldHeldOut (5.8e-3 rad). Where a step's torque alone moves the joint far
// (torque dt^2 / I = 0.39 rad) the stop is passed by 0.53 rad.
void OdeBackend::engage_stops_early(JointRec& rec, double dt) {
  const bool slider = rec.slider != nullptr;
  const double at = slider ? dJointGetSliderPosition(rec.joint) : dJointGetHingeAngle(rec.joint);
  const double rate =
      slider ? dJointGetSliderPositionRate(rec.joint) : dJointGetHingeAngleRate(rec.joint);
  switch (stop_reached_within_step(at, rate, dt, rec.lo, rec.hi)) {
    case StopToEngage::kUpper:
      set_stops(rec, rec.lo, at);
      rec.early = true;
      break;
    case StopToEngage::kLower:
      set_stops(rec, at, rec.hi);
      rec.early = true;
      break;
    case StopToEngage::kNone:
      break;
  }
}

void OdeBackend::set_stops(const JointRec& rec, double lo, double hi) {
  if (rec.slider != nullptr) {
    dJointSetSliderParam(rec.joint, dParamLoStop, lo);
    dJointSetSliderParam(rec.joint, dParamHiStop, hi);
  } else {
    dJointSetHingeParam(rec.joint, dParamLoStop, lo);
    dJointSetHingeParam(rec.joint, dParamHiStop, hi);
  }
}

// A body as a PlanarFrame at its centre of mass (the ground, kGround: zeros).
PlanarFrame OdeBackend::com_frame(int body) const {
  PlanarFrame f;
  if (body == kGround) return f;
  const BodyRec& rec = bodies_[static_cast<std::size_t>(body)];
  f.angle = rec.angle;
  if (rec.body == nullptr) {
    f.position = to_world(rec.center, rec.fixed_position, rec.angle);
    return f;
  }
  const dReal* p = dBodyGetPosition(rec.body);
  const dReal* v = dBodyGetLinearVel(rec.body);
  f.position = {p[0], p[1]};
  f.velocity = {v[0], v[1]};
  f.omega = dBodyGetAngularVel(rec.body)[2];
  return f;
}

void OdeBackend::hold_to_plane(BodyRec& rec) {
  // What leaked in this step, measured before the correction.
  const dReal* p = dBodyGetPosition(rec.body);
  const dReal* r = dBodyGetRotation(rec.body);  // row-major 3x4
  rec.z = p[2] - r[8] * rec.center.x - r[9] * rec.center.y;
  rec.tilt = std::atan2(std::hypot(r[2], r[6]), r[10]);
  // demo_plane2d's correction: keep only the rotation about z, and only the spin about z.
  const dReal* q = dBodyGetQuaternion(rec.body);  // w, x, y, z
  const double len = std::hypot(q[0], q[3]);
  if (len > 0.0) {
    const dQuaternion flat = {q[0] / len, 0, 0, q[3] / len};
    dBodySetQuaternion(rec.body, flat);
    const double wrapped = 2.0 * std::atan2(flat[3], flat[0]);
    rec.angle = unwrap_angle(rec.angle, wrapped);
  }
  const dReal* omega = dBodyGetAngularVel(rec.body);
  dBodySetAngularVel(rec.body, 0, 0, omega[2]);
}

double OdeBackend::body_angle(int body) const {
  return body == kGround ? 0.0 : bodies_[static_cast<std::size_t>(body)].angle;
}

double OdeBackend::body_omega(int body) const {
  if (body == kGround) return 0.0;
  const BodyRec& b = bodies_[static_cast<std::size_t>(body)];
  return b.body == nullptr ? 0.0 : dBodyGetAngularVel(b.body)[2];
}

void OdeBackend::DoReadJoints(std::span<JointState> out) const {
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const JointRec& rec = joints_[j];
    if (rec.slider != nullptr) {
      out[j] = prismatic_state(*rec.slider, com_frame(rec.parent), rec.parent_anchor,
                               com_frame(rec.child), rec.child_anchor);
      continue;
    }
    out[j].angle = body_angle(rec.child) - body_angle(rec.parent) - rec.reference;
    out[j].rate = body_omega(rec.child) - body_omega(rec.parent);
  }
}

void OdeBackend::DoReadState(State& out) const {
  out.bodies.resize(bodies_.size());
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const BodyRec& rec = bodies_[i];
    BodyState& s = out.bodies[i];
    if (rec.body == nullptr) {
      s = BodyState{};
      s.x = rec.fixed_position.x;
      s.y = rec.fixed_position.y;
      s.angle = rec.angle;
      continue;
    }
    const dReal* p = dBodyGetPosition(rec.body);
    const dReal* r = dBodyGetRotation(rec.body);
    const dReal* v = dBodyGetLinearVel(rec.body);
    const dReal* w = dBodyGetAngularVel(rec.body);
    // The arm from the body origin to the centre of mass, in the world (a pure z rotation
    // after hold_to_plane).
    const double ax = r[0] * rec.center.x + r[1] * rec.center.y;
    const double ay = r[4] * rec.center.x + r[5] * rec.center.y;
    s.x = p[0] - ax;
    s.y = p[1] - ay;
    s.angle = rec.angle;
    s.omega = w[2];
    s.vx = v[0] + w[2] * ay;  // v_origin = v_com + omega x (origin - com)
    s.vy = v[1] - w[2] * ax;
    s.z = rec.z;
    s.tilt = rec.tilt;
  }
  out.joints.resize(joints_.size());
  DoReadJoints(out.joints);
  out.contacts.resize(static_cast<std::size_t>(ground_contacts_.count));
  for (int i = 0; i < ground_contacts_.count; ++i) {
    const ContactRec& c = ground_contacts_.contacts[static_cast<std::size_t>(i)];
    ContactPoint& o = out.contacts[static_cast<std::size_t>(i)];
    o.body = c.body;
    o.point = c.point;
    o.normal_force = normal_force(c);
  }
  out.body_contacts.resize(static_cast<std::size_t>(body_contacts_.count));
  for (int i = 0; i < body_contacts_.count; ++i) {
    const ContactRec& c = body_contacts_.contacts[static_cast<std::size_t>(i)];
    BodyContact& o = out.body_contacts[static_cast<std::size_t>(i)];
    o.body_a = std::min(c.body, c.other);
    o.body_b = std::max(c.body, c.other);
    o.point = c.point;
    o.normal_force = normal_force(c);
  }
}

}  // namespace

std::unique_ptr<PhysicsBackend> make_ode_backend() {
  return std::make_unique<OdeBackend>();
}

namespace ode_testing {

std::uint64_t global_random_seed() {
  ensure_ode_thread();
  return dRandGetSeed();
}

void set_global_random_seed(std::uint64_t seed) {
  ensure_ode_thread();
  dRandSetSeed(static_cast<unsigned long>(seed));
}

double hinge_angle(const PhysicsBackend& backend, int joint) {
  const auto* ode = dynamic_cast<const OdeBackend*>(&backend);
  if (ode == nullptr) {
    throw SimulationError("ode_testing::hinge_angle: backend " + std::string(backend.name()) +
                          " is not ode");
  }
  return ode->ode_hinge_angle(joint);
}

}  // namespace ode_testing

}  // namespace gaitlab
