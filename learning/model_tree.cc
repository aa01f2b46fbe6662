#include "learning/model_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "learning/error.h"

namespace gaitlab {
namespace {

void check(const ModelTreeParams& p, int inputs, int payload) {
  const bool ok = p.split_error >= 0.0 && p.max_leaves >= 1 && p.leaf_capacity >= 2 &&
                  p.min_split_samples >= 2 && p.ridge >= 0.0 && inputs >= 1 && payload >= 0;
  if (!ok) throw LearnError("model tree: a parameter out of range");
}

std::vector<int> ints_of(ByteReader& in) {
  const std::uint64_t n = in.u64();
  if (n > (1u << 30)) throw CheckpointError("tree: a bad array length");
  std::vector<int> out(n);
  for (int& v : out) v = static_cast<int>(in.i64());
  return out;
}

void put_ints(ByteWriter& out, std::span<const int> values) {
  out.u64(values.size());
  for (int v : values) out.i64(v);
}

}  // namespace

void save_tree_model(ByteWriter& out, const TreeModel& m) {
  out.i64(m.inputs);
  out.f64(m.base);
  out.u32((m.linear_leaves ? 1u : 0u) | (m.float_splits ? 2u : 0u));
  put_ints(out, m.roots);
  put_ints(out, m.feature);
  out.f64s(m.threshold);
  put_ints(out, m.left);
  put_ints(out, m.right);
  out.f64s(m.leaf_values);
}

TreeModel load_tree_model(ByteReader& in) {
  TreeModel m;
  m.inputs = static_cast<int>(in.i64());
  m.base = in.f64();
  const std::uint32_t flags = in.u32();
  m.linear_leaves = (flags & 1u) != 0;
  m.float_splits = (flags & 2u) != 0;
  m.roots = ints_of(in);
  m.feature = ints_of(in);
  m.threshold = in.f64s();
  m.left = ints_of(in);
  m.right = ints_of(in);
  m.leaf_values = in.f64s();
  try {
    m.check("a saved tree");
  } catch (const Error& e) {
    throw CheckpointError(e.what());
  }
  return m;
}

ModelTree::ModelTree(const ModelTreeParams& params, int inputs, int payload)
    : params_(params), inputs_(inputs), payload_(payload), row_size_(inputs + 2 + payload) {
  check(params, inputs, payload);
  const auto leaves = static_cast<std::size_t>(params.max_leaves);
  const auto block = static_cast<std::size_t>(params.leaf_capacity * row_size_);
  model_.inputs = inputs;
  model_.linear_leaves = true;
  model_.roots = {0};
  for (auto* v : {&model_.feature, &model_.left, &model_.right}) v->reserve(2 * leaves);
  model_.threshold.reserve(2 * leaves);
  model_.leaf_values.reserve(leaves * static_cast<std::size_t>(inputs + 1));
  model_.feature.push_back(-1);
  model_.threshold.push_back(0.0);
  model_.left.push_back(0);
  model_.right.push_back(0);
  model_.leaf_values.assign(static_cast<std::size_t>(inputs + 1), 0.0);
  leaf_.reserve(leaves);
  leaf_.push_back({0, 0, 0});
  leaf_node_.reserve(leaves);
  leaf_node_.push_back(0);
  store_.assign(leaves * block, 0.0);
  scratch_.assign(block, 0.0);
  new_y_.assign(leaves * static_cast<std::size_t>(params.leaf_capacity), 0.0);
  data_.setZero(params.leaf_capacity, row_size_);
  gram_.setZero(inputs + 1, inputs + 1);
  rhs_.setZero(inputs + 1);
  weights_.setZero(inputs + 1);
  // Its storage sized once, and its state set: LDLT(size) leaves its info uninitialised, which
  // moving the tree would then read (UndefinedBehaviorSanitizer's finding).
  ldlt_.compute(Eigen::MatrixXd::Identity(inputs + 1, inputs + 1));
}

ModelTree::RowMap ModelTree::mutable_rows(int leaf) {
  return {store_.data() + static_cast<std::ptrdiff_t>(leaf) * params_.leaf_capacity * row_size_,
          leaf_[leaf].count, row_size_};
}

ModelTree::ConstRowMap ModelTree::rows(int leaf) const {
  return {store_.data() + static_cast<std::ptrdiff_t>(leaf) * params_.leaf_capacity * row_size_,
          leaf_[leaf].count, row_size_};
}

void ModelTree::push(int leaf, const double* row) {
  Leaf& l = leaf_[leaf];
  double* at = store_.data() +
               (static_cast<std::ptrdiff_t>(leaf) * params_.leaf_capacity + l.next) * row_size_;
  std::copy(row, row + row_size_, at);
  l.next = (l.next + 1) % params_.leaf_capacity;
  l.count = std::min(l.count + 1, params_.leaf_capacity);
  l.tries = std::max(0, l.tries - 1);
}

double ModelTree::fit(const Eigen::Ref<const RowMatrix>& data, Eigen::Ref<Eigen::VectorXd> w) {
  const auto n = static_cast<double>(data.rows());
  if (data.rows() == 0) return 0.0;
  const auto x = data.leftCols(inputs_ + 1);
  gram_.noalias() = x.transpose() * x;
  gram_ /= n;
  // The weights are shrunk, the intercept (the last input, 1) is not.
  gram_.diagonal().head(inputs_).array() += params_.ridge;
  rhs_.noalias() = x.transpose() * data.col(inputs_ + 1);
  rhs_ /= n;
  ldlt_.compute(gram_);
  w = ldlt_.solve(rhs_);
  double sse = 0.0;
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    const double e = x.row(i).dot(w) - data(i, inputs_ + 1);
    sse += e * e;
  }
  return sse;
}

