#include "search/run.h"

#include <toml++/toml.h>

#include <chrono>
#include <iomanip>
#include <sstream>

#include "control/controller_file.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "search/config.h"
#include "search/error.h"
#include "util/atomic_file.h"
#include "util/format.h"
#include "util/live_line.h"
#include "util/read_file.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

// The live line: at most twice a second, rewritten in place on a terminal.
class Progress {
 public:
  Progress(std::ostream& out, bool live) : line_(out, live) {}
  void operator()(const SearchProgress& p) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ <
        (line_.live() ? std::chrono::milliseconds(500) : std::chrono::milliseconds(10000))) {
      return;
    }
    last_ = now;
    const double s = std::chrono::duration<double>(now - start_).count();
    std::ostringstream line;
    line << std::fixed << std::setprecision(1) << "search: iteration " << p.iteration << ", bound "
         << p.bound << " | expanded " << p.expanded << " (" << std::setprecision(0)
         << static_cast<double>(p.expanded) / std::max(s, 1e-9) << "/s), generated " << p.generated
         << " | best h " << std::setprecision(1) << p.best_h << " | depth " << p.depth << " | "
         << format_duration(s);
    line_.show(line.str());
  }
  void end() { line_.end(); }

 private:
  LiveLine line_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_ = start_;
};

SearchResult<CycleNode> search(StepCycleProblem& problem, const SearchConfig& c,
                               Progress& progress) {
  if (c.algorithm == SearchAlgorithm::kWeightedAStar) {
    return weighted_a_star(problem, c.weight, c.limits, progress);
  }
  return ida_star(problem, c.limits, progress);
}

std::string cycle_csv(StepCycleProblem& problem, const std::vector<std::uint16_t>& cycle) {
  std::string csv = "index,action,name,advance_m,foot_changes\n";
  for (std::size_t i = 0; i < cycle.size(); ++i) {
    const std::vector<std::uint16_t> prefix(cycle.begin(), cycle.begin() + i + 1);
    const CycleOutcome o = problem.replay(prefix);
    csv += std::to_string(i) + "," + std::to_string(cycle[i]) + ",\"" +
           problem.actions().name(cycle[i]) + "\"," + format_double(o.advance) + "," +
           std::to_string(o.foot_changes) + "\n";
  }
  return csv;
}

toml::table outcome_table(const CycleOutcome& o) {
  return toml::table{{"advance_m", o.advance},
                     {"foot_changes", o.foot_changes},
                     {"head_high", o.head_high},
                     {"failed", o.failed},
                     {"seconds", o.seconds}};
}

// The imitated controller in one episode of `settings` (its own check, beside evaluate's).
toml::table walk_table(const RobotDescription& robot, const std::string& backend,
                       const WorldSettings& world, const EpisodeSettings& settings,
                       const ControllerFile& file, double goal_head_fraction) {
  StepTermsConfig terms;
  terms.head_height_fraction = goal_head_fraction;
  Episode episode(robot, make_backend(backend), terms);
  std::unique_ptr<Policy> policy = make_policy(file, robot);
  CycleMeter meter(world.control_dt);
  const EpisodeOutcome o = episode.run(policy.get(), world, settings, 0, {&meter});
  return toml::table{{"seconds", o.steps * world.control_dt},
                     {"advance_m", meter.advance()},
                     {"foot_changes", meter.changes()},
                     {"head_high_s", meter.head_high_s()},
                     {"failed", o.failed}};
}

struct Imitated {
  ImitationResult fit;
  ControllerFile file;
  int examples = 0;
};

Imitated imitate_cycle(const RobotDescription& robot, StepCycleProblem& problem,
                       const std::vector<std::uint16_t>& cycle, const ImitationConfig& config) {
  Controller controller(robot, config.network);
  ImitationData data;
  data.feature_count = controller.features().size();
  data.output_count = problem.actions().output_count();
  std::vector<double> features(static_cast<std::size_t>(data.feature_count));
  problem.replay(cycle, [&](const State& seen, int action) {
    controller.features().compute(seen, features);
    data.add(features, problem.actions().outputs(action));
  });
  Imitated r;
  r.fit = imitate(robot, data, config);
  r.examples = data.rows();
  controller.set_parameters(r.fit.weights);
  r.file = make_controller_file(controller, robot);
  return r;
}

// What the search did: result.toml's top level.
toml::table search_table(const SearchResult<CycleNode>& r, const StepCycleProblem& problem,
                         const SearchConfig& c, const std::string& backend) {
  return toml::table{
      {"status", std::string(to_string(r.status))},
      {"algorithm", std::string(to_string(c.algorithm))},
      {"successor", std::string(c.cycle.successor == WorldRemake::kRestore ? "restore" : "replay")},
      {"backend", backend},
      {"actions", problem.actions().size()},
      {"hold_s", problem.hold_steps() * problem.control_dt()},
      {"expanded", r.expanded},
      {"generated", r.generated},
      {"pruned", r.pruned},
      {"iterations", r.iterations},
      {"max_depth", r.max_depth},
      {"best_h", r.best_h},
      {"seconds", r.seconds},
      {"worlds_begun", problem.worlds_begun()},
      // Half cycles (or cycles) that reached the search's goal, replayed whole: and held.
      {"cycles_checked", problem.cycles_checked()},
      {"cycles_held", problem.cycles_held()},
      {"control_steps", problem.control_steps()},
      // Replay's price: control steps simulated per control step of the nodes generated.
      {"replay_factor", r.generated == 0
                            ? 0.0
                            : static_cast<double>(problem.control_steps()) /
                                  (static_cast<double>(r.generated) * problem.hold_steps())},
  };
}

