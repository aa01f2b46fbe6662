// Micro-benchmark of the controller: Controller::act (features, network, actuation) on the
// humanoid, plain and mirrored, and its two main parts alone. One act() runs once per control
// step (60 Hz), so this is the controller's share of an episode.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "control/controller.h"
#include "control/features.h"
#include "control/network.h"
#include "robots/loader.h"

namespace gaitlab {
namespace {

const RobotDescription& humanoid() {
  static const RobotDescription robot =
      load_robot(GAITLAB_SOURCE_DIR "/robots/models/humanoid.toml");
  return robot;
}

// The humanoid near its initial pose, every body moving a little (seeded).
State moving_state(const RobotDescription& robot) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  State s;
  for (const BodyDesc& b : robot.bodies) {
    BodyState bs;
    bs.x = b.position.x + u(rng);
    bs.y = b.position.y + u(rng);
    bs.angle = b.angle + u(rng);
    bs.vx = u(rng);
    bs.vy = u(rng);
    bs.omega = u(rng);
    s.bodies.push_back(bs);
  }
  s.joints.resize(robot.joints.size());
  for (JointState& j : s.joints) j.angle = u(rng);
  return s;
}

std::vector<double> random_weights(int n) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> normal(0.0, 0.3);
  std::vector<double> w(static_cast<std::size_t>(n));
  for (double& x : w) x = normal(rng);
  return w;
}

void BM_ControllerAct(benchmark::State& bench) {
  const RobotDescription& robot = humanoid();
  Controller controller(robot, ControllerSpec{.mirrored = bench.range(0) != 0});
  controller.set_parameters(random_weights(controller.parameter_count()));
  const State state = moving_state(robot);
  std::vector<SpringCommand> springs(robot.joints.size());
  for (auto _ : bench) {
    controller.act(state, springs);
    benchmark::DoNotOptimize(springs.data());
    benchmark::ClobberMemory();
  }
  bench.SetLabel(bench.range(0) != 0 ? "mirrored" : "plain");
}
BENCHMARK(BM_ControllerAct)->Arg(0)->Arg(1)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_Features(benchmark::State& bench) {
  const RobotDescription& robot = humanoid();
  const FeatureExtractor features(robot);
  const State state = moving_state(robot);
  std::vector<double> out(static_cast<std::size_t>(features.size()));
  for (auto _ : bench) {
    features.compute(state, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Features)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_NetworkForward26x74x26(benchmark::State& bench) {
  Network net({26, 74, 26}, Activation::kSigmoid);
  net.set_parameters(random_weights(net.parameter_count()));
  std::vector<double> in(26, 0.1), out(26);
  for (auto _ : bench) {
    net.forward(in, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_NetworkForward26x74x26)->Repetitions(5)->ReportAggregatesOnly(true);

}  // namespace
}  // namespace gaitlab

BENCHMARK_MAIN();
