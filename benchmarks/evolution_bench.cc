// evolution_bench: what evolution costs.
//   1. One humanoid episode (default 40 simulated seconds, the paper's, walk stage so it is
//      never cut short) per registered backend, with the paper's 26-74-26 network: the minimum
//      wall time of --repeats runs, and the real-time factor.
//   2. One generation (default pool 60, the paper's) evaluated at 1 thread and at all cores:
//      evaluations per second and the speed-up (read the ratio, not the milliseconds), and
//      cpu_used, CPU seconds per wall second: on a shared machine a speed-up below the thread
//      count with cpu_used as low shows the cores were busy, not that evaluation scales poorly.
//   3. The bare-engine yardstick of that generation: each of its episodes replayed on the
//      engine's own API (physics/bare_loop.h) with the springs its controller chose, and the
//      generation's time against 1.3 x (that bare time) / threads. The bare loops replay an
//      episode bit for bit (final_com_diff 0), so the gap is what gaitlab adds per step.
// Usage: evolution_bench [--robot FILE] [--backend NAME|all] [--seconds S] [--pool N]
//                        [--repeats R] [--threads N]
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>

#include "apps/cli.h"
#include "evolution/evaluator.h"
#include "evolution/simple_evolution.h"
#include "physics/geometry.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "util/thread_pool.h"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU seconds of the whole process (all threads), to tell a busy machine from poor scaling.
double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

struct BareReplay {
  double wall_s = 0.0;          // the bare loops' timed parts, summed over the episodes
  double final_com_diff = 0.0;  // m, the largest final centre-of-mass gap to gaitlab's run
};

// Runs each genome's walk-stage episode in gaitlab (flat ground, no noise: the paper's
// episode), records the springs its controller chose at every control step, and replays them
// on the bare loop of the backend.
BareReplay bare_replay(const gaitlab::RobotDescription& robot, const std::string& backend,
                       const gaitlab::EvolutionConfig& config,
                       std::span<const gaitlab::Genome> genomes) {
  using namespace gaitlab;
  const BareLoop raw = bare_loop(backend);
  if (raw == nullptr) throw std::invalid_argument("backend '" + backend + "' has no bare loop");
  check_bare_loop_supported(robot);
  const WorldSettings settings = world_settings(config, robot);
  const int steps = static_cast<int>(std::lround(config.episode.seconds / settings.control_dt));
  const std::size_t joints = robot.joints.size();
  Simulation sim(make_backend(backend));
  Controller controller(robot, config.network);
  std::vector<SpringCommand> schedule(static_cast<std::size_t>(steps) * joints);
  BareReplay out;
  for (const Genome& genome : genomes) {
    sim.reset(robot, settings);
    controller.set_parameters(genome);
    controller.set_ground(settings);
    for (int k = 0; k < steps; ++k) {
      controller.act(sim.state(), sim.springs());
      std::copy(sim.springs().begin(), sim.springs().end(),
                schedule.begin() + static_cast<std::ptrdiff_t>(k * joints));
      sim.step();
    }
    const BareLoopRun run = raw(robot, settings, schedule, steps);
    out.wall_s += run.wall_s;
    for (std::size_t b = 0; b < run.com.size(); ++b) {
      const Vec2 c = center_of_mass(robot.bodies[b], sim.state().bodies[b]);
      out.final_com_diff =
          std::max(out.final_com_diff, std::hypot(run.com[b].x - c.x, run.com[b].y - c.y));
    }
  }
  return out;
}

}  // namespace

