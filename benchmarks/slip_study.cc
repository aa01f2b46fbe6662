// slip_study: where in a stance a controller's feet slide, per engine. The slide is evaluate's
// foot_slip_m (physics/probes.h: the horizontal motion, between two control steps in which the
// foot stays loaded, of the foot's point that was at its contact centroid), split by the time
// since the foot was loaded, the time until it is unloaded, the foot's load as a share of the
// robot's weight, and direction. It measures, it does not check: a walk that slides at touchdown
// wants a different fix from one that drags a foot as it lifts it.
// Usage: slip_study --robot FILE --controller FILE [--backend NAME|all] [--seconds T]
//                   [--anchoring on|off]
#include <CLI/CLI.hpp>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "control/controller.h"
#include "control/controller_file.h"
#include "control/episode.h"
#include "physics/error.h"
#include "physics/probes.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"

namespace gaitlab::bench {
namespace {

// Bins of a share of the slide: edges of the time since loading and until unloading (s), and of
// the load as a share of the weight.
constexpr std::array<double, 3> kTimeEdges = {0.05, 0.15, 0.3};
constexpr std::array<double, 3> kLoadEdges = {0.2, 0.5, 1.0};

std::size_t bin(double value, const std::array<double, 3>& edges) {
  std::size_t i = 0;
  while (i < edges.size() && value >= edges[i]) ++i;
  return i;
}

struct SlipShares {
  double total = 0.0, forward = 0.0, backward = 0.0;
  std::array<double, 4> since_loaded{}, until_unloaded{}, by_load{};
};

// One loaded interval of one foot: each control step's slide, when and at what load.
struct Slide {
  double time, dx, load;
};

class SlipRecorder final : public EpisodeObserver {
 public:
  SlipRecorder(const RobotDescription& robot, const WorldSettings& settings) {
    const double weight = robot.total_mass() * std::hypot(settings.gravity.x, settings.gravity.y);
    for (const int body : foot_bodies(robot)) {
      feet_.push_back(Foot{LoadedFootPoint(body, weight, ProbeOptions{}.load_fraction)});
    }
  }
  void begin(const State& initial, const StepTerms&) override { look(initial); }
  bool observe(const EpisodeStep& step) override {
    look(step.state);
    return true;
  }
  // The stances still loaded at the end count as unloaded then.
  const SlipShares& finish(double end_time) {
    for (Foot& f : feet_) close(f, end_time);
    return shares_;
  }

 private:
  struct Foot {
    LoadedFootPoint point;  // the probes' rule (physics/probes.h)
    bool loaded = false;
    double loaded_at = 0.0;
    std::vector<Slide> stance{};
  };

  void look(const State& s) {
    for (Foot& f : feet_) {
      const LoadedFootPoint::Step step = f.point.observe(s);
      if (step.moved) {
        f.stance.push_back({s.time, step.moved->x, step.load});
      } else if (step.loaded) {
        f.loaded_at = s.time;
      } else if (f.loaded) {
        close(f, s.time);
      }
      f.loaded = step.loaded;
    }
  }

  void close(Foot& f, double unloaded_at) {
    for (const Slide& d : f.stance) {
      const double a = std::abs(d.dx);
      shares_.total += a;
      (d.dx > 0.0 ? shares_.forward : shares_.backward) += a;
      shares_.since_loaded[bin(d.time - f.loaded_at, kTimeEdges)] += a;
      shares_.until_unloaded[bin(unloaded_at - d.time, kTimeEdges)] += a;
      shares_.by_load[bin(d.load, kLoadEdges)] += a;
    }
    f.stance.clear();
  }

  std::vector<Foot> feet_;
  SlipShares shares_;
};

void print_row(const char* what, const std::array<double, 4>& m, const char* edges) {
  std::printf("  %-22s %7.3f %7.3f %7.3f %7.3f   (%s)\n", what, m[0], m[1], m[2], m[3], edges);
}

void study(const RobotDescription& robot, const ControllerFile& file, const std::string& backend,
           double seconds, bool anchoring) {
  WorldSettings settings = world_for(robot);
  settings.anchoring.enabled = anchoring;
  Controller controller(robot, file.spec);
  controller.set_parameters(file.weights);
  Episode episode(robot, make_backend(backend));
  EpisodeSettings length;
  length.seconds = seconds;
  SlipRecorder recorder(robot, settings);
  std::vector<EpisodeObserver*> observers{&recorder};
  const EpisodeOutcome outcome = episode.run(&controller, settings, length, 0, observers);
  if (outcome.failed) throw SimulationError(outcome.error);
  const SlipShares& s = recorder.finish(episode.simulation().state().time);
  std::printf("%s, anchoring %s: %.3f m slid while loaded (%.3f forward, %.3f back)\n",
              backend.c_str(), anchoring ? "on" : "off", s.total, s.forward, s.backward);
  print_row("since loaded", s.since_loaded, "< 50 ms, < 150 ms, < 300 ms, later");
  print_row("until unloaded", s.until_unloaded, "< 50 ms, < 150 ms, < 300 ms, earlier");
  print_row("load / weight", s.by_load, "< 0.2, < 0.5, < 1, more");
}

}  // namespace
}  // namespace gaitlab::bench

int main(int argc, char** argv) {
  using namespace gaitlab;
  CLI::App app{
      "Where in a stance a controller's feet slide: evaluate's foot slip split by phase, load and "
      "direction, per engine."};
  std::string robot_file, controller_file, backend = "all";
  double seconds = 40.0;
  bool anchoring = false;
  app.add_option("--robot", robot_file, "Robot file (TOML)")->required()->check(CLI::ExistingFile);
  app.add_option("--controller", controller_file, "Controller file (from evolve)")
      ->required()
      ->check(CLI::ExistingFile);
  add_backend_option(app, backend, /*allow_all=*/true)->required(false)->capture_default_str();
  add_seconds_option(app, seconds, "Simulated seconds (default 40)");
  add_anchoring_option(app, anchoring);
  return run_program(app, argc, argv, [&] {
    const RobotDescription robot = load_robot(robot_file);
    const ControllerFile file = load_controller(controller_file, robot);
    const std::vector<std::string> names =
        backend == "all" ? backend_names() : std::vector<std::string>{backend};
    for (const std::string& name : names) bench::study(robot, file, name, seconds, anchoring);
  });
}
