// The one place gaitlab calls xgboost (its C API, Debian's libxgboost-dev): a regression-tree
// ensemble fitted to rows of inputs and targets by gradient boosting, returned as a
// control/tree_q.h TreeModel (constant leaves, float splits: xgboost's own rules), so that the
// policy, its file and every program that runs it need no xgboost. The fit is deterministic:
// tree_method "exact" (every split point of every input tried, no sketch, no sampling: subsample
// and colsample 1), a fixed seed; tests/learning/q_tree_test.cc checks that 1 and 2 threads give
// the same model bit for bit, and that the TreeModel made from xgboost's JSON reproduces the
// targets it was fitted to.
#pragma once

#include <span>

#include "control/tree_q.h"

namespace gaitlab {

struct XgboostParams {
  int trees = 50;  // boosting rounds, one tree each
  int max_depth = 6;
  double eta = 0.3;               // shrinkage of each tree's leaves
  double lambda = 1.0;            // L2 penalty on leaf values
  double min_child_weight = 1.0;  // the least samples (hessian) a leaf may hold
};

// Fits `params.trees` trees to `inputs` (rows of `columns` values, row-major, as float32, which
// xgboost takes) and `targets` (one per row), starting from their mean (base). `threads` >= 1.
// Throws LearnError if xgboost reports an error.
TreeModel fit_xgboost(const XgboostParams& params, std::span<const float> inputs, int columns,
                      std::span<const float> targets, int threads);

}  // namespace gaitlab
