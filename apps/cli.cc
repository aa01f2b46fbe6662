#include "apps/cli.h"

#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <string_view>

#include "physics/registry.h"
#include "physics/world.h"
#include "util/atomic_file.h"
#include "util/format.h"
#include "util/interrupt.h"

namespace gaitlab {

namespace {
// "PROGRAM: WHAT" and its newline in one write: stderr is unbuffered, and mpirun forwards a
// rank's output as it reads it, so a line written in pieces could be cut by its own notices.
void error_line(const std::string& program, std::string_view what) {
  std::string line = program;
  line += ": ";
  line += what;
  line += '\n';
  std::cerr << line << std::flush;
}
}  // namespace

int run_program(CLI::App& app, int argc, char** argv, const std::function<void()>& body) {
  const std::string program = app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    error_line(program, std::string(e.what()) + " (see --help)");
    return 2;
  }
  try {
    body();
  } catch (const std::exception& e) {
    // Whatever an interruption made fail on its way (ffmpeg gets the terminal's Ctrl-C too, and
    // its end is an error in the writer), the cause is the interruption.
    if (interrupted()) {
      error_line(program, "interrupted; no output written");
      return 130;
    }
    error_line(program, e.what());
    return 1;
  }
  return 0;
}

namespace {

// A number flag's check: the text must be a finite number in range; `range` says which, for
// the message ("from 0 to 10", "> 0 and at most 1e+06").
CLI::Validator finite_number(std::function<bool(double)> in_range, const std::string& range) {
  return CLI::Validator(
      [in_range, range](std::string& text) -> std::string {
        double value = 0.0;
        const bool number = CLI::detail::lexical_cast(text, value);
        if (number && std::isfinite(value) && in_range(value)) return "";
        return "expected a number " + range + ", got " + text;
      },
      "NUMBER " + range);
}

}  // namespace

CLI::Validator number_in(double lo, double hi) {
  return finite_number([lo, hi](double v) { return v >= lo && v <= hi; },
                       "from " + format_double(lo) + " to " + format_double(hi));
}

CLI::Validator positive_up_to(double hi) {
  return finite_number([hi](double v) { return v > 0.0 && v <= hi; },
                       "> 0 and at most " + format_double(hi));
}

CLI::Option* add_seconds_option(CLI::App& app, double& seconds, const std::string& help,
                                double max) {
  return app.add_option("--seconds", seconds, help)->check(positive_up_to(max));
}

namespace {

CLI::Validator no_throw(void (*check)(const std::filesystem::path&), const std::string& name) {
  return CLI::Validator(
      [check](std::string& path) -> std::string {
        try {
          check(path);
        } catch (const std::exception& e) {
          return e.what();
        }
        return "";
      },
      name);
}

}  // namespace

CLI::Validator writable_file() {
  return no_throw(&check_writable, "FILE");
}

CLI::Validator writable_folder() {
  return no_throw(&check_writable_folder, "DIR");
}

void resolve_run_folder(bool resume, const CLI::Option& out_opt, const std::string& resume_dir,
                        std::string& out) {
  if (!resume_dir.empty() && out_opt && resume_dir != out) {
    throw CLI::ValidationError("--resume",
                               resume_dir + " and --out " + out + " are two run folders; give one");
  }
  if (!resume_dir.empty()) out = resume_dir;
  if (resume && out.empty()) {
    throw CLI::ValidationError("--resume", "which run? --resume DIR, or --out DIR --resume");
  }
  if (!resume && !out_opt) throw CLI::RequiredError("--out");
}

CLI::Option* add_backend_option(CLI::App& app, std::string& backend, bool allow_all) {
  std::vector<std::string> names = backend_names();
  if (allow_all) names.push_back("all");
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : "|") + n;
  return app.add_option("--backend", backend, "Physics engine: " + list)
      ->required()
      ->check(CLI::IsMember(names));
}

CLI::Option* add_anchoring_option(CLI::App& app, bool& anchoring) {
  const std::map<std::string, bool> values{{"on", true}, {"off", false}};
  return app.add_option("--anchoring", anchoring, "Foot anchoring: on|off (default off)")
      ->transform(CLI::CheckedTransformer(values, CLI::ignore_case))
      ->default_str("off");
}

void add_terrain_options(CLI::App& app, TerrainParams& terrain) {
  app.add_option("--terrain-amplitude", terrain.amplitude,
                 "Terrain bumpiness: the largest height or depth of the fractal ground, in "
                 "metres (default 0: flat ground)")
      ->check(number_in(0.0, 10.0));
  app.add_option("--terrain-seed", terrain.seed,
                 "Seed of the fractal terrain (default 0); the same seed and amplitude give the "
                 "same ground on every backend");
}

namespace {
constexpr const char* kEngineOptionFlag = "--engine-option";
}  // namespace

CLI::Option* add_engine_options(CLI::App& app, std::vector<std::string>& options) {
  return app
      .add_option(kEngineOptionFlag, options,
                  "An engine's own option, ENGINE.KEY=VALUE (repeatable), e.g. "
                  "ode.solver=quickstep. The options and their defaults:\n" +
                      describe_engine_options())
      ->type_name("ENGINE.KEY=VALUE")
      ->check([](const std::string& text) -> std::string {
        try {
          WorldSettings scratch;
          // CLI11 puts the flag's name in front of the message.
          const Setting s = engine_option_argument(text, "");
          apply_world_settings(scratch, std::span<const Setting>(&s, 1), "");
        } catch (const std::exception& e) {
          return e.what();
        }
        return "";
      });
}

void apply_engine_options(const std::vector<std::string>& options, WorldSettings& settings) {
  std::vector<Setting> all;
  for (const std::string& text : options) {
    all.push_back(engine_option_argument(text, kEngineOptionFlag));
  }
  apply_world_settings(settings, all, "");
}

void apply_terrain(const TerrainParams& terrain, WorldSettings& settings) {
  settings.terrain = generate_terrain(terrain);
}

}  // namespace gaitlab
