// evolve: evolves a controller for a robot (evolution/run.h says what the run folder holds).
//   evolve --robot FILE --backend NAME [--config FILE] --out DIR [--generations N]
//          [--threads N] [--seed S] [--terrain-amplitude M] [--terrain-seed S] [--resume]
//          [--plot-every N] [--gif-seconds T] [--no-report]
// Besides the run's files it shows its work (apps/report/evolve_report.h): a fitness plot
// refreshed every few generations, a GIF of the best controller and report.html.
#include <unistd.h>

#include <iostream>
#include <optional>

#include "apps/cli.h"
#include "apps/report/evolve_report.h"
#include "apps/viz/frame.h"
#include "evolution/run.h"

int main(int argc, char** argv) {
  CLI::App app(
      "Evolves a neural-network controller for a robot (the seed paper's staged "
      "evolution), writing config, log, controllers and checkpoints into --out.",
      "evolve");
  gaitlab::RunOptions options;
  std::string robot, out, config;
  int generations = -1, threads = -1;
  std::uint64_t seed = 0;
  app.add_option("--robot", robot, "Robot file (TOML)")->required()->check(CLI::ExistingFile);
  gaitlab::add_backend_option(app, options.backend, false);
  auto* config_opt =
      app.add_option("--config", config, "Evolution config (TOML); default: the paper's values")
          ->check(CLI::ExistingFile);
  app.add_option("--out", out, "Run folder")->required();
  auto* gen_opt = app.add_option("--generations", generations,
                                 "Generations in all (overrides "
                                 "the config)")
                      ->check(CLI::NonNegativeNumber);
  auto* threads_opt = app.add_option("--threads", threads,
                                     "Worker threads; 0 = all cores "
                                     "(overrides the config)")
                          ->check(CLI::NonNegativeNumber);
  auto* seed_opt = app.add_option("--seed", seed, "Run seed (overrides the config)");
  gaitlab::TerrainParams terrain;
  gaitlab::add_terrain_options(app, terrain);
  app.add_flag("--resume", options.resume, "Continue the run in --out from its checkpoint");
  gaitlab::report::ReporterOptions report;
  bool no_report = false;
  app.add_option("--plot-every", report.plot_every,
                 "Redraw fitness.svg/.png and report.html every N generations (default 5; 0: "
                 "only at the end)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--gif-seconds", report.gif_seconds,
                 "Length of best.gif, the best controller walking, made at the end (default "
                 "10; 0: none)")
      ->check(CLI::Range(0.0, 600.0));
  app.add_flag("--no-report", no_report,
               "No fitness plot, GIF or report.html (only the run's own files)");

  int code = 0;
  const int rc = gaitlab::run_program(app, argc, argv, [&] {
    options.robot = robot;
    options.out = out;
    if (*config_opt) options.config = config;
    if (*gen_opt) options.generations = generations;
    if (*threads_opt) options.threads = threads;
    if (*seed_opt) options.seed = seed;
    if (app.count("--terrain-amplitude") > 0) options.terrain_amplitude = terrain.amplitude;
    if (app.count("--terrain-seed") > 0) options.terrain_seed = terrain.seed;
    options.live = ::isatty(STDOUT_FILENO) != 0;
    gaitlab::install_stop_handler();
    std::optional<gaitlab::report::EvolveReporter> reporter;
    if (!no_report) {
      reporter.emplace(report, std::cerr);
      options.observer = &*reporter;
    }
    code = gaitlab::run_evolve(options, std::cout);
  });
  gaitlab::release_drawing_caches();
  return rc != 0 ? rc : code;
}
