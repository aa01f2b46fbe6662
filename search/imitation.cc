#include "search/imitation.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "search/error.h"
#include "util/random.h"

namespace gaitlab {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using MatrixMap = Eigen::Map<Matrix>;
using ConstMatrixMap = Eigen::Map<const Matrix>;

// The controller's network over a batch: columns are examples. Its parameters in
// control/network.h's layout (per layer: weights row-major, then biases), the same array the
// controller file stores.
class BatchNetwork {
 public:
  BatchNetwork(std::vector<int> sizes, Activation activation)
      : sizes_(std::move(sizes)), tanh_(activation == Activation::kTanh) {
    std::size_t at = 0;
    for (std::size_t l = 1; l < sizes_.size(); ++l) {
      offsets_.push_back(at);
      at += static_cast<std::size_t>(sizes_[l]) * (sizes_[l - 1] + 1);
    }
    parameters_.assign(at, 0.0);
    gradient_.assign(at, 0.0);
  }
  std::vector<double>& parameters() { return parameters_; }
  const std::vector<double>& gradient() const { return gradient_; }

  void initialize(std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    for (std::size_t l = 1; l < sizes_.size(); ++l) {
      const auto rows = static_cast<std::size_t>(sizes_[l]);
      const auto cols = static_cast<std::size_t>(sizes_[l - 1]);
      const double bound = std::sqrt(6.0 / static_cast<double>(rows + cols));
      double* w = parameters_.data() + offsets_[l - 1];
      for (std::size_t i = 0; i < rows * cols; ++i) w[i] = bound * (2.0 * uniform01(rng) - 1.0);
    }
  }

  // The outputs (in the actuation's (0, 1)) of every column of `input`.
  const Matrix& forward(const Matrix& input) {
    activations_.resize(sizes_.size());
    activations_[0] = input;
    for (std::size_t l = 1; l < sizes_.size(); ++l) {
      Matrix z = weights(l) * activations_[l - 1];
      z.colwise() += biases(l);
      activations_[l] =
          tanh_ ? Matrix(z.array().tanh()) : Matrix((1.0 + (-z.array()).exp()).inverse());
    }
    outputs_ = tanh_ ? Matrix((activations_.back().array() + 1.0) / 2.0) : activations_.back();
    return outputs_;
  }

  // After forward(): the gradient of the mean over columns of 1/2 |outputs - targets|^2.
  void backward(const Matrix& targets) {
    const double n = static_cast<double>(targets.cols());
    Matrix delta = (outputs_ - targets) / n;  // d loss / d output
    if (tanh_) delta /= 2.0;                  // output = (a + 1) / 2
    for (std::size_t l = sizes_.size() - 1; l >= 1; --l) {
      const auto& a = activations_[l].array();
      delta = tanh_ ? Matrix(delta.array() * (1.0 - a * a)) : Matrix(delta.array() * a * (1.0 - a));
      MatrixMap(gradient_.data() + offsets_[l - 1], sizes_[l], sizes_[l - 1]) =
          delta * activations_[l - 1].transpose();
      Eigen::Map<Eigen::VectorXd>(gradient_.data() + bias_offset(l), sizes_[l]) =
          delta.rowwise().sum();
      if (l > 1) delta = weights(l).transpose() * delta;
    }
  }

 private:
  std::size_t bias_offset(std::size_t l) const {
    return offsets_[l - 1] + static_cast<std::size_t>(sizes_[l]) * sizes_[l - 1];
  }
  ConstMatrixMap weights(std::size_t l) const {
    return ConstMatrixMap(parameters_.data() + offsets_[l - 1], sizes_[l], sizes_[l - 1]);
  }
  Eigen::Map<const Eigen::VectorXd> biases(std::size_t l) const {
    return Eigen::Map<const Eigen::VectorXd>(parameters_.data() + bias_offset(l), sizes_[l]);
  }

  std::vector<int> sizes_;
  bool tanh_;
  std::vector<std::size_t> offsets_;
  std::vector<double> parameters_, gradient_;
  std::vector<Matrix> activations_;
  Matrix outputs_;
};

Matrix columns(const std::vector<double>& rows, int width) {
  const auto n = static_cast<Eigen::Index>(rows.size() / static_cast<std::size_t>(width));
  return ConstMatrixMap(rows.data(), n, width).transpose();
}

}  // namespace

void ImitationData::add(std::span<const double> f, std::span<const double> t) {
  features.insert(features.end(), f.begin(), f.end());
  targets.insert(targets.end(), t.begin(), t.end());
}

void check_imitation(const RobotDescription& robot, const ImitationConfig& config) {
  if (config.network.mirrored) {
    throw SearchError("imitation: network: mirrored = true is not taught (set it to false)");
  }
  Controller(robot, config.network);
}

ImitationResult imitate(const RobotDescription& robot, const ImitationData& data,
                        const ImitationConfig& config) {
  check_imitation(robot, config);
  const std::vector<int> shape = network_shape(robot, config.network);
  if (data.rows() == 0) throw SearchError("imitation: no examples (an empty path)");
  if (data.feature_count != shape.front() || data.output_count != shape.back()) {
    throw SearchError("imitation: examples of " + std::to_string(data.feature_count) +
                      " features and " + std::to_string(data.output_count) +
                      " outputs for a network of " + std::to_string(shape.front()) + " and " +
                      std::to_string(shape.back()));
  }
  BatchNetwork net(shape, config.network.activation);
  net.initialize(config.seed);
  GradientStep step(config.step, static_cast<int>(net.parameters().size()));
  const Matrix inputs = columns(data.features, data.feature_count);
  const Matrix targets = columns(data.targets, data.output_count);
  for (int e = 0; e < config.epochs; ++e) {
    net.forward(inputs);
    net.backward(targets);
    step.apply(net.parameters(), net.gradient());
  }
  const Matrix error = net.forward(inputs) - targets;
  ImitationResult r;
  r.weights = net.parameters();
  r.rms_error = std::sqrt(error.squaredNorm() / static_cast<double>(error.size()));
  r.max_error = error.cwiseAbs().maxCoeff();
  r.epochs = config.epochs;
  return r;
}

}  // namespace gaitlab
