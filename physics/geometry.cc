#include "physics/geometry.h"

#include <cmath>
#include <limits>

namespace gaitlab {

namespace {
Vec2 position(const BodyState& s) { return {s.x, s.y}; }

// Lowest of a set of local points, averaging points within 1e-9 m of the minimum so that a
// level side reports its middle, not whichever corner comes first.
template <typename Points>
Vec2 lowest_of(const Points& local, const BodyState& pose) {
  double min_y = std::numeric_limits<double>::infinity();
  for (Vec2 p : local) min_y = std::min(min_y, to_world(p, position(pose), pose.angle).y);
  Vec2 sum;
  int n = 0;
  for (Vec2 p : local) {
    const Vec2 w = to_world(p, position(pose), pose.angle);
    if (w.y <= min_y + 1e-9) {
      sum = sum + w;
      ++n;
    }
  }
  return (1.0 / n) * sum;
}
}  // namespace

Vec2 lowest_point(const BodyDesc& body, const BodyState& pose) {
  const Shape& s = body.shape;
  switch (s.kind) {
    case ShapeKind::kBox: {
      const Vec2 h = s.half_extents;
      const Vec2 corners[] = {{-h.x, -h.y}, {h.x, -h.y}, {h.x, h.y}, {-h.x, h.y}};
      return lowest_of(corners, pose);
    }
    case ShapeKind::kPolygon:
      return lowest_of(s.vertices, pose);
    case ShapeKind::kCircle:
      return Vec2{pose.x, pose.y - s.radius};
    case ShapeKind::kCapsule: {
      const Vec2 ends[] = {{-s.half_length, 0.0}, {s.half_length, 0.0}};
      const Vec2 centre = lowest_of(ends, pose);
      return Vec2{centre.x, centre.y - s.radius};
    }
  }
  return position(pose);
}

Vec2 center_of_mass(const BodyDesc& body, const BodyState& pose) {
  return to_world(body.mass.center, position(pose), pose.angle);
}

Vec2 center_of_mass_velocity(const BodyDesc& body, const BodyState& pose) {
  const Vec2 r = rotate(body.mass.center, pose.angle);
  return Vec2{pose.vx - pose.omega * r.y, pose.vy + pose.omega * r.x};
}

Vec2 parent_anchor(const JointDesc& joint, const State& state) {
  if (joint.parent == kGround) return joint.local_anchor_parent;
  const BodyState& p = state.bodies[joint.parent];
  return to_world(joint.local_anchor_parent, position(p), p.angle);
}

Vec2 child_anchor(const JointDesc& joint, const State& state) {
  const BodyState& c = state.bodies[joint.child];
  return to_world(joint.local_anchor_child, position(c), c.angle);
}

}  // namespace gaitlab
