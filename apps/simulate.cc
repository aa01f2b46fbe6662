// simulate: runs any robot or scene on any backend, passive or driven by a controller file,
// and reports where every body ended up (a table, or one JSON object with --json). With
// --list-backends it prints the registered backends' names instead, one per line, so that
// scripts get the list from the program rather than writing it out by hand.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "apps/cli.h"
#include "apps/viz/trajectory.h"
#include "control/controller.h"
#include "control/controller_file.h"
#include "control/episode.h"
#include "control/switching_policy.h"
#include "physics/error.h"
#include "physics/registry.h"
#include "physics/simulation.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/format.h"

namespace gaitlab {
namespace {

struct Options {
  std::string robot;
  std::string backend;
  double seconds = 5.0;
  std::vector<std::string> controllers;  // FILE or NAME=FILE
  std::string switches;                  // --switch T:NAME,...
  bool anchoring = false;
  TerrainParams terrain;
  std::vector<std::string> engine_options;  // --engine-option ENGINE.KEY=VALUE
  std::string trajectory;
  bool json = false;
  bool list_backends = false;
};

// The trajectory file (format in apps/TRAJECTORY.md): what render needs to draw the episode.
void write_trajectory_header(std::ostringstream& out, const Options& o,
                             const RobotDescription& robot, const WorldSettings& settings) {
  TrajectoryInfo info;
  info.robot = std::filesystem::absolute(o.robot);
  info.robot_hash = robot.hash;
  info.backend = o.backend;
  info.control_dt = settings.control_dt;
  info.anchoring = settings.anchoring.enabled;
  info.ground_height = settings.ground_height;
  info.terrain = settings.terrain.params();
  gaitlab::write_trajectory_header(out, info, robot);
}

// Writes the trajectory as the episode goes: the header and the start state, then a row per
// control step.
class TrajectoryWriter final : public EpisodeObserver {
 public:
  TrajectoryWriter(const Options& o, const RobotDescription& robot, const WorldSettings& settings)
      : options_(o), robot_(robot), settings_(settings) {
    text_ << std::setprecision(9);
  }
  void begin(const State& initial, const StepTerms&) override {
    write_trajectory_header(text_, options_, robot_, settings_);
    gaitlab::write_trajectory_row(text_, robot_, initial);
  }
  bool observe(const EpisodeStep& step) override {
    gaitlab::write_trajectory_row(text_, robot_, step.state);
    return true;
  }
  std::ostringstream& text() { return text_; }

 private:
  const Options& options_;
  const RobotDescription& robot_;
  const WorldSettings& settings_;
  std::ostringstream text_;
};

// What the engine said about itself in the episode (physics/engine_messages.h): how many
// messages, and the first.
nlohmann::ordered_json engine_messages_json(const Simulation& sim) {
  const EngineMessages& m = sim.backend().engine_messages();
  nlohmann::ordered_json out{{"count", m.count}};
  if (m.count > 0) out["first"] = m.first;
  return out;
}

void print_json(const Options& o, const RobotDescription& robot, const Simulation& sim, long steps,
                double wall_s) {
  nlohmann::ordered_json bodies = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const BodyState& s = sim.state().bodies[i];
    bodies.push_back({{"name", robot.bodies[i].name},
                      {"x", s.x},
                      {"y", s.y},
                      {"angle", s.angle},
                      {"vx", s.vx},
                      {"vy", s.vy},
                      {"omega", s.omega}});
  }
  // The last step's contacts: with the ground, and between bodies (State::body_contacts).
  nlohmann::ordered_json contacts = nlohmann::ordered_json::array();
  for (const ContactPoint& c : sim.state().contacts) {
    contacts.push_back({{"body", robot.bodies[static_cast<std::size_t>(c.body)].name},
                        {"x", c.point.x},
                        {"y", c.point.y},
                        {"normal_force", c.normal_force}});
  }
  nlohmann::ordered_json body_contacts = nlohmann::ordered_json::array();
  for (const BodyContact& c : sim.state().body_contacts) {
    body_contacts.push_back({{"body_a", robot.bodies[static_cast<std::size_t>(c.body_a)].name},
                             {"body_b", robot.bodies[static_cast<std::size_t>(c.body_b)].name},
                             {"x", c.point.x},
                             {"y", c.point.y},
                             {"normal_force", c.normal_force}});
  }
  // Each joint's coordinate at the end: an angle (rad) or, for a prismatic joint, a position (m).
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (std::size_t j = 0; j < robot.joints.size(); ++j) {
    const JointState& q = sim.state().joints[j];
    joints.push_back({{"name", robot.joints[j].name},
                      {"type", robot.joints[j].prismatic() ? "prismatic" : "revolute"},
                      {"position", q.angle},
                      {"rate", q.rate}});
  }
  const nlohmann::ordered_json out{{"robot", robot.name},
                                   {"backend", o.backend},
                                   {"seconds", sim.state().time},
                                   {"steps", steps},
                                   {"substeps", sim.settings().substeps},
                                   {"anchoring", o.anchoring},
                                   {"terrain_amplitude", o.terrain.amplitude},
                                   {"terrain_seed", o.terrain.seed},
                                   {"wall_s", wall_s},
                                   {"bodies", bodies},
                                   {"joints", joints},
                                   {"contacts", contacts},
                                   {"body_contacts", body_contacts},
                                   {"engine_messages", engine_messages_json(sim)}};
  std::cout << out.dump(2) << "\n";
}

void print_table(const Options& o, const RobotDescription& robot, const Simulation& sim, long steps,
                 double wall_s) {
  std::cout << robot.name << " on " << o.backend << ": " << std::fixed << std::setprecision(2)
            << sim.state().time << " s simulated in " << steps << " control steps of "
            << sim.settings().substeps << " substeps, " << std::setprecision(3) << wall_s
            << " s wall\n";
  std::cout << std::left << std::setw(14) << "body" << std::right << std::setw(9) << "x"
            << std::setw(9) << "y" << std::setw(9) << "angle" << std::setw(9) << "vx"
            << std::setw(9) << "vy" << std::setw(9) << "omega"
            << "\n";
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    const BodyState& s = sim.state().bodies[i];
    std::cout << std::left << std::setw(14) << robot.bodies[i].name << std::right
              << std::setprecision(3) << std::setw(9) << s.x << std::setw(9) << s.y << std::setw(9)
              << s.angle << std::setw(9) << s.vx << std::setw(9) << s.vy << std::setw(9) << s.omega
              << "\n";
  }
  const EngineMessages& m = sim.backend().engine_messages();
  if (m.count > 0)
    std::cout << "engine messages: " << m.count << ", the first: " << m.first << "\n";
}

