// evaluate: scores a controller in one episode per engine, as the campaign counts (does it
// stand 40 s, how far does it go, how often do the feet change places, do its feet slide),
// evolution/score.h: one row per engine, so a controller's transfer is one command.
//   evaluate --robot FILE --backend NAME|all --controller FILE [--anchoring on|off]
//            [--seconds T] [--config FILE] [--hysteresis M] [--stride RAD]
//            [--engine-option ENGINE.KEY=VALUE ...] [--json]
// --config takes the world (physics) and the fitness's head fraction and foot rules from an
// evolution config, e.g. a run folder's config.toml; without it, the defaults evolve uses.
// The episode starts from the config's [episode] stride pose (control/start_pose.h) when it
// has one; --stride overrides it (0 = the description's pose). --anchoring, when given,
// overrides the world's foot anchoring; the episode has no noise.
#include <algorithm>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "apps/cli.h"
#include "control/controller_file.h"
#include "evolution/config.h"
#include "evolution/fitness.h"
#include "evolution/score.h"
#include "physics/error.h"
#include "physics/registry.h"
#include "robots/loader.h"

namespace gaitlab {
namespace {

struct Options {
  std::string robot, backend, controller, config;
  double seconds = 40.0;
  std::optional<double> hysteresis;
  std::optional<double> stride;
  std::optional<bool> anchoring;
  std::vector<std::string> engine_options;
  bool json = false;
};

struct Row {
  std::string backend;
  bool anchoring = false;
  EpisodeScore score;
};

// A figure a robot may not have (no head: no upright time): null.
nlohmann::ordered_json optional_json(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

// The same for the table: "-".
std::string optional_text(const std::optional<double>& v) {
  if (!v) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << *v;
  return s.str();
}

nlohmann::ordered_json to_json(const Row& r, const RobotDescription& robot, double stride) {
  const EpisodeScore& s = r.score;
  nlohmann::ordered_json out{{"robot", robot.name},
                             {"backend", r.backend},
                             {"anchoring", r.anchoring},
                             {"seconds", s.seconds},
                             {"upright_s", optional_json(s.upright_s)},
                             {"head_high_s", optional_json(s.head_high_s)},
                             {"distance_m", s.distance_m},
                             {"min_x_m", s.min_x_m},
                             {"foot_changes", s.foot_changes},
                             {"steps", s.steps},
                             {"foot_slip_m", s.foot_slip_m},
                             {"airborne_s", s.airborne_s},
                             {"energy_j", s.energy_j},
                             {"failed", s.failed}};
  if (s.failed) out["error"] = s.error;
  if (stride != 0.0) out["stride_rad"] = stride;
  return out;
}

void print_table(const std::vector<Row>& rows, const RobotDescription& robot,
                 const StepTermsConfig& terms, double stride) {
  std::cout << robot.name << ", " << std::fixed << std::setprecision(2)
            << rows.front().score.seconds << " s"
            << (stride != 0.0 ? ", stride " + std::to_string(stride) + " rad" : "")
            << "; upright: head above " << std::setprecision(0) << 100 * terms.head_height_fraction
            << "% until it first drops; changes: the feet passing by " << std::setprecision(2)
            << terms.foot_hysteresis << " m; steps: changes moving the front foot "
            << terms.step_min_advance << " m past the last step\n";
  std::cout << std::left << std::setw(8) << "backend" << std::setw(7) << "anchor" << std::right
            << std::setw(9) << "upright" << std::setw(9) << "high s" << std::setw(11) << "distance"
            << std::setw(9) << "changes" << std::setw(7) << "steps" << std::setw(10) << "slip m"
            << std::setw(10) << "air s" << std::setw(10) << "energy J"
            << "  failed\n";
  for (const Row& r : rows) {
    const EpisodeScore& s = r.score;
    std::cout << std::left << std::setw(8) << r.backend << std::setw(7)
              << (r.anchoring ? "on" : "off") << std::right << std::setprecision(2) << std::setw(9)
              << optional_text(s.upright_s) << std::setw(9) << optional_text(s.head_high_s)
              << std::setw(11) << s.distance_m << std::setw(9) << s.foot_changes << std::setw(7)
              << s.steps << std::setw(10) << s.foot_slip_m << std::setw(10) << s.airborne_s
              << std::setprecision(0) << std::setw(10) << s.energy_j << "  "
              << (s.failed ? "yes: " + s.error : "no") << "\n";
  }
}

void run(const Options& o) {
  const RobotDescription robot = load_robot(o.robot);
  EvolutionConfig config;
  if (!o.config.empty()) config = load_config(o.config);
  WorldSettings world = world_settings(config, robot);
  apply_engine_options(o.engine_options, world);
  if (o.anchoring) world.anchoring.enabled = *o.anchoring;
  const std::unique_ptr<Policy> controller =
      make_policy(load_controller(o.controller, robot), robot);
  StepTermsConfig terms = step_terms_config(config.fitness);
  if (o.hysteresis) terms.foot_hysteresis = *o.hysteresis;
  // The episode as evolution runs it, without its noise: one deterministic episode.
  EpisodeSettings episode;
  episode.seconds = o.seconds;
  episode.stride = o.stride.value_or(config.episode.stride);
  const std::vector<std::string> backends =
      o.backend == "all" ? backend_names() : std::vector<std::string>{o.backend};
  std::vector<Row> rows;
  for (const std::string& backend : backends) {
    Episode loop(robot, make_backend(backend), terms);
    rows.push_back(
        {backend, world.anchoring.enabled, score_episode(loop, *controller, world, episode)});
  }
  if (o.json) {
    nlohmann::ordered_json out = nlohmann::ordered_json::array();
    for (const Row& r : rows) out.push_back(to_json(r, robot, episode.stride));
    std::cout << out.dump(2) << "\n";
  } else {
    print_table(rows, robot, terms, episode.stride);
  }
  // A score of an episode the engine could not simulate (a blow-up, a non-finite state) is no
  // score: the rows are printed, and the program fails with the first one's error.
  const auto failed =
      std::find_if(rows.begin(), rows.end(), [](const Row& r) { return r.score.failed; });
  if (failed != rows.end()) {
    const auto count =
        std::count_if(rows.begin(), rows.end(), [](const Row& r) { return r.score.failed; });
    throw SimulationError("the episode failed on " + std::to_string(count) + " of " +
                          std::to_string(rows.size()) +
                          " engines; the first: " + failed->score.error);
  }
}

}  // namespace
}  // namespace gaitlab

int main(int argc, char** argv) {
  using namespace gaitlab;
  Options o;
  CLI::App app{
      "Scores a controller in one episode on each engine: time upright, distance, foot "
      "changes and steps, foot slip, time airborne, energy.",
      "evaluate"};
  app.add_option("--robot", o.robot, "Robot file (TOML)")->required()->check(CLI::ExistingFile);
  add_backend_option(app, o.backend, true);
  app.add_option("--controller", o.controller, "Controller file (from evolve or learn)")
      ->required()
      ->check(CLI::ExistingFile);
  add_seconds_option(app, o.seconds, "Simulated seconds (default 40, the paper's episode)");
  app.add_option("--config", o.config,
                 "Evolution config (e.g. RUN/config.toml) for the world and the fitness rules")
      ->check(CLI::ExistingFile);
  const std::map<std::string, bool> on_off{{"on", true}, {"off", false}};
  app.add_option("--anchoring", o.anchoring,
                 "Foot anchoring: on|off (default: the config's or the robot's world, off)")
      ->transform(CLI::CheckedTransformer(on_off, CLI::ignore_case));
  add_engine_options(app, o.engine_options);
  app.add_option("--hysteresis", o.hysteresis,
                 "Metres the feet must pass each other by to count a change (default: the "
                 "config's foot_switch_hysteresis; at most 10 m)")
      ->check(number_in(0.0, 10.0));
  app.add_option("--stride", o.stride,
                 "Start with the hips at +-RAD/2 (control/start_pose.h; default: the config's "
                 "[episode] stride, 0 = the description's pose; -1 to 1, as there)")
      ->check(number_in(-1.0, 1.0));
  app.add_flag("--json", o.json, "Print a JSON array, one object per engine");
  return run_program(app, argc, argv, [&] { run(o); });
}
