// Micro-benchmark of the regression-tree Q policies on the humanoid (26 features + 13 actions):
// one QTreePolicy::act (features, the greedy action by sampling, actuation), once per control
// step, for the seed paper's model tree grown to its bound and for an ensemble fitted by xgboost;
// and one step of the model tree's learning (the target's max, the sample added, its leaf
// refitted). The counters say the tree's size: leaves, trees, and the model tree's memory.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "control/tree_q.h"
#include "learning/model_tree.h"
#include "learning/q_tree.h"
#include "learning/xgboost_fit.h"
#include "robots/loader.h"
#include "util/random.h"

namespace gaitlab {
namespace {

const RobotDescription& humanoid() {
  static const RobotDescription robot =
      load_robot(GAITLAB_SOURCE_DIR "/robots/models/humanoid.toml");
  return robot;
}

constexpr int kFeatures = 26, kActions = 13, kInputs = kFeatures + kActions;

// The humanoid in its initial pose, every body moving a little (seeded).
State moving_state(const RobotDescription& robot) {
  std::mt19937_64 rng(1);
  State s;
  for (const BodyDesc& b : robot.bodies) {
    s.bodies.push_back({b.position.x + 0.1 * uniform01(rng), b.position.y, b.angle,
                        0.1 * uniform01(rng), 0.0, 0.0});
  }
  s.joints.resize(robot.joints.size());
  return s;
}

// A nonlinear target over the inputs, for the trees to have something to split on.
double bumpy(const std::vector<double>& x) {
  double y = 0.0;
  for (int i = 0; i < kInputs; ++i) y += std::abs(x[i] - 0.5) * ((i % 3) - 1.0);
  return y;
}

std::vector<double> random_input(std::mt19937_64& rng) {
  std::vector<double> x(kInputs);
  for (double& v : x) v = uniform01(rng);
  return x;
}

ModelTreeParams bench_tree() {
  ModelTreeParams p;  // the defaults: 64 leaves of 256 samples
  p.split_error = 1e-3;
  return p;
}

// A model tree grown to its 64 leaves.
ModelTree grown_tree() {
  ModelTree tree(bench_tree(), kInputs, kFeatures + 2);
  std::mt19937_64 rng(2);
  const std::vector<double> payload(kFeatures + 2, 0.0);
  for (int k = 0; k < 40'000 && tree.leaves() < bench_tree().max_leaves; ++k) {
    const std::vector<double> x = random_input(rng);
    tree.add(x, bumpy(x), payload);
  }
  return tree;
}

void act_loop(benchmark::State& bench, TreeModel model) {
  const RobotDescription& robot = humanoid();
  QTreePolicy policy(robot, QTreePolicySpec{}, std::move(model));  // 64 sampled actions
  policy.set_ground(WorldSettings{});
  const State s = moving_state(robot);
  std::vector<SpringCommand> springs(robot.joints.size());
  for (auto _ : bench) {
    policy.act(s, springs, {});
    benchmark::DoNotOptimize(springs.data());
  }
}

void BM_ModelTreePolicyAct(benchmark::State& bench) {
  const ModelTree tree = grown_tree();
  bench.counters["leaves"] = tree.leaves();
  bench.counters["tree_MB"] = static_cast<double>(tree.memory_bytes()) / 1e6;
  act_loop(bench, tree.model());
}
BENCHMARK(BM_ModelTreePolicyAct)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// 5000 rows of the bumpy target at random inputs, as xgboost takes them.
struct Rows {
  std::vector<float> inputs, targets;
  Rows() {
    std::mt19937_64 rng(3);
    for (int k = 0; k < 5000; ++k) {
      const std::vector<double> x = random_input(rng);
      for (double v : x) inputs.push_back(static_cast<float>(v));
      targets.push_back(static_cast<float>(bumpy(x)));
    }
  }
};

// learning/configs/fitted_q.toml's ensemble: 50 trees of depth 6, fitted to 5000 rows.
void BM_FittedQPolicyAct(benchmark::State& bench) {
  const Rows rows;
  TreeModel model = fit_xgboost(XgboostParams{}, rows.inputs, kInputs, rows.targets, 1);
  bench.counters["trees"] = static_cast<double>(model.roots.size());
  bench.counters["leaves"] = model.leaf_count();
  act_loop(bench, std::move(model));
}
BENCHMARK(BM_FittedQPolicyAct)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

// One fit of that ensemble at 1 and 2 xgboost threads (learning/q_tree.h: why the learner uses 1).
void BM_XgboostFit(benchmark::State& bench) {
  const Rows rows;
  for (auto _ : bench) {
    benchmark::DoNotOptimize(
        fit_xgboost(XgboostParams{}, rows.inputs, kInputs, rows.targets, bench.range(0)));
  }
}
BENCHMARK(BM_XgboostFit)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// One control step of the model tree's learning, on a full tree (splits no longer happen).
void BM_ModelTreeLearnStep(benchmark::State& bench) {
  QTreeParams params;
  params.tree = bench_tree();
  params.refit_every = 0;
  ModelTreeLearner learner(QTreePolicySpec{}, params, kFeatures, kActions);
  std::mt19937_64 rng(4);
  std::vector<double> s(kFeatures), a(kActions), next(kFeatures);
  const auto draw = [&] {
    for (double& v : s) v = uniform01(rng);
    for (double& v : a) v = uniform01(rng);
    for (double& v : next) v = uniform01(rng);
  };
  for (int k = 0; k < 30'000; ++k) {
    draw();
    learner.learn({s, a, 0.01 * s[0], next, false}, rng);
  }
  bench.counters["leaves"] = learner.tree().leaves();
  for (auto _ : bench) {
    draw();
    learner.learn({s, a, 0.01 * s[0], next, false}, rng);
  }
}
BENCHMARK(BM_ModelTreeLearnStep)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace gaitlab

BENCHMARK_MAIN();