namespace gaitlab {
namespace {

// One 40 s episode per backend, the fastest of `repeats`.
void time_episodes(const RobotDescription& robot, const EvolutionConfig& config,
                   const std::vector<std::string>& backends, double seconds, int repeats) {
  std::printf("\n%-8s %12s %12s %10s\n", "backend", "episode_ms", "realtime_x", "failed");
  for (const std::string& name : backends) {
    EpisodeRunner runner(robot, name, config);
    SimpleEvolution evo(SimpleEvolutionParams{}, runner.parameter_count(), 1);
    double best = std::numeric_limits<double>::infinity();
    bool failed = false;
    for (int r = 0; r < repeats; ++r) {
      const auto start = Clock::now();
      const EpisodeResult result = runner.run(evo.ask()[0], Stage::kWalk, 1);
      best = std::min(best, seconds_since(start));
      failed = failed || result.failed;
    }
    std::printf("%-8s %12.1f %12.0f %10s\n", name.c_str(), best * 1e3, seconds / best,
                failed ? "yes" : "no");
  }
}

// A generation of `params.pool` genomes on 1 thread and on all; returns the all-threads time.
double time_generation(const RobotDescription& robot, const EvolutionConfig& config,
                       const std::string& gen_backend, const SimpleEvolutionParams& params, int all,
                       int repeats) {
  const int pool = params.pool;
  std::printf("\ngeneration: pool %d on %s, walk stage (full episodes)\n", pool,
              gen_backend.c_str());
  std::printf("%-8s %12s %12s %10s %10s\n", "threads", "gen_s", "evals_per_s", "speedup",
              "cpu_used");
  double single = 0.0, parallel = 0.0;
  for (int t : {1, all}) {
    if (t == 1 && single > 0.0) continue;
    PopulationEvaluator evaluator(robot, gen_backend, config, t);
    SimpleEvolution evo(params, evaluator.parameter_count(), 1);
    double best = std::numeric_limits<double>::infinity();
    double cpu_ratio = 0.0;  // CPU seconds per wall second in the fastest run: the cores we got
    for (int r = 0; r < repeats; ++r) {
      const auto start = Clock::now();
      const double cpu_start = cpu_seconds();
      evaluator.evaluate(evo.ask(), 60, Stage::kWalk);
      const double wall = seconds_since(start);
      if (wall < best) {
        best = wall;
        cpu_ratio = (cpu_seconds() - cpu_start) / wall;
      }
    }
    if (t == 1) single = best;
    parallel = best;
    std::printf("%-8d %12.3f %12.1f %10.2f %10.2f\n", t, best, pool / best, single / best,
                cpu_ratio);
    if (all == 1) break;
  }

  return parallel;
}

}  // namespace
}  // namespace gaitlab

int main(int argc, char** argv) {
  using namespace gaitlab;
  CLI::App app("Times evolution episodes per backend and a generation's parallel speed-up.",
               "evolution_bench");
  std::string robot_path = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";
  std::string backend = "all";
  double seconds = 40.0;
  int pool = 60, repeats = 3, threads = 0;
  app.add_option("--robot", robot_path, "Robot file");
  app.add_option("--backend", backend,
                 "Backend for the episodes, or all (generation: box2d "
                 "or the one given)");
  add_seconds_option(app, seconds, "Simulated seconds per episode (40)");
  app.add_option("--pool", pool, "Genomes per generation (60)")->check(CLI::Range(1, 100000));
  app.add_option("--repeats", repeats, "Runs per measurement; the minimum is kept (3)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--threads", threads, "Threads of the parallel generation (0 = all cores)")
      ->check(number_in(0, kMaxThreads));
  CLI11_PARSE(app, argc, argv);

  try {
    const RobotDescription robot = load_robot(robot_path);
    EvolutionConfig config;  // the paper's: 26-74-26 sigmoid network
    config.episode.seconds = seconds;
    resolve_physics(config, robot);
    std::vector<std::string> backends = backend_names();
    if (backend != "all") backends = {backend};

    std::printf("robot %s, %g s episodes, network hidden %d, %d physics substeps\n",
                robot.name.c_str(), seconds, config.network.hidden[0],
                world_settings(config, robot).substeps);
    time_episodes(robot, config, backends, seconds, repeats);

    const std::string gen_backend = backend == "all" ? "box2d" : backend;
    SimpleEvolutionParams params;
    params.pool = pool;
    params.elite = std::max(1, std::min(params.elite, pool / 2));
    params.mutated = std::min(params.mutated, pool);
    const int all = resolve_threads(threads);
    const double parallel = time_generation(robot, config, gen_backend, params, all, repeats);

    std::printf("\nbare %s: the same %d episodes replayed on the engine's own API\n",
                gen_backend.c_str(), pool);
    // The generation's genomes: the same optimizer, the same seed.
    SimpleEvolution evo(params, Controller(robot, config.network).parameter_count(), 1);
    double bare = std::numeric_limits<double>::infinity();
    double com_diff = 0.0;
    for (int r = 0; r < repeats; ++r) {
      const BareReplay replay = bare_replay(robot, gen_backend, config, evo.ask());
      bare = std::min(bare, replay.wall_s);
      com_diff = replay.final_com_diff;
    }
    const double bound = 1.3 * bare / all;
    std::printf("%12s %14s %10s %14s %16s %8s\n", "bare_gen_s", "final_com_diff", "threads",
                "gen_s", "1.3*bare/threads", "within");
    std::printf("%12.3f %14.2g %10d %14.3f %16.3f %8s\n", bare, com_diff, all, parallel, bound,
                parallel <= bound ? "yes" : "no");
  } catch (const std::exception& e) {
    std::cerr << "evolution_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
