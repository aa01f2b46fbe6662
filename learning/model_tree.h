// The seed paper's regression tree, grown online: "They start with a simple linear regression on
// the inputs. Whenever the error for the regression exceeds a threshold, presumably because of
// nonlinearities in the function, the system branches, creating two linear regressions. One for
// one half of the input space, and another for the other half."
//
// Each leaf keeps its last `leaf_capacity` samples (x, y and a payload the caller may use to
// recompute y: the transition a Q target came from) and a ridge regression fitted to them
// (Eigen's LDLT of X'X / n + ridge I on the weights, the intercept not shrunk). After each sample
// added to a leaf, the leaf is refitted; when its RMS error passes `split_error` and it holds at
// least `min_split_samples`, it splits in two at the middle of its samples' range along the input
// whose two halves' regressions leave the least squared error (a half needs a quarter of the
// samples, and one more than the inputs, so that its regression is not the ridge's alone), unless
// that error is no less than the leaf's own (then it tries again after another min_split_samples).
// What the paper lacked, and ran out of memory without: a bound. At most `max_leaves` leaves of at
// most `leaf_capacity` samples; all the memory is taken when the tree is made, so adding a sample
// never allocates, and a full tree keeps learning with the leaves it has.
//
// retarget() gives every stored sample a new y from the caller (the paper's other failure, values
// that went stale: "old values didn't correctly take into account new information") and refits
// every leaf.
#pragma once

#include <Eigen/Dense>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "control/tree_q.h"
#include "util/bytes.h"

namespace gaitlab {

struct ModelTreeParams {
  double split_error = 0.05;   // a leaf splits when its samples' RMS error passes this
  int max_leaves = 64;         // the memory bound: leaves
  int leaf_capacity = 256;     // the memory bound: samples per leaf (the oldest replaced)
  int min_split_samples = 64;  // a leaf splits only with at least this many samples
  double ridge = 1e-3;         // ridge penalty on the leaf regressions' weights
  friend bool operator==(const ModelTreeParams&, const ModelTreeParams&) = default;
};

// A TreeModel's arrays, bit-exactly (checkpoints). load throws CheckpointError on a bad one.
void save_tree_model(ByteWriter& out, const TreeModel& model);
TreeModel load_tree_model(ByteReader& in);

class ModelTree {
 public:
  // Over `inputs` values, each sample carrying `payload` values. Throws LearnError on unusable
  // parameters.
  ModelTree(const ModelTreeParams& params, int inputs, int payload);

  double value(std::span<const double> x) const { return model_.value(x); }
  // The tree as a policy's Q function (control/tree_q.h): one tree, linear leaves.
  const TreeModel& model() const { return model_; }

  // Adds a sample to its leaf, refits the leaf and splits it when due. No allocation.
  void add(std::span<const double> x, double y, std::span<const double> payload);
  // For every stored sample, y = target(x, payload), all computed before any is changed; then
  // every leaf is refitted.
  void retarget(
      const std::function<double(std::span<const double>, std::span<const double>)>& target);

  int leaves() const { return model_.leaf_count(); }
  int samples() const;
  std::uint64_t splits() const { return static_cast<std::uint64_t>(leaves() - 1); }
  // The RMS error of every stored sample.
  double rms_error() const;
  // Bytes held: the sample store, the leaves' regressions and the nodes (all of it taken when the
  // tree was made).
  std::size_t memory_bytes() const;

  void save(ByteWriter& out) const;
  // Throws CheckpointError if the state does not fit the parameters and sizes.
  void load(ByteReader& in);

 private:
  // A leaf's rows: x, 1 (the intercept's input), y, payload.
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  using RowMap = Eigen::Map<RowMatrix>;
  using ConstRowMap = Eigen::Map<const RowMatrix>;
  struct Leaf {
    int count = 0;  // rows held
    int next = 0;   // where the next row goes
    int tries = 0;  // rows to add before the next split attempt
  };

  RowMap mutable_rows(int leaf);
  ConstRowMap rows(int leaf) const;
  void push(int leaf, const double* row);
  // The ridge fit of `data`'s rows into `w`; returns their squared error.
  double fit(const Eigen::Ref<const RowMatrix>& data, Eigen::Ref<Eigen::VectorXd> w);
  double refit(int leaf);
  Eigen::Index gather(int leaf, int input, double threshold, bool below);
  void maybe_split(int leaf, double sse);
  void split(int leaf, int input, double threshold);

  ModelTreeParams params_;
  int inputs_, payload_, row_size_;
  TreeModel model_;
  std::vector<Leaf> leaf_;
  std::vector<int> leaf_node_;   // each leaf's node
  std::vector<double> store_;    // max_leaves blocks of leaf_capacity rows
  std::vector<double> scratch_;  // one block: a new row; a splitting leaf's rows
  std::vector<double> new_y_;    // retarget's ys
  RowMatrix data_;               // the rows of one half of a candidate split
  Eigen::MatrixXd gram_;
  Eigen::VectorXd rhs_, weights_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace gaitlab
