#include "control/network.h"

#include <string>

#include "control/error.h"

namespace gaitlab {

std::string_view to_string(Activation activation) {
  switch (activation) {
    case Activation::kSigmoid:
      return "sigmoid";
    case Activation::kTanh:
      return "tanh";
  }
  return "unknown";
}

std::optional<Activation> parse_activation(std::string_view name) {
  if (name == "sigmoid") return Activation::kSigmoid;
  if (name == "tanh") return Activation::kTanh;
  return std::nullopt;
}

std::size_t network_parameter_count(std::span<const int> layer_sizes) {
  std::size_t count = 0;
  for (std::size_t l = 1; l < layer_sizes.size(); ++l) {
    count += static_cast<std::size_t>(layer_sizes[l]) *
             (static_cast<std::size_t>(layer_sizes[l - 1]) + 1);
  }
  return count;
}

template <typename Scalar>
BasicNetwork<Scalar>::BasicNetwork(std::vector<int> layer_sizes, Activation activation)
    : layer_sizes_(std::move(layer_sizes)), activation_(activation) {
  if (layer_sizes_.size() < 2) {
    throw ControllerError("network: needs at least an input and an output layer, got " +
                          std::to_string(layer_sizes_.size()) + " layer(s)");
  }
  for (std::size_t l = 0; l < layer_sizes_.size(); ++l) {
    if (layer_sizes_[l] < 1) {
      throw ControllerError("network: layer " + std::to_string(l) + " has size " +
                            std::to_string(layer_sizes_[l]) + ", must be at least 1");
    }
  }
  std::size_t count = 0;
  activations_.emplace_back(Vector::Zero(layer_sizes_[0]));
  for (std::size_t l = 1; l < layer_sizes_.size(); ++l) {
    const int rows = layer_sizes_[l];
    const int cols = layer_sizes_[l - 1];
    weights_.emplace_back(Matrix::Zero(rows, cols));
    biases_.emplace_back(Vector::Zero(rows));
    activations_.emplace_back(Vector::Zero(rows));
    count += static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols + 1);
  }
  parameters_.assign(count, 0.0);
}

template <typename Scalar>
void BasicNetwork<Scalar>::set_parameters(std::span<const double> weights) {
  if (weights.size() != parameters_.size()) {
    throw ControllerError("network: " + std::to_string(weights.size()) +
                          " parameters given, the network has " +
                          std::to_string(parameters_.size()));
  }
  parameters_.assign(weights.begin(), weights.end());
  std::size_t k = 0;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    Matrix& w = weights_[l];
    for (Eigen::Index i = 0; i < w.rows(); ++i) {
      for (Eigen::Index j = 0; j < w.cols(); ++j) w(i, j) = static_cast<Scalar>(weights[k++]);
    }
    Vector& b = biases_[l];
    for (Eigen::Index i = 0; i < b.size(); ++i) b(i) = static_cast<Scalar>(weights[k++]);
  }
}

template <typename Scalar>
void BasicNetwork<Scalar>::forward(std::span<const double> in, std::span<double> out) {
  if (in.size() != static_cast<std::size_t>(input_size()) ||
      out.size() != static_cast<std::size_t>(output_size())) {
    throw ControllerError("network: forward with " + std::to_string(in.size()) + " inputs and " +
                          std::to_string(out.size()) + " outputs, the network has " +
                          std::to_string(input_size()) + " and " + std::to_string(output_size()));
  }
  Vector& input = activations_[0];
  for (Eigen::Index i = 0; i < input.size(); ++i) input(i) = static_cast<Scalar>(in[i]);
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    Vector& a = activations_[l + 1];
    a.noalias() = weights_[l] * activations_[l];
    a += biases_[l];
    if (activation_ == Activation::kSigmoid) {
      a = (Scalar(1) + (-a.array()).exp()).inverse().matrix();
    } else {
      a = a.array().tanh().matrix();
    }
  }
  const Vector& result = activations_.back();
  for (Eigen::Index i = 0; i < result.size(); ++i) out[i] = static_cast<double>(result(i));
}

template class BasicNetwork<float>;
template class BasicNetwork<double>;

}  // namespace gaitlab
