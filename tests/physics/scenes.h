// Small scenes for the conformance suite, built as RobotDescription values so that a test can
// vary what a file cannot (friction, tilt, size). Mass properties come from
// compute_mass_properties and joint frames from the initial pose, as the loader makes them.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "robots/description.h"
#include "robots/mass_properties.h"

namespace gaitlab::scenes {

inline Shape box(double width, double height) {
  Shape s;
  s.kind = ShapeKind::kBox;
  s.half_extents = {0.5 * width, 0.5 * height};
  return s;
}

inline Shape polygon(std::vector<Vec2> vertices) {
  Shape s;
  s.kind = ShapeKind::kPolygon;
  s.vertices = std::move(vertices);
  return s;
}

inline Shape circle(double radius) {
  Shape s;
  s.kind = ShapeKind::kCircle;
  s.radius = radius;
  return s;
}

inline Shape capsule(double length, double radius) {
  Shape s;
  s.kind = ShapeKind::kCapsule;
  s.half_length = 0.5 * length;
  s.radius = radius;
  return s;
}

// Adds a body; returns its index.
inline int add_body(RobotDescription& robot, std::string name, Shape shape, double mass,
                    Vec2 position, double angle = 0.0, double friction = 0.8,
                    double restitution = 0.0) {
  BodyDesc b;
  b.name = std::move(name);
  b.mass = compute_mass_properties(shape, mass);
  b.shape = std::move(shape);
  b.position = position;
  b.angle = angle;
  b.friction = friction;
  b.restitution = restitution;
  robot.bodies.push_back(std::move(b));
  return static_cast<int>(robot.bodies.size()) - 1;
}

// Adds a revolute joint at the world point `anchor` of the initial pose; parent may be kGround.
inline int add_joint(RobotDescription& robot, std::string name, int parent, int child,
                     Vec2 anchor) {
  JointDesc j;
  j.name = std::move(name);
  j.parent = parent;
  j.child = child;
  j.anchor = anchor;
  const BodyDesc& c = robot.bodies[child];
  j.local_anchor_child = to_local(anchor, c.position, c.angle);
  if (parent == kGround) {
    j.local_anchor_parent = anchor;
    j.reference_angle = c.angle;
  } else {
    const BodyDesc& p = robot.bodies[parent];
    j.local_anchor_parent = to_local(anchor, p.position, p.angle);
    j.reference_angle = c.angle - p.angle;
  }
  j.max_stiffness = 800.0;
  j.max_torque = 100.0;
  robot.joints.push_back(std::move(j));
  return static_cast<int>(robot.joints.size()) - 1;
}

// One box whose bottom face is `gap` above the ground (y = 0).
inline RobotDescription box_scene(double width, double height, double mass, double friction,
                                  double gap = 0.0, double restitution = 0.0) {
  RobotDescription r;
  r.name = "box";
  r.source = "scenes::box_scene";
  add_body(r, "box", box(width, height), mass, {0.0, 0.5 * height + gap}, 0.0, friction,
           restitution);
  return r;
}

// A rod (box `width` x `length`) hanging from a ground pivot at `pivot`, along -y; with
// limits when lower < upper.
inline RobotDescription pendulum_scene(double length, double width, double mass, Vec2 pivot,
                                       double lower = 0.0, double upper = 0.0) {
  RobotDescription r;
  r.name = "pendulum";
  r.source = "scenes::pendulum_scene";
  const int rod = add_body(r, "rod", box(width, length), mass, {pivot.x, pivot.y - 0.5 * length});
  const int j = add_joint(r, "pivot", kGround, rod, pivot);
  if (lower < upper) {
    r.joints[j].limited = true;
    r.joints[j].lower = lower;
    r.joints[j].upper = upper;
  }
  return r;
}

// A chain of `links` boxes side by side along x at height y, joined at their touching ends,
// each turned a little so that the reference angles are not zero.
inline RobotDescription chain_scene(int links, double y) {
  RobotDescription r;
  r.name = "chain";
  r.source = "scenes::chain_scene";
  const double len = 0.3;
  for (int i = 0; i < links; ++i) {
    add_body(r, "link" + std::to_string(i), box(len, 0.06), 1.0 + 0.25 * i, {len * i, y}, 0.0, 0.9);
  }
  for (int i = 1; i < links; ++i) {
    const int j = add_joint(r, "hinge" + std::to_string(i), i - 1, i, {len * (i - 0.5), y});
    r.joints[j].limited = true;
    r.joints[j].lower = -1.5;
    r.joints[j].upper = 1.5;
  }
  return r;
}

// Adds a passive prismatic joint at the world point `anchor` of the initial pose, sliding along
// `axis` (in the parent's frame; normalised here) with a spring `stiffness` (N/m, rest at the
// initial pose) and a damper `damping` (N s/m); limited when lower < upper. Returns its index.
inline int add_prismatic_joint(RobotDescription& robot, std::string name, int parent, int child,
                               Vec2 anchor, Vec2 axis, double stiffness, double damping,
                               double lower = 0.0, double upper = 0.0) {
  const int j = add_joint(robot, std::move(name), parent, child, anchor);
  JointDesc& d = robot.joints[static_cast<std::size_t>(j)];
  d.type = JointType::kPrismatic;
  const double length = std::hypot(axis.x, axis.y);
  d.axis = {axis.x / length, axis.y / length};
  d.stiffness = stiffness;
  d.damping = damping;
  d.max_stiffness = 0.0;
  d.max_torque = 0.0;
  if (lower < upper) {
    d.limited = true;
    d.lower = lower;
    d.upper = upper;
  }
  return j;
}

}  // namespace gaitlab::scenes
