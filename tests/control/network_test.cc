#include "control/network.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "control/error.h"
#include "tests/support/allocation_counter.h"

namespace gaitlab {
namespace {

// A 2-2-1 network in the documented layout: W1 row-major, b1, W2, b2.
//   W1 = [[1, -1], [0.5, 2]], b1 = [0, -1], W2 = [[2, -3]], b2 = [0.5]
const std::vector<double> kTinyWeights = {1.0, -1.0, 0.5, 2.0, 0.0, -1.0, 2.0, -3.0, 0.5};

TEST(NetworkTest, ParameterCountFollowsTheLayout) {
  EXPECT_EQ(Network({2, 2, 1}, Activation::kSigmoid).parameter_count(), 9);
  EXPECT_EQ(Network({26, 74, 26}, Activation::kSigmoid).parameter_count(), 3948);
  EXPECT_EQ(Network({3, 4, 5, 2}, Activation::kTanh).parameter_count(), 16 + 25 + 12);
  const std::vector<int> shape = {26, 74, 26};
  EXPECT_EQ(network_parameter_count(shape), 3948u);
}

TEST(NetworkTest, TinySigmoidNetworkMatchesHandComputation) {
  Network net({2, 2, 1}, Activation::kSigmoid);
  net.set_parameters(kTinyWeights);
  const double in[] = {1.0, 2.0};
  double out[1];
  net.forward(in, out);
  // By hand: h1 = s(1 - 2 + 0) = s(-1) = 0.2689414213699951,
  //          h2 = s(0.5 + 4 - 1) = s(3.5) = 0.9706877692486436,
  //          y = s(2 h1 - 3 h2 + 0.5) = s(-1.8741804...) = 0.13305874850825938.
  EXPECT_NEAR(out[0], 0.13305874850825938, 1e-15);
  const auto s = [](double x) { return 1.0 / (1.0 + std::exp(-x)); };
  EXPECT_NEAR(out[0], s(2.0 * s(-1.0) - 3.0 * s(3.5) + 0.5), 1e-15);
}

TEST(NetworkTest, TinyTanhNetworkMatchesHandComputation) {
  Network net({2, 2, 1}, Activation::kTanh);
  net.set_parameters(kTinyWeights);
  const double in[] = {1.0, 2.0};
  double out[1];
  net.forward(in, out);
  EXPECT_NEAR(out[0], std::tanh(2.0 * std::tanh(-1.0) - 3.0 * std::tanh(3.5) + 0.5), 1e-15);
  EXPECT_NEAR(out[0], -0.9993526481264381, 1e-15);
}

TEST(NetworkTest, SigmoidIsTheLogisticFunctionAndSaturatesWithoutNaN) {
  // A 1-1 network with weight 1 and bias 0 is the activation itself.
  Network net({1, 1}, Activation::kSigmoid);
  const double identity[] = {1.0, 0.0};
  net.set_parameters(identity);
  for (double x : {-800.0, -30.0, -1.0, 0.0, 0.5, 30.0, 800.0}) {
    double out[1];
    const double in[] = {x};
    net.forward(in, out);
    EXPECT_NEAR(out[0], 1.0 / (1.0 + std::exp(-x)), 1e-15) << "x = " << x;
    EXPECT_GE(out[0], 0.0);
    EXPECT_LE(out[0], 1.0);
  }
  double out[1];
  const double zero[] = {0.0};
  net.forward(zero, out);
  EXPECT_EQ(out[0], 0.5);
}

TEST(NetworkTest, TanhIsTanh) {
  Network net({1, 1}, Activation::kTanh);
  const double identity[] = {1.0, 0.0};
  net.set_parameters(identity);
  for (double x : {-50.0, -1.0, 0.0, 0.25, 3.0, 50.0}) {
    double out[1];
    const double in[] = {x};
    net.forward(in, out);
    EXPECT_NEAR(out[0], std::tanh(x), 1e-15) << "x = " << x;
  }
}

TEST(NetworkTest, ParametersReadBackExactly) {
  Network net({2, 2, 1}, Activation::kSigmoid);
  EXPECT_EQ(std::vector<double>(net.parameters().begin(), net.parameters().end()),
            std::vector<double>(9, 0.0));
  net.set_parameters(kTinyWeights);
  EXPECT_EQ(std::vector<double>(net.parameters().begin(), net.parameters().end()), kTinyWeights);
}

TEST(NetworkTest, FloatNetworkAgreesWithDoubleToFloatPrecision) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal(0.0, 0.5);
  Network net({26, 74, 26}, Activation::kSigmoid);
  BasicNetwork<float> net_f({26, 74, 26}, Activation::kSigmoid);
  std::vector<double> w(static_cast<std::size_t>(net.parameter_count()));
  for (double& x : w) x = normal(rng);
  net.set_parameters(w);
  net_f.set_parameters(w);
  std::vector<double> in(26), out(26), out_f(26);
  for (double& x : in) x = normal(rng);
  net.forward(in, out);
  net_f.forward(in, out_f);
  for (int i = 0; i < 26; ++i) EXPECT_NEAR(out[i], out_f[i], 1e-5) << i;
}

TEST(NetworkTest, ForwardDoesNotAllocate) {
  Network net({26, 74, 26}, Activation::kSigmoid);
  std::vector<double> w(static_cast<std::size_t>(net.parameter_count()), 0.01);
  net.set_parameters(w);
  std::vector<double> in(26, 0.3), out(26);
  testing::AllocationCounter counter;
  for (int i = 0; i < 10; ++i) net.forward(in, out);
  EXPECT_EQ(counter.count(), 0u);
}

TEST(NetworkTest, CountsTheAllocationsItShouldNot) {
  // The counter itself works (else the test above proves nothing).
  testing::AllocationCounter counter;
  std::vector<double> v(100);
  Eigen::VectorXd e(100);
  EXPECT_GE(counter.count(), 2u);
}

TEST(NetworkTest, ErrorsSayWhatIsWrong) {
  try {
    Network({5}, Activation::kSigmoid);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(), "network: needs at least an input and an output layer, got 1 layer(s)");
  }
  try {
    Network({5, 0, 2}, Activation::kSigmoid);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(), "network: layer 1 has size 0, must be at least 1");
  }
  Network net({2, 2, 1}, Activation::kSigmoid);
  const std::vector<double> short_genome(8, 0.0);
  try {
    net.set_parameters(short_genome);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(), "network: 8 parameters given, the network has 9");
  }
  std::vector<double> in(3), out(1);
  try {
    net.forward(in, out);
    FAIL();
  } catch (const ControllerError& e) {
    EXPECT_STREQ(e.what(), "network: forward with 3 inputs and 1 outputs, the network has 2 and 1");
  }
}

TEST(NetworkTest, ActivationNamesRoundTrip) {
  for (Activation a : {Activation::kSigmoid, Activation::kTanh}) {
    EXPECT_EQ(parse_activation(to_string(a)), a);
  }
  EXPECT_EQ(parse_activation("relu"), std::nullopt);
}

}  // namespace
}  // namespace gaitlab
