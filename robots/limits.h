// What every engine can take: the one set of limits a robot description is held to, by the
// loader (each problem at its key's position in the file) and, before any engine sees a
// description, by physics/ (validate_for_engines, physics/engine_limits.h), since a description
// built in code skips the loader. Each limit is chosen physically, well inside what the four
// engines need; robots/FORMAT.md gives the engine reason of each in one line.
#pragma once

#include <cstddef>
#include <span>
#include <string>

#include "robots/description.h"

namespace gaitlab {

// A closed range of a quantity, with its name and unit for messages.
struct Bounds {
  double lo;
  double hi;
  const char* what;  // "a mass"
  const char* unit;  // "kg"
};

// ODE aborts (dxNormalize4) on bodies of 1e-8 kg and less; Box2D keeps masses as float.
inline constexpr Bounds kMassBounds{1e-6, 1e6, "a mass", "kg"};
// Sizes, radii, capsule lengths and a polygon's reach from its body origin.
inline constexpr Bounds kLengthBounds{1e-4, 1e3, "a length", "m"};
// Positions and joint anchors: Box2D holds them as float, 1 mm resolution at 1e4 m.
inline constexpr double kMaxDistance = 1e4;  // m from the origin
// Follows from the mass and length bounds (a 1e-6 kg disc of 1e-4 m has 5e-15 kg m^2), checked
// for descriptions built in code: Box2D's float inertia must not underflow or overflow.
inline constexpr Bounds kInertiaBounds{1e-18, 1e13, "a moment of inertia", "kg m^2"};
// Box2D gets a body's inertia about its origin, I + m |c|^2, as float and subtracts m |c|^2
// again (b2Body::SetMassData, which asserts the rest is > 0): the centre of mass may lie at most
// this many radii of gyration from the body origin, so that float keeps I to 3 digits.
inline constexpr double kMaxCenterOffset = 100.0;
// Box2D welds polygon points closer than b2_linearSlop (0.005 m) and asserts on the rest;
// its b2PolygonShape::ComputeCentroid asserts an area above float epsilon (1.2e-7 m^2).
inline constexpr double kMinPolygonEdge = 0.005;  // m
inline constexpr double kMinPolygonArea = 1e-6;   // m^2
// MuJoCo is given every pair of bodies that collide (up to n^2 / 2) and room for their contacts.
inline constexpr std::size_t kMaxBodies = 64;
// Friction beyond this is given as inf (each engine's largest); a finite 1e300 overflows float.
inline constexpr double kMaxFriction = 1e3;
inline constexpr Bounds kStiffnessBounds{0.0, 1e7, "a spring constant", "N m/rad"};
inline constexpr Bounds kTorqueBounds{0.0, 1e6, "a torque", "N m"};
// A prismatic joint's spring and damper and its force: the same engine reasons as a revolute
// joint's (k dt^2 / m, forces as float in Box2D).
inline constexpr Bounds kLinearStiffnessBounds{0.0, 1e7, "a spring constant", "N/m"};
inline constexpr Bounds kLinearDampingBounds{0.0, 1e6, "a damping", "N s/m"};
inline constexpr Bounds kForceBounds{0.0, 1e6, "a force", "N"};
// A prismatic joint's travel (limits, rest position): as the lengths.
inline constexpr double kMaxTravel = 1e3;  // m
inline constexpr Bounds kRestitutionBounds{0.0, 1.0, "a restitution", "(1: elastic)"};
// Angles: Box2D keeps them as float; a full turn is what any pose needs.
inline constexpr double kMaxAngle = 2.0 * 3.14159265358979323846;  // rad
inline constexpr double kMaxAngleDegrees = 360.0;

// The world (physics/settings.h: world_schema and validate_for_engines).
// 100 g: beyond it no walker stands, and every engine's contact solver loses its footing.
inline constexpr double kMaxGravity = 1e3;  // m/s^2, the vector's length
// A physics substep, control_dt / substeps: below 1e-6 s float time and positions stop moving
// (Box2D), above 0.1 s no contact solver keeps a body on the ground.
inline constexpr Bounds kPhysicsDtBounds{1e-6, 0.1, "a physics timestep", "s"};
inline constexpr Bounds kGroundHeightBounds{-kMaxDistance, kMaxDistance, "a height", "m"};
inline constexpr Bounds kSlabDepthBounds{1e-4, 1e3, "a depth", "m"};
inline constexpr Bounds kDampingBounds{0.0, 1e6, "a damping", "N m s/rad"};
inline constexpr Bounds kSpeedThresholdBounds{0.0, 1e3, "a speed", "m/s"};
inline constexpr Bounds kAnchorDistanceBounds{0.0, 1e3, "a distance", "m"};
inline constexpr double kMaxAnchorForce = 1e9;  // N; inf: no limit

// "" when lo <= v <= hi, else "expected WHAT from LO to HI UNIT, got V".
std::string out_of_bounds(double v, const Bounds& bounds);
// "" when the point is within kMaxDistance of the origin, else why not.
std::string distance_problem(Vec2 point);
// A friction coefficient: from 0 to kMaxFriction, or inf ("infinite" friction); never nan.
std::string friction_problem(double friction);
// "" when `vertices` (either winding) are 3 to 8 points of a strictly convex polygon with edges
// of at least kMinPolygonEdge, an area of at least kMinPolygonArea and every point within
// kLengthBounds.hi of the body origin; else what is wrong.
std::string polygon_problem(std::span<const Vec2> vertices);
// "" when the shape's sizes are within kLengthBounds (a polygon: polygon_problem), else why not.
std::string shape_problem(const Shape& shape);
// "" when a moving body's mass, inertia and centre of mass are what every engine can take.
std::string mass_properties_problem(const MassProperties& mass);

}  // namespace gaitlab