double ModelTree::refit(int leaf) {
  Eigen::Map<Eigen::VectorXd> w(
      model_.leaf_values.data() + static_cast<std::ptrdiff_t>(leaf) * (inputs_ + 1), inputs_ + 1);
  return fit(rows(leaf), w);
}

void ModelTree::add(std::span<const double> x, double y, std::span<const double> payload) {
  if (static_cast<int>(x.size()) != inputs_ || static_cast<int>(payload.size()) != payload_) {
    throw LearnError("model tree: a sample of " + std::to_string(x.size()) + " inputs and " +
                     std::to_string(payload.size()) + " payload values, not " +
                     std::to_string(inputs_) + " and " + std::to_string(payload_));
  }
  double* row = scratch_.data();
  std::copy(x.begin(), x.end(), row);
  row[inputs_] = 1.0;
  row[inputs_ + 1] = y;
  std::copy(payload.begin(), payload.end(), row + inputs_ + 2);
  const int leaf = model_.leaf_of(0, x);
  push(leaf, row);
  maybe_split(leaf, refit(leaf));
}

// The rows of `leaf` whose input `input` is below (or not below) `threshold`, copied into data_;
// returns how many.
Eigen::Index ModelTree::gather(int leaf, int input, double threshold, bool below) {
  const ConstRowMap r = rows(leaf);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < r.rows(); ++i) {
    if ((r(i, input) < threshold) == below) data_.row(k++) = r.row(i);
  }
  return k;
}

void ModelTree::maybe_split(int leaf, double sse) {
  const Leaf& l = leaf_[leaf];
  const bool due = l.count >= params_.min_split_samples && l.tries == 0 &&
                   leaves() < params_.max_leaves && std::sqrt(sse / l.count) > params_.split_error;
  if (!due) return;
  // A half's regression must be determined by its samples, not by the ridge alone.
  const Eigen::Index least = std::max(l.count / 4, inputs_ + 1);
  double best = sse;
  int best_input = -1;
  double best_threshold = 0.0;
  for (int j = 0; j < inputs_; ++j) {
    const auto column = rows(leaf).col(j);
    const double threshold = 0.5 * (column.minCoeff() + column.maxCoeff());
    const Eigen::Index below = gather(leaf, j, threshold, true);
    if (below < least || l.count - below < least) continue;
    double total = fit(data_.topRows(below), weights_);
    if (total >= best) continue;
    total += fit(data_.topRows(gather(leaf, j, threshold, false)), weights_);
    if (total < best) {
      best = total;
      best_input = j;
      best_threshold = threshold;
    }
  }
  if (best_input < 0) {
    leaf_[leaf].tries = params_.min_split_samples;  // nothing better: wait for more samples
    return;
  }
  split(leaf, best_input, best_threshold);
}

void ModelTree::split(int leaf, int input, double threshold) {
  const int node = leaf_node_[leaf];
  const int other = leaves();
  const int a = static_cast<int>(model_.feature.size());
  model_.feature[node] = input;
  model_.threshold[node] = threshold;
  model_.left[node] = a;
  model_.right[node] = a + 1;
  for (int l : {leaf, other}) {
    model_.feature.push_back(-1);
    model_.threshold.push_back(0.0);
    model_.left.push_back(l);
    model_.right.push_back(0);
  }
  leaf_node_[leaf] = a;
  leaf_node_.push_back(a + 1);
  const auto first = model_.leaf_values.begin() + static_cast<std::ptrdiff_t>(leaf) * (inputs_ + 1);
  model_.leaf_values.insert(model_.leaf_values.end(), first, first + inputs_ + 1);
  leaf_.push_back({0, 0, 0});
  // The rows again, oldest first, each into its half (so each half's ring keeps their age order).
  const Leaf old = leaf_[leaf];
  const ConstRowMap r = rows(leaf);
  const int start = old.count < params_.leaf_capacity ? 0 : old.next;
  double* saved = scratch_.data();
  for (int k = 0; k < old.count; ++k) {
    const auto row = r.row((start + k) % old.count);
    std::copy(row.data(), row.data() + row_size_,
              saved + static_cast<std::ptrdiff_t>(k) * row_size_);
  }
  leaf_[leaf] = {0, 0, 0};
  for (int k = 0; k < old.count; ++k) {
    const double* row = saved + static_cast<std::ptrdiff_t>(k) * row_size_;
    push(row[input] < threshold ? leaf : other, row);
  }
  refit(leaf);
  refit(other);
}

