#include "control/q_network.h"

#include <cmath>
#include <random>
#include <string>

#include "control/error.h"
#include "util/random.h"

namespace gaitlab {

QNetwork::QNetwork(std::vector<int> layer_sizes, Activation hidden_activation)
    : layer_sizes_(std::move(layer_sizes)), activation_(hidden_activation) {
  if (layer_sizes_.size() < 2 || layer_sizes_.back() != 1) {
    throw ControllerError("Q-network: needs an input layer, hidden layers and one output");
  }
  for (int size : layer_sizes_) {
    if (size < 1) throw ControllerError("Q-network: layer size " + std::to_string(size) + " < 1");
  }
  std::size_t count = 0;
  for (int l = 1; l < layers(); ++l) {
    offsets_.push_back(count);
    count += static_cast<std::size_t>(layer_sizes_[l]) * (layer_sizes_[l - 1] + 1);
  }
  parameters_.assign(count, 0.0);
  for (int size : layer_sizes_) {
    activations_.emplace_back(Vector::Zero(size));
    deltas_.emplace_back(Vector::Zero(size));
  }
}

void QNetwork::set_parameters(std::span<const double> values) {
  if (values.size() != parameters_.size()) {
    throw ControllerError("Q-network: " + std::to_string(values.size()) +
                          " parameters for a network " + "that has " +
                          std::to_string(parameters_.size()));
  }
  std::copy(values.begin(), values.end(), parameters_.begin());
}

void QNetwork::initialize(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  for (int l = 1; l < layers(); ++l) {
    const auto rows = static_cast<std::size_t>(layer_sizes_[l]);
    const auto cols = static_cast<std::size_t>(layer_sizes_[l - 1]);
    const double bound = std::sqrt(6.0 / static_cast<double>(rows + cols));
    double* w = parameters_.data() + weight_offset(l);
    for (std::size_t i = 0; i < rows * cols; ++i) w[i] = bound * (2.0 * uniform01(rng) - 1.0);
    std::fill_n(parameters_.data() + bias_offset(l), rows, 0.0);
  }
}

QNetwork::ConstMatrixMap QNetwork::weights(int l) const {
  return ConstMatrixMap(parameters_.data() + weight_offset(l), layer_sizes_[l],
                        layer_sizes_[l - 1]);
}

double QNetwork::forward(std::span<const double> in) {
  if (static_cast<int>(in.size()) != input_size()) {
    throw ControllerError("Q-network: " + std::to_string(in.size()) + " inputs for a network of " +
                          std::to_string(input_size()));
  }
  activations_[0] = Eigen::Map<const Vector>(in.data(), input_size());
  for (int l = 1; l < layers(); ++l) {
    Vector& a = activations_[l];
    a.noalias() = weights(l) * activations_[l - 1];
    a += Eigen::Map<const Vector>(parameters_.data() + bias_offset(l), layer_sizes_[l]);
    if (l + 1 == layers()) break;  // the output is linear
    if (activation_ == Activation::kTanh) {
      a = a.array().tanh().matrix();
    } else {
      a = (1.0 + (-a.array()).exp()).inverse().matrix();
    }
  }
  return activations_.back()[0];
}

void QNetwork::backward(double scale, double* gradient, bool to_input) {
  deltas_.back()[0] = 1.0;
  for (int l = layers() - 1; l >= 1; --l) {
    const Vector& delta = deltas_[l];
    if (gradient != nullptr) {
      MatrixMap gw(gradient + weight_offset(l), layer_sizes_[l], layer_sizes_[l - 1]);
      gw.noalias() += (scale * delta) * activations_[l - 1].transpose();
      Eigen::Map<Vector>(gradient + bias_offset(l), layer_sizes_[l]) += scale * delta;
    }
    if (l == 1 && !to_input) break;
    Vector& below = deltas_[l - 1];
    below.noalias() = weights(l).transpose() * delta;
    if (l - 1 == 0) break;  // the input has no activation
    const auto a = activations_[l - 1].array();
    if (activation_ == Activation::kTanh) {
      below.array() *= 1.0 - a.square();
    } else {
      below.array() *= a * (1.0 - a);
    }
  }
}

void QNetwork::add_parameter_gradient(double scale, std::span<double> gradient) {
  if (gradient.size() != parameters_.size()) {
    throw ControllerError("Q-network: a gradient of " + std::to_string(gradient.size()) +
                          " values for " + std::to_string(parameters_.size()) + " parameters");
  }
  backward(scale, gradient.data(), false);
}

void QNetwork::input_gradient(int from, std::span<double> out) {
  if (from < 0 || from + static_cast<int>(out.size()) > input_size()) {
    throw ControllerError("Q-network: inputs " + std::to_string(from) + ".." +
                          std::to_string(from + static_cast<int>(out.size())) + " of " +
                          std::to_string(input_size()));
  }
  backward(1.0, nullptr, true);
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = deltas_[0][from + static_cast<int>(i)];
}

}  // namespace gaitlab
