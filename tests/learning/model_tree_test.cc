// The seed paper's model tree: it fits piecewise-linear functions within its memory bound,
// splits only when its error passes the threshold, retargets, and resumes bit-exactly.
#include "learning/model_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "tests/support/allocation_counter.h"
#include "util/random.h"

namespace gaitlab {
namespace {

using Function = std::function<double(const std::vector<double>&)>;

// Streams `n` samples of f at points uniform in [-1, 1]^d into `tree` (the payload: f itself).
void feed(ModelTree& tree, int d, const Function& f, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<double> x(static_cast<std::size_t>(d));
  for (int k = 0; k < n; ++k) {
    for (double& v : x) v = 2.0 * uniform01(rng) - 1.0;
    const double y = f(x);
    tree.add(x, y, std::vector<double>{y});
  }
}

// The RMS error of the tree against f on fresh uniform points.
double test_rms(const ModelTree& tree, int d, const Function& f) {
  std::mt19937_64 rng(12345);
  std::vector<double> x(static_cast<std::size_t>(d));
  double sse = 0.0;
  constexpr int kPoints = 2000;
  for (int k = 0; k < kPoints; ++k) {
    for (double& v : x) v = 2.0 * uniform01(rng) - 1.0;
    const double e = tree.value(x) - f(x);
    sse += e * e;
  }
  return std::sqrt(sse / kPoints);
}

ModelTreeParams small_tree(int max_leaves) {
  ModelTreeParams p;
  p.split_error = 0.01;
  p.max_leaves = max_leaves;
  p.leaf_capacity = 128;
  p.min_split_samples = 32;
  p.ridge = 1e-6;
  return p;
}

// |x|: one linear regression is wrong by 0.25 RMS. The first splits come early, at the middle of
// the first 32 samples' range, not at 0; the leaves that hold the kink split again until their
// error is under the threshold (measured: 6 leaves, RMS 0.0001 on fresh points, 0.0003 on the
// held ones; the bounds are set a few times above).
TEST(ModelTreeTest, FitsAbsoluteValueWithinItsBound) {
  const Function f = [](const std::vector<double>& x) { return std::abs(x[0]); };
  ModelTree tree(small_tree(8), 1, 1);
  feed(tree, 1, f, 2000, 1);
  EXPECT_LE(tree.leaves(), 8);
  EXPECT_GE(tree.leaves(), 2);
  EXPECT_LT(tree.rms_error(), 0.002);
  EXPECT_LT(test_rms(tree, 1, f), 0.001);
}

// A piecewise plane over four quadrants (kinks along both axes): four leaves fit it (measured:
// 4 leaves, RMS 0.005).
TEST(ModelTreeTest, FitsAPiecewisePlaneInTwoDimensions) {
  const Function f = [](const std::vector<double>& x) {
    return std::abs(x[0]) + 2.0 * std::max(0.0, x[1]) - 0.5 * x[1];
  };
  ModelTree tree(small_tree(16), 2, 1);
  feed(tree, 2, f, 6000, 2);
  EXPECT_LE(tree.leaves(), 16);
  EXPECT_GE(tree.leaves(), 4);
  EXPECT_LT(test_rms(tree, 2, f), 0.01);
}

// A function no axis-aligned tree fits exactly (a kink along the diagonal): the tree grows to its
// bound and no further, and the samples it holds stay within leaves x capacity; its memory was
// all taken when it was made.
TEST(ModelTreeTest, NeverExceedsItsMemoryBound) {
  const Function f = [](const std::vector<double>& x) { return std::abs(x[0] + x[1]); };
  ModelTreeParams p = small_tree(12);
  p.split_error = 1e-4;
  ModelTree tree(p, 2, 1);
  const std::size_t bytes = tree.memory_bytes();
  for (int round = 0; round < 10; ++round) {
    feed(tree, 2, f, 1000, 10 + round);
    EXPECT_LE(tree.leaves(), 12);
    EXPECT_LE(tree.samples(), 12 * 128);
  }
  EXPECT_EQ(tree.leaves(), 12);
  EXPECT_EQ(tree.memory_bytes(), bytes);
  EXPECT_LT(test_rms(tree, 2, f), 0.1);  // measured 0.08: 12 leaves along a diagonal kink
}

// No split while the error is under the threshold: a plane stays one leaf.
TEST(ModelTreeTest, APlaneNeedsNoSplit) {
  const Function f = [](const std::vector<double>& x) { return 1.0 + 2.0 * x[0] - 3.0 * x[1]; };
  ModelTree tree(small_tree(16), 2, 1);
  feed(tree, 2, f, 1000, 3);
  EXPECT_EQ(tree.leaves(), 1);
  EXPECT_LT(test_rms(tree, 2, f), 1e-4);
}

// Retargeting gives every stored sample its new y (here three times the payload) and refits.
TEST(ModelTreeTest, RetargetRefitsEveryLeafToTheNewTargets) {
  const Function f = [](const std::vector<double>& x) { return std::abs(x[0]); };
  ModelTree tree(small_tree(8), 1, 1);
  feed(tree, 1, f, 1000, 4);
  tree.retarget([](std::span<const double>, std::span<const double> p) { return 3.0 * p[0]; });
  const Function g = [&](const std::vector<double>& x) { return 3.0 * f(x); };
  EXPECT_LT(test_rms(tree, 1, g), 0.03);  // measured 0.013
}

TEST(ModelTreeTest, AddingDoesNotAllocate) {
  const Function f = [](const std::vector<double>& x) { return std::abs(x[0]) + x[1] * x[1]; };
  ModelTree tree(small_tree(8), 2, 1);
  const std::vector<double> x = {0.3, -0.2}, payload = {1.0};
  feed(tree, 2, f, 10, 5);
  testing::AllocationCounter counter;
  for (int k = 0; k < 3000; ++k) tree.add(x, 0.1 * (k % 7), payload);
  EXPECT_EQ(counter.count(), 0u);
}

// Saved half-way and loaded into a fresh tree, it ends where the uninterrupted one does.
TEST(ModelTreeTest, SavesAndLoadsBitExactly) {
  const Function f = [](const std::vector<double>& x) { return std::abs(x[0]) - x[1]; };
  ModelTree a(small_tree(8), 2, 1), b(small_tree(8), 2, 1), c(small_tree(8), 2, 1);
  feed(a, 2, f, 1500, 6);
  feed(a, 2, f, 1500, 7);
  feed(b, 2, f, 1500, 6);
  ByteWriter saved;
  b.save(saved);
  ByteReader in(saved.bytes());
  c.load(in);
  EXPECT_TRUE(in.at_end());
  feed(c, 2, f, 1500, 7);
  ByteWriter end_a, end_c;
  a.save(end_a);
  c.save(end_c);
  EXPECT_GT(a.leaves(), 1);
  EXPECT_EQ(end_a.bytes(), end_c.bytes());

  ModelTree other(small_tree(4), 3, 1);
  ByteReader again(saved.bytes());
  EXPECT_THROW(other.load(again), CheckpointError);
}

}  // namespace
}  // namespace gaitlab