void ModelTree::retarget(
    const std::function<double(std::span<const double>, std::span<const double>)>& target) {
  std::size_t k = 0;
  for (int leaf = 0; leaf < leaves(); ++leaf) {
    const ConstRowMap r = rows(leaf);
    for (Eigen::Index i = 0; i < r.rows(); ++i) {
      const double* row = r.row(i).data();
      new_y_[k++] = target({row, static_cast<std::size_t>(inputs_)},
                           {row + inputs_ + 2, static_cast<std::size_t>(payload_)});
    }
  }
  k = 0;
  for (int leaf = 0; leaf < leaves(); ++leaf) {
    RowMap r = mutable_rows(leaf);
    for (Eigen::Index i = 0; i < r.rows(); ++i) r(i, inputs_ + 1) = new_y_[k++];
    refit(leaf);
  }
}

int ModelTree::samples() const {
  int n = 0;
  for (const Leaf& l : leaf_) n += l.count;
  return n;
}

double ModelTree::rms_error() const {
  double sse = 0.0;
  int n = 0;
  for (int leaf = 0; leaf < leaves(); ++leaf) {
    const ConstRowMap r = rows(leaf);
    for (Eigen::Index i = 0; i < r.rows(); ++i) {
      const double e =
          value({r.row(i).data(), static_cast<std::size_t>(inputs_)}) - r(i, inputs_ + 1);
      sse += e * e;
      ++n;
    }
  }
  return n > 0 ? std::sqrt(sse / n) : 0.0;
}

std::size_t ModelTree::memory_bytes() const {
  const std::size_t doubles = store_.capacity() + scratch_.capacity() + new_y_.capacity() +
                              model_.threshold.capacity() + model_.leaf_values.capacity() +
                              static_cast<std::size_t>(data_.size());
  const std::size_t ints = model_.feature.capacity() + model_.left.capacity() +
                           model_.right.capacity() + leaf_node_.capacity() + 3 * leaf_.capacity();
  return doubles * sizeof(double) + ints * sizeof(int);
}

void ModelTree::save(ByteWriter& out) const {
  out.i64(payload_);
  save_tree_model(out, model_);
  put_ints(out, leaf_node_);
  for (int leaf = 0; leaf < leaves(); ++leaf) {
    const Leaf& l = leaf_[leaf];
    out.i64(l.count);
    out.i64(l.next);
    out.i64(l.tries);
    const ConstRowMap r = rows(leaf);
    out.f64s({r.data(), static_cast<std::size_t>(r.size())});
  }
}

void ModelTree::load(ByteReader& in) {
  const bool sizes = in.i64() == payload_;
  const TreeModel m = load_tree_model(in);
  std::vector<int> leaf_node = ints_of(in);
  const auto leaves = leaf_node.size();
  const bool fits = sizes && m.inputs == inputs_ && m.linear_leaves && m.roots == model_.roots &&
                    leaves >= 1 && leaves <= static_cast<std::size_t>(params_.max_leaves) &&
                    static_cast<std::size_t>(m.leaf_count()) == leaves;
  if (!fits) throw CheckpointError("model tree: saved for other sizes or another bound");
  std::vector<Leaf> leaf(leaves);
  std::vector<double> store(store_.size(), 0.0);
  for (std::size_t k = 0; k < leaves; ++k) {
    leaf[k] = {static_cast<int>(in.i64()), static_cast<int>(in.i64()), static_cast<int>(in.i64())};
    const std::vector<double> r = in.f64s();
    const bool ok = leaf[k].count >= 0 && leaf[k].count <= params_.leaf_capacity &&
                    leaf[k].next >= 0 && leaf[k].next < params_.leaf_capacity &&
                    r.size() == static_cast<std::size_t>(leaf[k].count * row_size_);
    if (!ok) throw CheckpointError("model tree: a leaf's samples do not fit its capacity");
    std::copy(r.begin(), r.end(),
              store.begin() + static_cast<std::ptrdiff_t>(k) * params_.leaf_capacity * row_size_);
  }
  // Into the reserved arrays, so that later splits still do not allocate.
  const auto assign = [](auto& to, const auto& from) { to.assign(from.begin(), from.end()); };
  assign(model_.feature, m.feature);
  assign(model_.threshold, m.threshold);
  assign(model_.left, m.left);
  assign(model_.right, m.right);
  assign(model_.leaf_values, m.leaf_values);
  assign(leaf_node_, leaf_node);
  assign(leaf_, leaf);
  store_ = std::move(store);
}

}  // namespace gaitlab
