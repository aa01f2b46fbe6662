// robustness: how far controllers walk, and how often they fall, on a fixed, seeded set of
// unseen terrains at several amplitudes, with optional noise, per backend (the measurement
// behind the terrain curriculum: a controller evolved with it against one evolved on flat
// ground, on the same grounds).
//
//   robustness --robot FILE --controller FILE [--controller FILE ...] --backend NAME|all
//              [--amplitudes 0,0.02,0.05] [--terrains 5] [--seed 1000] [--seconds 20]
//              [--feature-noise S] [--torque-noise S] [--anchoring on|off] [--json]
//              [--plot OUT.svg]
//
// Terrain k of amplitude A: generate_terrain with seed splitmix64(seed + k) (the same k for
// every amplitude, so a larger A is the same ground made bumpier), the other parameters at
// their defaults. The evolution's terrains come from derive_seed(run seed, kTerrain, g, k);
// with the default --seed these are other grounds. Noise (per control step, Box-Muller on
// std::mt19937_64 seeded from (seed, k, episode), so reproducible): N(0, S) on each feature,
// N(0, S) N m on each joint.
// Per episode: distance = (min over bodies of x at the end) - (the same at the start), the
// fitness's measure, taken at the fall if there is one; a fall = the head's height above the
// ground under it drops below 90% of its start value (the episode ends there).
// Output: a table (mean distance, falls of N, per backend, controller and amplitude); --json: a
// JSON array of {backend, controller, amplitude, terrains, mean_distance_m, min_distance_m,
// falls, failed, mean_time_s}; --plot OUT.svg: a gnuplot SVG of mean distance against
// amplitude, one line per (backend, controller), with its data and script beside it
// (OUT.svg.dat, OUT.svg.gp) to redraw it.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "apps/cli.h"
#include "apps/report/gnuplot.h"
#include "control/controller.h"
#include "control/controller_file.h"
#include "physics/registry.h"
#include "physics/simulation.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/random.h"

namespace gaitlab {
namespace {

struct Options {
  std::string robot;
  std::vector<std::string> controllers;
  std::string backend;
  std::vector<double> amplitudes = {0.0, 0.02, 0.05};
  int terrains = 5;
  std::uint64_t seed = 1000;
  double seconds = 20.0;
  double feature_noise = 0.0;
  double torque_noise = 0.0;
  bool anchoring = false;
  std::vector<std::string> engine_options;  // --engine-option ENGINE.KEY=VALUE
  bool json = false;
  std::string plot;
};

struct Row {
  std::string backend, controller;
  double amplitude = 0.0;
  int terrains = 0;
  double mean_distance = 0.0, min_distance = 0.0, mean_time = 0.0;
  int falls = 0;
  int failed = 0;  // physics blow-ups
};

struct Trial {
  double distance = 0.0, time = 0.0;
  bool fell = false, failed = false;
};

// Ends the episode when the head drops below 90% of its start height above the ground under
// it (a fall, on a terrain too), and keeps how far the least x got.
class FallWatch final : public EpisodeObserver {
 public:
  FallWatch(const RobotDescription& robot, const WorldSettings& settings)
      : head_(robot.body_with_role(BodyRole::kHead)), settings_(settings) {}
  void begin(const State& initial, const StepTerms& terms) override {
    threshold_ = 0.9 * head_height(initial);
    start_x_ = terms.min_x;
  }
  bool observe(const EpisodeStep& step) override {
    trial.time = step.state.time;
    trial.distance = step.terms.min_x - start_x_;
    trial.fell = head_height(step.state) < threshold_;
    return !trial.fell;
  }
  Trial trial;

