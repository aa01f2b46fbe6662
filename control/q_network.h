// The Q-network: a fully connected feed-forward network with one output, Q(state, action),
// the seed paper's "39 inputs (the state vector and the action vector) and a single output for
// the value of the state action pair". The hidden neurons apply an activation (tanh or the
// logistic sigmoid, control/network.h); the output is linear, since a value is not bounded.
//
// Besides the forward pass it has the two backward passes Q-learning needs: the gradient of the
// output with respect to the parameters (for the TD update) and with respect to the inputs (the
// paper's "gradient of each input parameter ... measured using a technique similar to
// backpropagation", for the gradient ascent on the action, control/action_ascent.h).
//
// The parameters are one flat vector, in control/network.h's layout (per layer from the input
// side: the weight matrix row-major, then the biases), so the optimizer, the target network's
// copy and the checkpoint treat them as one array. Every buffer is made by the constructor: the
// passes do not allocate.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "control/network.h"

namespace gaitlab {

class QNetwork {
 public:
  // `layer_sizes` = {inputs, hidden..., 1}: at least two layers, every size >= 1, one output.
  // Parameters start at zero. Throws ControllerError otherwise.
  QNetwork(std::vector<int> layer_sizes, Activation hidden_activation);

  const std::vector<int>& layer_sizes() const { return layer_sizes_; }
  Activation activation() const { return activation_; }
  int input_size() const { return layer_sizes_.front(); }
  int parameter_count() const { return static_cast<int>(parameters_.size()); }

  std::span<const double> parameters() const { return parameters_; }
  std::span<double> parameters() { return parameters_; }
  // Throws ControllerError unless values.size() == parameter_count().
  void set_parameters(std::span<const double> values);
  // Glorot-uniform weights (U(-b, b), b = sqrt(6 / (fan_in + fan_out))) from `seed`, zero
  // biases: the usual start for tanh layers.
  void initialize(std::uint64_t seed);

  // Q of `in` (input_size() values). Keeps what the backward passes need. Throws ControllerError on
  // a wrong size.
  double forward(std::span<const double> in);
  // After forward(): adds scale * dQ/dparameters to `gradient` (parameter_count() values).
  void add_parameter_gradient(double scale, std::span<double> gradient);
  // After forward(): dQ/dinput for the inputs from..from + out.size() - 1 (the action part of
  // the input, or all of it).
  void input_gradient(int from, std::span<double> out);

 private:
  using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using Vector = Eigen::VectorXd;
  using MatrixMap = Eigen::Map<Matrix>;
  using ConstMatrixMap = Eigen::Map<const Matrix>;

  int layers() const { return static_cast<int>(layer_sizes_.size()); }
  // Where W_l and b_l start in the flat parameter vector (l = 1 .. layers() - 1).
  std::size_t weight_offset(int l) const { return offsets_[l - 1]; }
  std::size_t bias_offset(int l) const {
    return offsets_[l - 1] + static_cast<std::size_t>(layer_sizes_[l]) * layer_sizes_[l - 1];
  }
  ConstMatrixMap weights(int l) const;
  // From the output down: deltas_[l] = dQ/d(pre-activation of layer l), deltas_[0] = dQ/dinput
  // when `to_input`; with a `gradient`, adds scale * dQ/dW_l and dQ/db_l to it on the way.
  void backward(double scale, double* gradient, bool to_input);

  std::vector<int> layer_sizes_;
  Activation activation_;
  std::vector<double> parameters_;
  std::vector<std::size_t> offsets_;
  std::vector<Vector> activations_;  // activations_[l] is a_l, a_0 the input
  std::vector<Vector> deltas_;       // deltas_[l] is dQ/d(pre-activation of layer l)
};

}  // namespace gaitlab