// The found cycle, walked `repeats` times by exact replay: result.toml's [cycle], and cycle.csv.
toml::table record_cycle(StepCycleProblem& problem, const CycleNode& goal, int search_depth,
                         const SearchConfig& c, const fs::path& dir, std::ostream& out) {
  const std::vector<std::uint16_t> cycle = problem.cycle(goal);
  const CycleOutcome whole = problem.replay(problem.walk(goal));
  toml::table found = outcome_table(whole);
  found.insert("actions", static_cast<std::int64_t>(cycle.size()));
  found.insert("search_depth", search_depth);
  found.insert("repeats", c.cycle.goal.repeats);
  // What the search saw at its goal node (with restore, not the replay's exact figures).
  found.insert("search_advance_m", goal.advance);
  write_file_atomically(dir / "cycle.csv", cycle_csv(problem, cycle));
  out << "search: the cycle: " << cycle.size() << " actions; walked " << c.cycle.goal.repeats
      << " times: " << std::setprecision(3) << whole.advance << " m, " << whole.foot_changes
      << " foot changes in " << whole.seconds << " s\n";
  return found;
}

// The imitation of the found cycle: imitation.controller.toml and result.toml's [imitation].
toml::table record_imitation(const RobotDescription& robot, StepCycleProblem& problem,
                             const CycleNode& goal, const SearchConfig& c,
                             const std::string& backend, const WorldSettings& world,
                             const fs::path& dir, std::ostream& out) {
  const std::vector<std::uint16_t> walk = problem.walk(goal);
  const double cycle_seconds =
      static_cast<double>(problem.cycle(goal).size()) * problem.hold_steps() * world.control_dt;
  ImitationConfig teach = c.imitation;
  if (teach.cycle_clock) teach.network.clock_period = cycle_seconds;
  const Imitated im = imitate_cycle(robot, problem, walk, teach);
  save_controller(dir / "imitation.controller.toml", im.file);
  toml::table imitation{{"examples", im.examples},
                        {"epochs", im.fit.epochs},
                        {"rms_error", im.fit.rms_error},
                        {"max_error", im.fit.max_error}};
  EpisodeSettings walked = c.cycle.episode;
  walked.seconds = cycle_seconds * c.cycle.goal.repeats;
  const double head = c.cycle.goal.head_height_fraction;
  imitation.insert("over_the_cycle", walk_table(robot, backend, world, walked, im.file, head));
  imitation.insert("episode", walk_table(robot, backend, world, c.cycle.episode, im.file, head));
  out << "search: imitated in " << im.fit.epochs << " epochs, rms error " << std::setprecision(4)
      << im.fit.rms_error << " over " << im.examples
      << " control steps: " << (dir / "imitation.controller.toml").string() << "\n";
  return imitation;
}

}  // namespace

int run_search(const SearchOptions& o, std::ostream& out) {
  std::string robot_text;
  try {
    robot_text = read_file_bounded(o.robot, kTextFileLimit);
  } catch (const FileReadError& e) {
    throw SearchError(e.what());
  }
  const RobotDescription robot = parse_robot(robot_text, o.robot.string());
  SearchConfig c = o.config ? load_search_config(*o.config) : SearchConfig{};
  if (o.nodes) c.limits.nodes = *o.nodes;
  if (o.seconds) c.limits.seconds = *o.seconds;
  resolve_physics(c, robot);
  const WorldSettings world = world_settings(c, robot);
  StepCycleProblem problem(robot, o.backend, world, c.cycle);
  if (c.imitate) check_imitation(robot, c.imitation);  // its errors before the search

  fs::create_directories(o.out);
  // A folder searched before: what this run does not find must not stay from that one.
  for (const char* stale : {"result.toml", "cycle.csv", "imitation.controller.toml"}) {
    fs::remove(o.out / stale);
  }
  write_file_atomically(o.out / "config.toml", to_toml(c));
  write_file_atomically(o.out / "robot.toml", robot_text);
  out << "search: " << problem.actions().size() << " actions of "
      << problem.hold_steps() * world.control_dt << " s, " << to_string(c.algorithm) << " on "
      << o.backend << "; goal: advance " << problem.search_goal().advance << " m, "
      << problem.search_goal().foot_changes << " foot changes"
      << (c.cycle.mirrored ? " (half a mirrored cycle)" : "") << "\n";
  Progress progress(out, o.live);
  const SearchResult<CycleNode> r = search(problem, c, progress);
  progress.end();

  toml::table result = search_table(r, problem, c, o.backend);
  out << "search: " << to_string(r.status) << " after " << r.expanded << " expansions, "
      << r.generated << " nodes, " << std::fixed << std::setprecision(1) << r.seconds << " s ("
      << problem.control_steps() << " control steps simulated)\n";
  if (r.status == SearchStatus::kFound) {
    const CycleNode& goal = r.path.back();
    const int depth = static_cast<int>(r.path.size()) - 1;
    result.insert("cycle", record_cycle(problem, goal, depth, c, o.out, out));
    if (c.imitate) {
      result.insert("imitation",
                    record_imitation(robot, problem, goal, c, o.backend, world, o.out, out));
    }
  }
  std::ostringstream text;
  text << "# gaitlab search result\n" << result << "\n";
  write_file_atomically(o.out / "result.toml", text.str());
  return r.status == SearchStatus::kFound ? 0 : 3;
}

}  // namespace gaitlab
