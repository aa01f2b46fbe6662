// Reference answers of the study's scenes, computed independently of every engine: the exact
// equations of motion written out for the scene and integrated to convergence. The scenarios
// (scenarios.cc) measure each engine against them.
#pragma once

#include <vector>

#include "robots/description.h"

namespace gaitlab::bench {

// Two rigid links in a vertical plane: link 1 turns about a fixed pivot, link 2 about a point of
// link 1 at distance `joint` from the pivot. Each link has its mass, its moment of inertia about
// its centre of mass, and the distance of that centre from the link's own pivot, along the link's
// axis (the angle of a link is that of its axis, from +x, counter-clockwise). No friction, no
// damping.
struct DoublePendulum {
  Vec2 pivot;
  Vec2 gravity{0.0, -9.81};
  double m1 = 1.0, i1 = 0.0, c1 = 0.5;
  double joint = 1.0;
  double m2 = 1.0, i2 = 0.0, c2 = 0.5;
};

struct DoublePendulumState {
  double a1 = 0.0, a2 = 0.0;  // the links' angles, rad
  double w1 = 0.0, w2 = 0.0;  // their rates, rad/s
};

// d/dt of (a1, a2, w1, w2): the Lagrangian equations M w' = f with
//   M = [[i1 + m1 c1^2 + m2 joint^2, m2 joint c2 cos(a1 - a2)], [same, i2 + m2 c2^2]],
//   f1 = -m2 joint c2 sin(a1 - a2) w2^2 + (m1 c1 + m2 joint) g . n(a1),
//   f2 = +m2 joint c2 sin(a1 - a2) w1^2 + m2 c2 g . n(a2),   n(a) = (-sin a, cos a).
DoublePendulumState double_pendulum_rate(const DoublePendulum& p, const DoublePendulumState& s);

// Mechanical energy (kinetic + potential -m g . c, c the centres of mass in world coordinates).
double double_pendulum_energy(const DoublePendulum& p, const DoublePendulumState& s);

// The state after `seconds` from `start`, by classical Runge-Kutta with steps of at most `dt`,
// sampled every `sample_dt` (the first sample is `start`, at t = 0).
std::vector<DoublePendulumState> integrate_double_pendulum(const DoublePendulum& p,
                                                           DoublePendulumState start,
                                                           double seconds, double sample_dt,
                                                           double dt);

// Where the far end of link 2 is (`length2` from link 2's pivot along its axis).
Vec2 double_pendulum_tip(const DoublePendulum& p, const DoublePendulumState& s, double length2);

}  // namespace gaitlab::bench
