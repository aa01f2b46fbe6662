#include "learning/xgboost_fit.h"

#include <xgboost/c_api.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <string>

#include "learning/error.h"
#include "util/format.h"

namespace gaitlab {
namespace {

void ok(int status, const char* what) {
  if (status != 0) throw LearnError(std::string("xgboost: ") + what + ": " + XGBGetLastError());
}

// Frees xgboost's handles however the fit ends.
struct Handles {
  DMatrixHandle data = nullptr;
  BoosterHandle booster = nullptr;
  ~Handles() {
    if (booster != nullptr) XGBoosterFree(booster);
    if (data != nullptr) XGDMatrixFree(data);
  }
};

// Appends the tree of xgboost's JSON `tree` to `m`, its nodes numbered depth first from `node`
// (so that children come after their parent, whatever xgboost's numbering).
int append_node(const nlohmann::json& tree, int node, TreeModel& m) {
  const int at = static_cast<int>(m.feature.size());
  const int left = tree["left_children"][node].get<int>();
  // xgboost keeps floats: the value through float is exactly the one it uses.
  const auto condition =
      static_cast<double>(static_cast<float>(tree["split_conditions"][node].get<double>()));
  m.feature.push_back(-1);
  m.threshold.push_back(0.0);
  m.left.push_back(0);
  m.right.push_back(0);
  if (left < 0) {
    m.left[at] = static_cast<int>(m.leaf_values.size());
    m.leaf_values.push_back(condition);
    return at;
  }
  m.feature[at] = tree["split_indices"][node].get<int>();
  m.threshold[at] = condition;
  const int l = append_node(tree, left, m);
  const int r = append_node(tree, tree["right_children"][node].get<int>(), m);
  m.left[at] = l;
  m.right[at] = r;
  return at;
}

TreeModel model_of(const std::string& json, int columns) {
  const nlohmann::json j = nlohmann::json::parse(json);
  const nlohmann::json& learner = j["learner"];
  TreeModel m;
  m.inputs = columns;
  m.float_splits = true;
  m.base = static_cast<double>(static_cast<float>(
      std::stod(learner["learner_model_param"]["base_score"].get<std::string>())));
  for (const nlohmann::json& tree : learner["gradient_booster"]["model"]["trees"]) {
    m.roots.push_back(append_node(tree, 0, m));
  }
  m.check("xgboost's model");
  return m;
}

}  // namespace

TreeModel fit_xgboost(const XgboostParams& p, std::span<const float> inputs, int columns,
                      std::span<const float> targets, int threads) {
  const auto rows = static_cast<bst_ulong>(targets.size());
  if (columns < 1 || rows == 0 || inputs.size() != rows * static_cast<std::size_t>(columns)) {
    throw LearnError("xgboost fit: " + std::to_string(inputs.size()) + " inputs for " +
                     std::to_string(rows) + " rows of " + std::to_string(columns));
  }
  const double mean =
      std::accumulate(targets.begin(), targets.end(), 0.0) / static_cast<double>(rows);
  Handles h;
  ok(XGDMatrixCreateFromMat_omp(inputs.data(), rows, static_cast<bst_ulong>(columns), NAN, &h.data,
                                threads),
     "the data");
  ok(XGDMatrixSetFloatInfo(h.data, "label", targets.data(), rows), "the labels");
  ok(XGBoosterCreate(&h.data, 1, &h.booster), "the booster");
  const std::pair<const char*, std::string> settings[] = {
      {"objective", "reg:squarederror"},
      {"tree_method", "exact"},
      {"max_depth", std::to_string(p.max_depth)},
      {"eta", format_toml_double(p.eta)},
      {"lambda", format_toml_double(p.lambda)},
      {"min_child_weight", format_toml_double(p.min_child_weight)},
      {"subsample", "1"},
      {"colsample_bytree", "1"},
      {"base_score", format_toml_double(mean)},
      {"seed", "0"},
      {"nthread", std::to_string(threads)},
      {"verbosity", "0"},
  };
  for (const auto& [key, value] : settings) {
    ok(XGBoosterSetParam(h.booster, key, value.c_str()), key);
  }
  for (int round = 0; round < p.trees; ++round) {
    ok(XGBoosterUpdateOneIter(h.booster, round, h.data), "a boosting round");
  }
  bst_ulong length = 0;
  const char* buffer = nullptr;
  ok(XGBoosterSaveModelToBuffer(h.booster, R"({"format": "json"})", &length, &buffer),
     "saving the model");
  return model_of(std::string(buffer, length), columns);
}

}  // namespace gaitlab
