// evolve: evolves a controller for a robot (evolution/run.h says what the run folder holds).
//   evolve --robot FILE --backend NAME [--config FILE] --out DIR [--generations N]
//          [--threads N] [--seed S] [--terrain-amplitude M] [--terrain-seed S] [--resume]
#include <unistd.h>

#include <iostream>

#include "apps/cli.h"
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
  app.add_flag("--resume", options.resume, "Continue the run in --out from its checkpoint");

  int code = 0;
  const int rc = gaitlab::run_program(app, argc, argv, [&] {
    options.robot = robot;
    options.out = out;
  gaitlab::TerrainParams terrain;
  gaitlab::add_terrain_options(app, terrain);
    if (*config_opt) options.config = config;
    if (*gen_opt) options.generations = generations;
    if (*threads_opt) options.threads = threads;
    if (*seed_opt) options.seed = seed;
    options.live = ::isatty(STDOUT_FILENO) != 0;
    gaitlab::install_stop_handler();
    code = gaitlab::run_evolve(options, std::cout);
  });
  return rc != 0 ? rc : code;
}
    if (app.count("--terrain-amplitude") > 0) options.terrain_amplitude = terrain.amplitude;
    if (app.count("--terrain-seed") > 0) options.terrain_seed = terrain.seed;
