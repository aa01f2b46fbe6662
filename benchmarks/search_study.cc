// search_study: the two ways the step cycle search makes a node's world again
// (search/step_cycle.h), replay and restore, side by side per engine: what one node costs at
// each depth (the wall time of expanding a node, per child), and how far restore's world has
// drifted from the exact one (replay's) after each action: the centre of mass's advance and the
// largest difference of any body's position. The path is a seeded random sequence of the
// config's actions, cut where the robot falls. It measures, it does not check.
// Usage: search_study --robot FILE --config FILE [--backend NAME|all] [--depth D] [--seed S]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "search/config.h"
#include "search/step_cycle.h"

namespace gaitlab::bench {
namespace {

struct Options {
  std::string robot, config, backend = "all";
  int depth = 8;
  std::uint64_t seed = 1;
};

// Seconds per child of expanding `node`, and the children.
double expand_seconds(StepCycleProblem& p, const CycleNode& node,
                      std::vector<Successor<CycleNode>>& children) {
  const auto start = std::chrono::steady_clock::now();
  p.expand(node, children);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s / static_cast<double>(std::max<std::size_t>(children.size(), 1));
}

void study(const Options& o, const std::string& backend) {
  const RobotDescription robot = load_robot(o.robot);
  SearchConfig config = load_search_config(o.config);
  resolve_physics(config, robot);
  const WorldSettings world = world_settings(config, robot);
  StepCycleConfig replay_cfg = config.cycle, restore_cfg = config.cycle;
  replay_cfg.successor = WorldRemake::kReplay;
  restore_cfg.successor = WorldRemake::kRestore;
  StepCycleProblem replay(robot, backend, world, replay_cfg);
  StepCycleProblem restore(robot, backend, world, restore_cfg);
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<int> pick(0, replay.actions().size() - 1);
  CycleNode a = replay.root(), b = restore.root();
  std::vector<Successor<CycleNode>> ca, cb;
  std::printf("%-7s %5s %12s %12s %8s %12s %12s\n", "backend", "depth", "replay_ms", "restore_ms",
              "speedup", "advance_err", "position_err");
  for (int d = 1; d <= o.depth && !a.dead; ++d) {
    const double ta = expand_seconds(replay, a, ca);
    const double tb = expand_seconds(restore, b, cb);
    const auto k = static_cast<std::size_t>(pick(rng));
    a = ca[k].node;
    b = cb[k].node;
    // The exact world of the path (replay's) against restore's bodies.
    replay.replay(a.actions);
    const std::vector<BodyState> after = replay.state().bodies;
    double position_err = 0.0;
    for (std::size_t i = 0; i < after.size() && i < b.bodies.size(); ++i) {
      position_err = std::max(position_err,
                              std::hypot(after[i].x - b.bodies[i].x, after[i].y - b.bodies[i].y));
    }
    std::printf("%-7s %5d %12.3f %12.3f %8.2f %12.2e %12.2e\n", backend.c_str(), d, ta * 1e3,
                tb * 1e3, ta / tb, std::abs(a.advance - b.advance), position_err);
  }
}

}  // namespace
}  // namespace gaitlab::bench

int main(int argc, char** argv) {
  CLI::App app(
      "Replay against restore, the step cycle search's two successor functions: cost per "
      "node and restore's drift, per engine.",
      "search_study");
  gaitlab::bench::Options o;
  app.add_option("--robot", o.robot, "Robot file")->required()->check(CLI::ExistingFile);
  app.add_option("--config", o.config, "Search config")->required()->check(CLI::ExistingFile);
  gaitlab::add_backend_option(app, o.backend, true)->required(false);
  app.add_option("--depth", o.depth, "Actions along the path")->check(gaitlab::number_in(1, 100));
  app.add_option("--seed", o.seed, "Seed of the path's actions");
  return gaitlab::run_program(app, argc, argv, [&] {
    const std::vector<std::string> backends =
        o.backend == "all" ? gaitlab::backend_names() : std::vector<std::string>{o.backend};
    for (const std::string& b : backends) gaitlab::bench::study(o, b);
  });
}