// The --controller files, as one policy, or as a SwitchingPolicy that hands over by --switch's
// schedule; nullptr for none (a passive robot).
std::unique_ptr<Policy> make_controllers(const Options& o, const RobotDescription& robot,
                                         double control_dt) {
  if (o.controllers.empty()) {
    if (!o.switches.empty()) throw Error("--switch needs --controller NAME=FILE");
    return nullptr;
  }
  std::unique_ptr<SwitchingPolicy> switching;
  try {
    switching = load_named_policies(o.controllers, robot);
  } catch (const std::invalid_argument& e) {
    throw Error(std::string("--controller: ") + e.what());
  }
  if (o.switches.empty()) return switching;
  try {
    switching->set_schedule(parse_switches(o.switches, control_dt, *switching));
  } catch (const std::invalid_argument& e) {
    throw Error(std::string("--switch: ") + e.what());
  }
  return switching;
}

void run(const Options& o) {
  if (o.list_backends) {
    for (const std::string& name : backend_names()) std::cout << name << "\n";
    return;
  }
  const RobotDescription robot = load_robot(o.robot);
  WorldSettings settings = world_for(robot);
  apply_engine_options(o.engine_options, settings);
  settings.anchoring.enabled = o.anchoring;
  apply_terrain(o.terrain, settings);

  const std::unique_ptr<Policy> controller = make_controllers(o, robot, settings.control_dt);

  Episode episode(robot, make_backend(o.backend));
  EpisodeSettings length;
  length.seconds = o.seconds;
  TrajectoryWriter writer(o, robot, settings);
  std::vector<EpisodeObserver*> observers;
  if (!o.trajectory.empty()) observers.push_back(&writer);
  const auto start = std::chrono::steady_clock::now();
  const EpisodeOutcome outcome = episode.run(controller.get(), settings, length, 0, observers);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (outcome.failed) throw SimulationError(outcome.error);
  const Simulation& sim = episode.simulation();
  const long steps = outcome.steps;
  std::ostringstream& trajectory = writer.text();
  if (!o.trajectory.empty()) write_file_atomically(o.trajectory, trajectory.str());
  if (o.json) {
    print_json(o, robot, sim, steps, wall_s);
  } else {
    print_table(o, robot, sim, steps, wall_s);
  }
}

}  // namespace
}  // namespace gaitlab

int main(int argc, char** argv) {
  using namespace gaitlab;
  Options o;
  CLI::App app{
      "Simulate a robot or scene on one physics backend, passive or driven by a "
      "controller, and report the final state of every body.",
      "simulate"};
  CLI::Option* robot = app.add_option("--robot", o.robot, "Robot or scene file (TOML)")
                           ->required()
                           ->check(CLI::ExistingFile);
  CLI::Option* backend = add_backend_option(app, o.backend, false);
  CLI::Option* seconds =
      add_seconds_option(app, o.seconds, "Simulated time in seconds (at most 1e6)")->required();
  app.add_option("--controller", o.controllers,
                 "Controller file (from evolve or learn), or NAME=FILE; repeat it, each named, "
                 "for --switch. Without it the robot is passive");
  app.add_option("--switch", o.switches,
                 "Hand control between the named controllers at these times: T:NAME,T:NAME,... "
                 "(seconds, ascending, each at the nearest control step; the first controller "
                 "acts until the first switch). Each controller's clock starts when it takes "
                 "control");
  add_anchoring_option(app, o.anchoring);
  add_engine_options(app, o.engine_options);
  add_terrain_options(app, o.terrain);
  app.add_option("--trajectory", o.trajectory,
                 "Write every control step's body states to this CSV file")
      ->check(writable_file());
  app.add_flag("--json", o.json, "Print one JSON object instead of a table");
  // Listing needs no robot: the flag's callback runs as soon as it is parsed, before CLI11
  // checks the required options at the end of parsing, and lifts those requirements.
  app.add_flag_callback(
         "--list-backends",
         [&] {
           o.list_backends = true;
           for (CLI::Option* needed : {robot, backend, seconds}) needed->required(false);
         },
         "Print the names of the registered physics backends, one per line, and exit")
      ->trigger_on_parse();
  return run_program(app, argc, argv, [&] { run(o); });
}
