// bench-physics: the artefact study. Runs the standard scenarios (benchmarks/scenarios.h) on
// one backend or all, with foot anchoring off, on or both, and prints a table, or the JSON
// array of DESIGN.md's contract; optionally a CSV file and SVG plots. With --controller it
// replays an evolved controller on every backend (scenario gait) and adds a transfer table.
#include <iostream>

#include "apps/cli.h"
#include "benchmarks/report.h"
#include "benchmarks/scenarios.h"
#include "physics/registry.h"
#include "util/atomic_file.h"

namespace gaitlab::bench {
namespace {

struct Options {
  std::string backend;
  std::string scenario = "all";
  std::string anchoring = "both";
  bool json = false;
  std::string csv;
  std::string plots;
  ScenarioOptions run;
};

void run(const Options& o, bool scenario_given) {
  if (!o.plots.empty()) require_gnuplot();  // before minutes of work, not after
  const std::vector<std::string> backends =
      o.backend == "all" ? backend_names() : std::vector<std::string>{o.backend};
  std::vector<std::string> names;
  if (o.scenario != "all") {
    names = {o.scenario};
  } else if (!o.run.controller.empty() && !scenario_given) {
    names = {"gait"};  // replaying a controller: the transfer study
  } else {
    for (const ScenarioInfo& s : scenarios()) names.push_back(s.name);
  }
  std::vector<bool> anchorings;
  if (o.anchoring != "on") anchorings.push_back(false);
  if (o.anchoring != "off") anchorings.push_back(true);

  std::vector<RunResult> rows;
  for (const std::string& scenario : names) {
    for (const std::string& backend : backends) {
      for (bool anchoring : anchorings) {
        rows.push_back(run_scenario(scenario, backend, anchoring, o.run));
        if (!o.json) std::cerr << "." << std::flush;  // progress, off the table's stream
      }
    }
  }
  if (!o.json) std::cerr << "\n";

  if (!o.csv.empty()) write_file_atomically(o.csv, to_csv(rows));
  std::vector<std::filesystem::path> svgs;
  if (!o.plots.empty()) svgs = write_plots(o.plots, rows);
  if (o.json) {
    std::cout << to_json(rows);
    return;
  }
  print_table(std::cout, rows);
  if (!o.run.controller.empty()) print_transfer_table(std::cout, rows, o.run.controller.string());
  if (!o.csv.empty()) std::cout << "csv: " << o.csv << "\n";
  for (const auto& svg : svgs) std::cout << "plot: " << svg.string() << "\n";
}

}  // namespace
}  // namespace gaitlab::bench

int main(int argc, char** argv) {
  using namespace gaitlab;
  using namespace gaitlab::bench;
  Options o;
  CLI::App app{
      "Runs the standard scenarios of the artefact study on each physics backend and "
      "reports what the engine does to the walker (bounce, slip, penetration, drift) "
      "and how fast it steps.",
      "bench-physics"};
  add_backend_option(app, o.backend, true);
  std::vector<std::string> scenario_names{"all"};
  for (const ScenarioInfo& s : scenarios()) scenario_names.push_back(s.name);
  std::string scenario_help = "Scenario: all (default), or one of:";
  for (const ScenarioInfo& s : scenarios()) scenario_help += "\n  " + s.name + ": " + s.what;
  CLI::Option* scenario =
      app.add_option("--scenario", o.scenario, scenario_help)->check(CLI::IsMember(scenario_names));
  app.add_option("--anchoring", o.anchoring, "Foot anchoring: on|off|both (default both)")
      ->check(CLI::IsMember({"on", "off", "both"}));
  app.add_flag("--json", o.json,
               "Print a JSON array, one object per (backend, scenario, anchoring)");
  app.add_option("--csv", o.csv, "Also write one CSV row per run to this file");
  app.add_option("--plots", o.plots, "Also write SVG plots (gnuplot) into this directory");
  app.add_option("--controller", o.run.controller,
                 "Controller file for scenario gait; alone, runs only gait (the transfer study)")
      ->check(CLI::ExistingFile);
  app.add_option("--robot", o.run.robot, "The humanoid's robot file")
      ->check(CLI::ExistingFile)
      ->default_str(ScenarioOptions::default_robot_path().string());
  app.add_option("--repeats", o.run.repeats, "Timed runs of each throughput loop (default 3)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seconds", o.run.seconds,
                 "Simulated seconds of every scenario, replacing each one's own (for quick runs)")
      ->check(CLI::PositiveNumber);
  app.add_option("--seed", o.run.seed, "Seed of throughput's random springs (default 1)");
  return run_program(app, argc, argv, [&] { run(o, scenario->count() > 0); });
}
