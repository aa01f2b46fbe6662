// A fully connected feed-forward network (Eigen), the seed paper's controller: 26 inputs, one
// hidden layer of 74, 26 outputs, a sigmoid on every neuron past the input layer.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace gaitlab {

// The activation applied to every hidden and output neuron.
//   kSigmoid: the logistic function 1 / (1 + e^-x), range (0, 1). The seed paper prints
//             1/(1 - e^x), which has a pole at 0 and is negative for x > 0; the logistic
//             function is plainly the one intended, and is the one used.
//   kTanh:    tanh(x), range (-1, 1).
enum class Activation { kSigmoid, kTanh };

std::string_view to_string(Activation activation);                  // "sigmoid", "tanh"
std::optional<Activation> parse_activation(std::string_view name);  // nullopt if unknown

// The number of parameters of a network of that shape (see the layout below); sizes >= 1.
std::size_t network_parameter_count(std::span<const int> layer_sizes);

// Scalar is the type the arithmetic is done in; parameters, inputs and outputs are double
// whatever it is, so that genomes and files do not depend on it.
//
// Parameter layout (the genome), stable across versions: for each layer l = 1 .. L-1, from the
// input side, first the weight matrix W_l (layer_sizes[l] rows by layer_sizes[l-1] columns),
// row-major, so row i holds the weights into neuron i of layer l; then the layer's
// layer_sizes[l] biases. Layer l computes a_l = act(W_l a_{l-1} + b_l). For {26, 74, 26}:
// 74*26 + 74 + 26*74 + 26 = 3948 parameters.
template <typename Scalar>
class BasicNetwork {
 public:
  // At least two layers (input and output), every size at least 1. Parameters start at zero.
  // Throws ControllerError otherwise.
  BasicNetwork(std::vector<int> layer_sizes, Activation activation);

  const std::vector<int>& layer_sizes() const { return layer_sizes_; }
  Activation activation() const { return activation_; }
  int input_size() const { return layer_sizes_.front(); }
  int output_size() const { return layer_sizes_.back(); }
  int parameter_count() const { return static_cast<int>(parameters_.size()); }

  // Throws ControllerError unless weights.size() == parameter_count().
  void set_parameters(std::span<const double> weights);
  std::span<const double> parameters() const { return parameters_; }

  // in.size() == input_size(), out.size() == output_size() (else ControllerError). No
  // allocation: every buffer is made by the constructor.
  void forward(std::span<const double> in, std::span<double> out);

 private:
  using Matrix = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

  std::vector<int> layer_sizes_;
  Activation activation_;
  std::vector<double> parameters_;
  std::vector<Matrix> weights_;      // weights_[l - 1] is W_l
  std::vector<Vector> biases_;       // biases_[l - 1] is b_l
  std::vector<Vector> activations_;  // activations_[l] is a_l, a_0 the input
};

extern template class BasicNetwork<float>;
extern template class BasicNetwork<double>;

// The scalar type, chosen once for the whole project.
using NetworkScalar = double;
using Network = BasicNetwork<NetworkScalar>;

}  // namespace gaitlab
