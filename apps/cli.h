// What every gaitlab program shares on its command line: the error policy (--help exits 0;
// a bad flag or any error prints one line "PROGRAM: message" on stderr and exits non-zero,
// without a stack trace) and the options that mean the same thing everywhere.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "physics/settings.h"

namespace gaitlab {

// Parses argv into `app`, then runs `body`. Returns the process exit code: 0 on success, 2
// for a usage error, 130 (the shell's code for SIGINT) when `body` failed after an interrupt
// (util/interrupt.h), 1 for any other error.
int run_program(CLI::App& app, int argc, char** argv, const std::function<void()>& body);

// Numbers on the command line are checked with these, never with CLI11's Range, PositiveNumber
// or NonNegativeNumber: those compare, and every comparison with NaN is false, so "nan" passed
// them all. Both refuse NaN and the infinities, and a failure reads
//   --FLAG: expected a number from LO to HI, got TEXT
// lo <= x <= hi:
CLI::Validator number_in(double lo, double hi);
// 0 < x <= hi:
CLI::Validator positive_up_to(double hi);

// The longest episode of any program, in simulated seconds: the bound an evolution config's
// [episode] seconds has. 1e6 s (11.6 days) at the default 60 Hz is 6e7 control steps, hours of
// wall time, and fits the episode's step counter (control/episode.h checks that with the
// world's own control_dt); --seconds 1e12 would never end.
inline constexpr double kMaxEpisodeSeconds = 1e6;
// --seconds T, 0 < T <= `max`.
CLI::Option* add_seconds_option(CLI::App& app, double& seconds, const std::string& help,
                                double max = kMaxEpisodeSeconds);

// An output file the program will write (util/atomic_file.h's check_writable at parse time):
// a missing folder, a folder given as the file, or a folder one cannot write into is a usage
// error before any work starts.
CLI::Validator writable_file();
// The same for a folder the program creates if need be and writes into (check_writable_folder).
CLI::Validator writable_folder();

// --backend NAME, checked against the registry (with "all" allowed when `allow_all`).
CLI::Option* add_backend_option(CLI::App& app, std::string& backend, bool allow_all);

// The run folder of a program whose runs resume (evolve, learn), once the new run's own
// required flags are checked: --resume DIR (which becomes `out`) or --out DIR --resume, one
// folder; a new run needs --out. Throws CLI11's errors, so the usage line and exit 2 follow.
void resolve_run_folder(bool resume, const CLI::Option& out_opt, const std::string& resume_dir,
                        std::string& out);

// --anchoring on|off: foot anchoring, off by default.
CLI::Option* add_anchoring_option(CLI::App& app, bool& anchoring);

// --terrain-amplitude METRES (0 = flat ground, the default) and --terrain-seed S: the fractal
// terrain of physics/terrain.h, the same ground in every backend. The other TerrainParams
// (length 40 m, resolution 5 cm, roughness 0.6, profile from x = 0.5 m) keep their defaults.
void add_terrain_options(CLI::App& app, TerrainParams& terrain);
// --engine-option ENGINE.KEY=VALUE, repeatable: an engine's own option (physics/world.h; the
// list with defaults is in --help), each checked as it is parsed (a bad one is a usage error).
CLI::Option* add_engine_options(CLI::App& app, std::vector<std::string>& options);
// Sets them in `settings`, in order, after whatever the robot file's [world] set.
void apply_engine_options(const std::vector<std::string>& options, WorldSettings& settings);

// settings.terrain = generate_terrain(terrain) (flat for amplitude 0).
void apply_terrain(const TerrainParams& terrain, WorldSettings& settings);

}  // namespace gaitlab
