#include "benchmarks/reference.h"

#include <cmath>

namespace gaitlab::bench {

namespace {

Vec2 axis(double a) {
  return {std::cos(a), std::sin(a)};
}
double dot_normal(Vec2 g, double a) {  // g . (-sin a, cos a)
  return -g.x * std::sin(a) + g.y * std::cos(a);
}

DoublePendulumState add(const DoublePendulumState& s, const DoublePendulumState& d, double h) {
  return {s.a1 + h * d.a1, s.a2 + h * d.a2, s.w1 + h * d.w1, s.w2 + h * d.w2};
}

}  // namespace

DoublePendulumState double_pendulum_rate(const DoublePendulum& p, const DoublePendulumState& s) {
  const double coupling = p.m2 * p.joint * p.c2;
  const double d = s.a1 - s.a2;
  const double m11 = p.i1 + p.m1 * p.c1 * p.c1 + p.m2 * p.joint * p.joint;
  const double m22 = p.i2 + p.m2 * p.c2 * p.c2;
  const double m12 = coupling * std::cos(d);
  const double f1 = -coupling * std::sin(d) * s.w2 * s.w2 +
                    (p.m1 * p.c1 + p.m2 * p.joint) * dot_normal(p.gravity, s.a1);
  const double f2 =
      coupling * std::sin(d) * s.w1 * s.w1 + p.m2 * p.c2 * dot_normal(p.gravity, s.a2);
  const double det = m11 * m22 - m12 * m12;
  return {s.w1, s.w2, (m22 * f1 - m12 * f2) / det, (m11 * f2 - m12 * f1) / det};
}

double double_pendulum_energy(const DoublePendulum& p, const DoublePendulumState& s) {
  const Vec2 c1 = p.pivot + p.c1 * axis(s.a1);
  const Vec2 j = p.pivot + p.joint * axis(s.a1);
  const Vec2 c2 = j + p.c2 * axis(s.a2);
  const double v2_sq = p.joint * p.joint * s.w1 * s.w1 + p.c2 * p.c2 * s.w2 * s.w2 +
                       2.0 * p.joint * p.c2 * s.w1 * s.w2 * std::cos(s.a1 - s.a2);
  const double kinetic = 0.5 * (p.i1 + p.m1 * p.c1 * p.c1) * s.w1 * s.w1 + 0.5 * p.m2 * v2_sq +
                         0.5 * p.i2 * s.w2 * s.w2;
  const auto height = [&](Vec2 c) { return -(p.gravity.x * c.x + p.gravity.y * c.y); };
  return kinetic + p.m1 * height(c1) + p.m2 * height(c2);
}

std::vector<DoublePendulumState> integrate_double_pendulum(const DoublePendulum& p,
                                                           DoublePendulumState start,
                                                           double seconds, double sample_dt,
                                                           double dt) {
  const int samples = static_cast<int>(std::lround(seconds / sample_dt));
  const int per_sample = std::max(1, static_cast<int>(std::ceil(sample_dt / dt - 1e-9)));
  const double h = sample_dt / per_sample;
  std::vector<DoublePendulumState> out;
  out.reserve(static_cast<std::size_t>(samples) + 1);
  out.push_back(start);
  DoublePendulumState s = start;
  for (int k = 0; k < samples; ++k) {
    for (int i = 0; i < per_sample; ++i) {
      const DoublePendulumState k1 = double_pendulum_rate(p, s);
      const DoublePendulumState k2 = double_pendulum_rate(p, add(s, k1, 0.5 * h));
      const DoublePendulumState k3 = double_pendulum_rate(p, add(s, k2, 0.5 * h));
      const DoublePendulumState k4 = double_pendulum_rate(p, add(s, k3, h));
      s = {s.a1 + h / 6.0 * (k1.a1 + 2.0 * k2.a1 + 2.0 * k3.a1 + k4.a1),
           s.a2 + h / 6.0 * (k1.a2 + 2.0 * k2.a2 + 2.0 * k3.a2 + k4.a2),
           s.w1 + h / 6.0 * (k1.w1 + 2.0 * k2.w1 + 2.0 * k3.w1 + k4.w1),
           s.w2 + h / 6.0 * (k1.w2 + 2.0 * k2.w2 + 2.0 * k3.w2 + k4.w2)};
    }
    out.push_back(s);
  }
  return out;
}

Vec2 double_pendulum_tip(const DoublePendulum& p, const DoublePendulumState& s, double length2) {
  return p.pivot + p.joint * axis(s.a1) + length2 * axis(s.a2);
}

}  // namespace gaitlab::bench
