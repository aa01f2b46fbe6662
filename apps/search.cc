// search: searches a robot's states for a step cycle (IDA* or weighted A*, the simulator as the
// successor function) and teaches a controller the cycle it finds (search/run.h says what the
// run folder holds).
//   search --robot FILE --backend NAME --out DIR [--config FILE] [--nodes N] [--seconds T]
#include <unistd.h>

#include <iostream>

#include "apps/cli.h"
#include "search/config.h"
#include "search/run.h"
#include "util/interrupt.h"

int main(int argc, char** argv) {
  CLI::App app(
      "Searches a robot's states for a step cycle (the seed paper's future work: discrete "
      "actions, the simulator as the successor function, IDA* with the least number of actions "
      "the centre of mass needs to reach the goal as its heuristic), then teaches a controller's "
      "network the cycle it found. Writes config, result, the cycle and the imitated controller "
      "into --out.",
      "search");
  app.footer(
      "Exit status 0 when a cycle was found, 3 when the search ended without one (DIR/result.toml "
      "says why: node limit, time limit, exhausted). The imitated controller, "
      "DIR/imitation.controller.toml, is a controller file like an evolved one: evaluate, "
      "simulate and render take it, and an evolution starts from it with [algorithm] start_from. "
      "Configs for the shipped robots: search/configs/. Every config key with its default: "
      "search --help-config.");
  std::string robot, backend, config, out;
  std::int64_t nodes = 0;
  double seconds = 0.0;
  bool help_config = false;
  auto* robot_opt = app.add_option("--robot", robot, "Robot file (TOML)")->check(CLI::ExistingFile);
  auto* backend_opt = gaitlab::add_backend_option(app, backend, false)->required(false);
  auto* config_opt =
      app.add_option("--config", config, "Search config (TOML); default: the built-in values")
          ->check(CLI::ExistingFile);
  auto* out_opt = app.add_option("--out", out, "Run folder")->check(gaitlab::writable_folder());
  auto* nodes_opt =
      app.add_option("--nodes", nodes, "Expansions at most (overrides [limits] nodes)")
          ->check(gaitlab::number_in(1, 1e15));
  auto* seconds_opt =
      app.add_option("--seconds", seconds, "Wall time at most, s (overrides [limits] seconds)")
          ->check(gaitlab::positive_up_to(1e9));
  app.add_flag("--help-config", help_config,
               "Print every key of the search config with its default, limits and meaning, and "
               "exit");
  app.final_callback([&] {
    if (help_config) return;
    if (!*robot_opt) throw CLI::RequiredError("--robot");
    if (!*backend_opt) throw CLI::RequiredError("--backend");
    if (!*out_opt) throw CLI::RequiredError("--out");
  });
  int code = 0;
  const int rc = gaitlab::run_program(app, argc, argv, [&] {
    if (help_config) {
      std::cout << gaitlab::describe_search_config();
      return;
    }
    const gaitlab::CatchInterrupts interrupts;
    gaitlab::SearchOptions o;
    o.robot = robot;
    o.backend = backend;
    if (*config_opt) o.config = config;
    o.out = out;
    if (*nodes_opt) o.nodes = nodes;
    if (*seconds_opt) o.seconds = seconds;
    o.live = ::isatty(STDOUT_FILENO) != 0;
    code = gaitlab::run_search(o, std::cout);
  });
  return rc != 0 ? rc : code;
}
