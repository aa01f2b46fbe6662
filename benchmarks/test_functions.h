// The classic test functions of continuous optimisation, to be minimised, shared by the
// optimizer tests (tests/evolution/) and benchmarks/optimizer_bench.cc. The optimizers maximise
// fitness, so they are given -f.
//   sphere      sum x_i^2                                        minimum 0 at 0
//   rosenbrock  sum_{i<n-1} 100 (x_{i+1} - x_i^2)^2 + (1 - x_i)^2  minimum 0 at (1, ..., 1)
//   rastrigin   10 n + sum x_i^2 - 10 cos(2 pi x_i)               minimum 0 at 0, a local
//                                                                 minimum near every integer point
#pragma once

#include <cmath>
#include <numbers>
#include <span>

namespace gaitlab::test_functions {

inline double sphere(std::span<const double> x) {
  double s = 0.0;
  for (double v : x) s += v * v;
  return s;
}

inline double rosenbrock(std::span<const double> x) {
  double s = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i) {
    const double a = x[i + 1] - x[i] * x[i];
    const double b = 1.0 - x[i];
    s += 100.0 * a * a + b * b;
  }
  return s;
}

inline double rastrigin(std::span<const double> x) {
  double s = 10.0 * static_cast<double>(x.size());
  for (double v : x) s += v * v - 10.0 * std::cos(2.0 * std::numbers::pi * v);
  return s;
}

}  // namespace gaitlab::test_functions