 private:
  double head_height(const State& s) const {
    return head_ < 0 ? 1.0 : s.bodies[head_].y - settings_.ground_at(s.bodies[head_].x);
  }
  int head_;
  const WorldSettings& settings_;
  double threshold_ = 0.0, start_x_ = 0.0;
};

Trial run_trial(Episode& episode, Controller& controller, const WorldSettings& settings,
                const Options& o, std::uint64_t noise_seed) {
  EpisodeSettings noise;
  noise.seconds = o.seconds;
  noise.feature_noise = o.feature_noise;
  noise.torque_noise = o.torque_noise;
  FallWatch watch(episode.robot(), settings);
  const EpisodeOutcome outcome = episode.run(&controller, settings, noise, noise_seed, {&watch});
  if (outcome.failed) {
    watch.trial.failed = true;
    watch.trial.fell = true;
  }
  return watch.trial;
}

// A controller's short name: its folder and file name ("runs/flat/best.controller.toml" ->
// "flat/best.controller.toml"), so that the best controllers of two runs stay apart.
std::string label(const std::string& path) {
  const std::filesystem::path p(path);
  const std::string dir = p.parent_path().filename().string();
  return dir.empty() ? p.filename().string() : dir + "/" + p.filename().string();
}

void write_plot(const std::string& path, const std::vector<Row>& rows) {
  // Data blocks per (backend, controller), then gnuplot to SVG.
  std::vector<std::string> series;
  std::ostringstream data;
  for (const Row& r : rows) {
    const std::string name = r.backend + " " + label(r.controller);
    if (series.empty() || series.back() != name) {
      if (!series.empty()) data << "\n\n";
      series.push_back(name);
    }
    data << r.amplitude << ' ' << r.mean_distance << ' ' << r.falls << '\n';
  }
  const std::filesystem::path svg = std::filesystem::absolute(path);
  const std::filesystem::path dat = svg.string() + ".dat";
  const std::filesystem::path gp = svg.string() + ".gp";
  write_file_atomically(dat, data.str());
  std::ostringstream script;
  script << "set terminal svg size 800,500 dynamic background '#ffffff'\n"
         << "set output " << report::gnuplot_string(svg.string()) << "\n"
         << "set title 'Distance walked on unseen terrains'\n"
         << "set xlabel 'terrain amplitude (m)'\nset ylabel 'mean distance (m)'\n"
         << "set key outside right\nset grid\n"
         << "plot ";
  for (std::size_t i = 0; i < series.size(); ++i) {
    script << (i ? ", " : "") << "'" << dat.string() << "' index " << i
           << " using 1:2 with linespoints title '" << series[i] << "'";
  }
  script << "\n";
  report::draw_plots(script.str(), gp, gp.string() + ".log", std::span(&svg, 1));
}

void run(const Options& o) {
  const RobotDescription robot = load_robot(o.robot);
  std::vector<std::string> backends;
  if (o.backend == "all") {
    backends = backend_names();
  } else {
    backends.push_back(o.backend);
  }
  std::vector<ControllerFile> files;
  for (const std::string& c : o.controllers) files.push_back(load_controller(c, robot));
  std::vector<Row> rows;
  for (const std::string& backend : backends) {
    Episode episode(robot, make_backend(backend));
    for (std::size_t c = 0; c < files.size(); ++c) {
      Controller controller(robot, files[c].spec);
      controller.set_parameters(files[c].weights);
      for (double amplitude : o.amplitudes) {
        Row row{backend, o.controllers[c], amplitude, o.terrains};
        row.min_distance = std::numeric_limits<double>::infinity();
        for (int k = 0; k < o.terrains; ++k) {
          WorldSettings settings = world_for(robot);
          apply_engine_options(o.engine_options, settings);
          settings.anchoring.enabled = o.anchoring;
          TerrainParams p;
          p.seed = splitmix64(o.seed + static_cast<std::uint64_t>(k));
          p.amplitude = amplitude;
          settings.terrain = generate_terrain(p);
          const Trial e =
              run_trial(episode, controller, settings, o, splitmix64(p.seed ^ 0x6e6f697365ULL));
          row.mean_distance += e.distance / o.terrains;
          row.min_distance = std::min(row.min_distance, e.distance);
          row.mean_time += e.time / o.terrains;
          row.falls += e.fell ? 1 : 0;
          row.failed += e.failed ? 1 : 0;
        }
        rows.push_back(row);
      }
    }
  }
  if (o.json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const Row& r : rows) {
      out.push_back({{"backend", r.backend},
                     {"controller", r.controller},
                     {"amplitude", r.amplitude},
                     {"terrains", r.terrains},
                     {"mean_distance_m", r.mean_distance},
                     {"min_distance_m", r.min_distance},
                     {"falls", r.falls},
                     {"failed", r.failed},
                     {"mean_time_s", r.mean_time}});
    }
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << "robustness: " << robot.name << ", " << o.terrains
              << " terrains per amplitude (seed " << o.seed << "), " << o.seconds
              << " s, feature noise " << o.feature_noise << ", torque noise " << o.torque_noise
              << " N m\n";
    std::cout << std::left << std::setw(8) << "backend" << std::setw(32) << "controller"
              << std::right << std::setw(10) << "amplitude" << std::setw(12) << "mean dist"
              << std::setw(11) << "min dist" << std::setw(8) << "falls" << std::setw(10) << "mean t"
              << "\n";
    for (const Row& r : rows) {
      std::string name = label(r.controller);
      if (name.size() > 31) name = name.substr(name.size() - 31);
      std::cout << std::left << std::setw(8) << r.backend << std::setw(32) << name << std::right
                << std::fixed << std::setprecision(3) << std::setw(10) << r.amplitude
                << std::setw(12) << r.mean_distance << std::setw(11) << r.min_distance
                << std::setw(5) << r.falls << "/" << std::setw(2) << r.terrains
                << std::setprecision(1) << std::setw(10) << r.mean_time << "\n";
    }
  }
  if (!o.plot.empty()) write_plot(o.plot, rows);
}

}  // namespace
}  // namespace gaitlab

int main(int argc, char** argv) {
  using namespace gaitlab;
  Options o;
  CLI::App app{
      "Distance walked and falls of controllers over a fixed, seeded set of unseen "
      "terrains at several amplitudes, with optional noise, per backend.",
      "robustness"};
  app.add_option("--robot", o.robot, "Robot file (TOML)")->required()->check(CLI::ExistingFile);
  app.add_option("--controller", o.controllers, "Controller file(s); repeat to compare")
      ->required()
      ->check(CLI::ExistingFile);
  add_backend_option(app, o.backend, true);
  app.add_option("--amplitudes", o.amplitudes,
                 "Terrain amplitudes in metres, each 0 to 10 (default 0,0.02,0.05)")
      ->delimiter(',')
      ->check(number_in(0.0, 10.0));
  app.add_option("--terrains", o.terrains, "Terrains per amplitude (default 5)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--seed", o.seed, "Seed of the terrain set (default 1000)");
  add_seconds_option(app, o.seconds, "Seconds per episode (default 20)");
  app.add_option("--feature-noise", o.feature_noise,
                 "Std dev of noise on each feature, at most 100")
      ->check(number_in(0.0, 100.0));
  app.add_option("--torque-noise", o.torque_noise,
                 "Std dev of a torque per joint (N m), at most 10000")
      ->check(number_in(0.0, 1e4));
  add_anchoring_option(app, o.anchoring);
  add_engine_options(app, o.engine_options);
  app.add_flag("--json", o.json, "Print a JSON array instead of a table");
  app.add_option("--plot", o.plot, "Write a gnuplot SVG of distance against amplitude")
      ->check(writable_file());
  return run_program(app, argc, argv, [&] { run(o); });
}
