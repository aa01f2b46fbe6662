#include "control/q_network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "control/error.h"
#include "tests/support/allocation_counter.h"
#include "util/random.h"

namespace gaitlab {
namespace {

std::vector<double> random_input(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> x(static_cast<std::size_t>(n));
  for (double& v : x) v = 2.0 * uniform01(rng) - 1.0;
  return x;
}

class QNetworkGradientTest : public ::testing::TestWithParam<Activation> {};

// dQ/dinput by backpropagation against central differences, on every input: the residual
// measured is about 1e-10 (h = 1e-5, the truncation error h^2 Q''' / 6), the bound ten times
// that and more.
TEST_P(QNetworkGradientTest, InputGradientMatchesFiniteDifferences) {
  QNetwork net({6, 9, 5, 1}, GetParam());
  net.initialize(7);
  std::vector<double> x = random_input(6, 3);
  net.forward(x);
  std::vector<double> grad(6);
  net.input_gradient(0, grad);
  const double h = 1e-5;
  for (int i = 0; i < 6; ++i) {
    std::vector<double> up = x, down = x;
    up[i] += h;
    down[i] -= h;
    const double fd = (net.forward(up) - net.forward(down)) / (2 * h);
    EXPECT_NEAR(grad[i], fd, 1e-8) << "input " << i;
  }
  // The action part alone (inputs 4 and 5) is the same numbers.
  net.forward(x);
  std::vector<double> part(2);
  net.input_gradient(4, part);
  EXPECT_EQ(part[0], grad[4]);
  EXPECT_EQ(part[1], grad[5]);
}

TEST_P(QNetworkGradientTest, ParameterGradientMatchesFiniteDifferences) {
  QNetwork net({4, 7, 3, 1}, GetParam());
  net.initialize(11);
  std::vector<double> x = random_input(4, 5);
  net.forward(x);
  std::vector<double> grad(static_cast<std::size_t>(net.parameter_count()), 0.0);
  net.add_parameter_gradient(1.0, grad);
  std::vector<double> p(net.parameters().begin(), net.parameters().end());
  const double h = 1e-5;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<double> q = p;
    q[i] = p[i] + h;
    net.set_parameters(q);
    const double up = net.forward(x);
    q[i] = p[i] - h;
    net.set_parameters(q);
    const double down = net.forward(x);
    EXPECT_NEAR(grad[i], (up - down) / (2 * h), 1e-8) << "parameter " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Activations, QNetworkGradientTest,
                         ::testing::Values(Activation::kTanh, Activation::kSigmoid),
                         [](const ::testing::TestParamInfo<Activation>& p) {
                           return std::string(to_string(p.param));
                         });

TEST(QNetworkTest, ThePapersShapeHasItsParameterCountAndALinearOutput) {
  // 26 features + 13 actions, 74 hidden, one output: 39*74 + 74 + 74 + 1.
  QNetwork net({39, 74, 1}, Activation::kTanh);
  EXPECT_EQ(net.parameter_count(), 39 * 74 + 74 + 74 + 1);
  // Zero weights and an output bias of 5: Q = 5, beyond any activation's range.
  std::vector<double> p(static_cast<std::size_t>(net.parameter_count()), 0.0);
  p.back() = 5.0;
  net.set_parameters(p);
  EXPECT_EQ(net.forward(std::vector<double>(39, 0.3)), 5.0);
}

TEST(QNetworkTest, RefusesShapesWithoutOneOutput) {
  EXPECT_THROW(QNetwork({3, 4, 2}, Activation::kTanh), ControllerError);
  EXPECT_THROW(QNetwork({3}, Activation::kTanh), ControllerError);
  EXPECT_THROW(QNetwork({3, 0, 1}, Activation::kTanh), ControllerError);
}

TEST(QNetworkTest, PassesDoNotAllocate) {
  QNetwork net({39, 74, 1}, Activation::kTanh);
  net.initialize(1);
  const std::vector<double> x = random_input(39, 2);
  std::vector<double> grad(static_cast<std::size_t>(net.parameter_count()), 0.0);
  std::vector<double> input_grad(13);
  testing::AllocationCounter counter;
  net.forward(x);
  net.add_parameter_gradient(0.5, grad);
  net.input_gradient(26, input_grad);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace gaitlab
