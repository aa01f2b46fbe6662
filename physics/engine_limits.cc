#include "physics/engine_limits.h"

#include <cmath>
#include <string>

#include "physics/error.h"
#include "robots/limits.h"
#include "util/format.h"

namespace gaitlab {
namespace {

[[noreturn]] void fail(const std::string& context, const std::string& why) {
  throw SimulationError(context + ": " + why);
}

void check(const std::string& context, const char* key, const std::string& why) {
  if (!why.empty()) fail(context, std::string(key) + ": " + why);
}

std::string angle_problem(double a, double max) {
  if (std::abs(a) <= max) return "";
  return "expected an angle within " + format_double(max) + " rad in size, got " + format_double(a);
}

void check_body(const BodyDesc& b) {
  const std::string context = "body " + quote_for_message(b.name);
  if (const std::string why = shape_problem(b.shape); !why.empty()) {
    fail(context, (b.shape.kind == ShapeKind::kPolygon ? "vertices: " : "") + why);
  }
  check(context, "position", distance_problem(b.position));
  check(context, "angle", angle_problem(b.angle, kMaxAngle));
  if (!b.fixed) {
    if (const std::string why = mass_properties_problem(b.mass); !why.empty()) fail(context, why);
  }
  check(context, "friction", friction_problem(b.friction));
  check(context, "restitution", out_of_bounds(b.restitution, kRestitutionBounds));
}

std::string travel_problem(double x) {
  if (std::abs(x) <= kMaxTravel) return "";
  return "expected a position within " + format_double(kMaxTravel) + " m in size, got " +
         format_double(x);
}

// A prismatic joint: a unit axis, limits and rest in metres, its spring, damper and force.
void check_prismatic(const std::string& context, const JointDesc& j) {
  if (!(std::abs(std::hypot(j.axis.x, j.axis.y) - 1.0) <= 1e-9)) {
    fail(context, "axis: expected a unit vector, got [" + format_double(j.axis.x) + ", " +
                      format_double(j.axis.y) + "]");
  }
  if (j.limited) {
    check(context, "limits", travel_problem(j.lower));
    check(context, "limits", travel_problem(j.upper));
    if (!(j.lower <= j.upper)) {
      fail(context,
           "limits: lower " + format_double(j.lower) + " is above upper " + format_double(j.upper));
    }
  }
  check(context, "rest", travel_problem(j.rest));
  check(context, "stiffness", out_of_bounds(j.stiffness, kLinearStiffnessBounds));
  check(context, "damping", out_of_bounds(j.damping, kLinearDampingBounds));
  check(context, "max_stiffness", out_of_bounds(j.max_stiffness, kLinearStiffnessBounds));
  check(context, "max_force", out_of_bounds(j.max_torque, kForceBounds));
}

void check_mirror(const RobotDescription& robot, const std::string& context, const JointDesc& j);

void check_joint(const RobotDescription& robot, const JointDesc& j) {
  const std::string context = "joint " + quote_for_message(j.name);
  const int n = static_cast<int>(robot.bodies.size());
  if (j.parent < kGround || j.parent >= n || j.child < 0 || j.child >= n || j.child == j.parent) {
    fail(context, "parent " + std::to_string(j.parent) + " and child " + std::to_string(j.child) +
                      " are not two of the robot's " + std::to_string(n) + " bodies (or ground)");
  }
  check(context, "anchor", distance_problem(j.anchor));
  // The frames follow from the anchor and the bodies' poses, so they are at most twice as far.
  for (const Vec2 local : {j.local_anchor_parent, j.local_anchor_child}) {
    if (!(std::hypot(local.x, local.y) <= 2.0 * kMaxDistance)) {
      fail(context, "its anchor in a body's frame is not within " +
                        format_double(2.0 * kMaxDistance) + " m of the body origin");
    }
  }
  check(context, "reference angle", angle_problem(j.reference_angle, 2.0 * kMaxAngle));
  if (j.prismatic()) {
    check_prismatic(context, j);
    return check_mirror(robot, context, j);
  }
  if (j.limited) {
    check(context, "limits", angle_problem(j.lower, kMaxAngle));
    check(context, "limits", angle_problem(j.upper, kMaxAngle));
    if (!(j.lower <= j.upper)) {
      fail(context,
           "limits: lower " + format_double(j.lower) + " is above upper " + format_double(j.upper));
    }
  }
  check(context, "max_stiffness", out_of_bounds(j.max_stiffness, kStiffnessBounds));
  check(context, "max_torque", out_of_bounds(j.max_torque, kTorqueBounds));
  check_mirror(robot, context, j);
}

void check_mirror(const RobotDescription& robot, const std::string& context, const JointDesc& j) {
  if (j.mirror < -1 || j.mirror >= static_cast<int>(robot.joints.size())) {
    fail(context, "mirror " + std::to_string(j.mirror) + " is not a joint");
  }
}

void check_world(const WorldSettings& w) {
  const std::string context = "world";
  const double g = std::hypot(w.gravity.x, w.gravity.y);
  if (!(g <= kMaxGravity)) {
    fail(context, "gravity: expected a length of at most " + format_double(kMaxGravity) +
                      " m/s^2, got [" + format_double(w.gravity.x) + ", " +
                      format_double(w.gravity.y) + "]");
  }
  if (!(w.control_dt > 0.0) || w.substeps < 1) {
    fail(context, "control_dt must be > 0 and substeps >= 1");
  }
  check(context, "control_dt / substeps", out_of_bounds(w.physics_dt(), kPhysicsDtBounds));
  check(context, "ground_height", out_of_bounds(w.ground_height, kGroundHeightBounds));
  check(context, "ground_friction", friction_problem(w.ground_friction));
  check(context, "ground_restitution", out_of_bounds(w.ground_restitution, kRestitutionBounds));
  check(context, "restitution_threshold",
        out_of_bounds(w.restitution_threshold, kSpeedThresholdBounds));
  check(context, "spring_damping", out_of_bounds(w.spring_damping, kDampingBounds));
  check(context, "slab_depth", out_of_bounds(w.slab_depth, kSlabDepthBounds));
  check(context, "anchor_capture_distance",
        out_of_bounds(w.anchoring.capture_distance, kAnchorDistanceBounds));
  check(context, "anchor_release_distance",
        out_of_bounds(w.anchoring.release_distance, kAnchorDistanceBounds));
  const double f = w.anchoring.max_force;
  if (!(f > 0.0 && (f <= kMaxAnchorForce || std::isinf(f)))) {
    fail(context, "anchor_max_force: expected a force > 0 and at most " +
                      format_double(kMaxAnchorForce) + " N, or inf, got " + format_double(f));
  }
}

}  // namespace

void validate_for_engines(const RobotDescription& robot, const WorldSettings& settings) {
  check_world(settings);
  if (robot.bodies.size() > kMaxBodies) {
    fail("robot " + quote_for_message(robot.name), std::to_string(robot.bodies.size()) +
                                                       " bodies; expected at most " +
                                                       std::to_string(kMaxBodies));
  }
  for (const BodyDesc& b : robot.bodies) check_body(b);
  for (const JointDesc& j : robot.joints) check_joint(robot, j);
}

}  // namespace gaitlab
