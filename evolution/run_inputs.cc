#include "evolution/run_inputs.h"

#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

#include "control/controller_file.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "util/format.h"
#include "util/thread_pool.h"

namespace gaitlab {

namespace {

namespace fs = std::filesystem;

void check_run_dir(const RunOptions& options, const RunFolder& folder) {
  const fs::path& dir = folder.dir();
  if (!options.resume && fs::exists(folder.checkpoint())) {
    throw EvolveError(dir.string() +
                      " already holds a run (checkpoint.bin); add --resume to continue it, or "
                      "choose another --out");
  }
  if (fs::exists(dir) && !fs::is_directory(dir)) {
    throw EvolveError(dir.string() + ": exists and is not a directory");
  }
}

// The options that override config values, checked.
void apply_options(EvolutionConfig& config, const RunOptions& options) {
  if (options.generations) config.generations = *options.generations;
  if (options.threads) config.threads = *options.threads;
  if (options.seed) {
    if (*options.seed > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      throw EvolveError("--seed must be at most 2^63 - 1");
    }
    config.seed = *options.seed;
  }
  if (options.terrain_amplitude) {
    if (!(*options.terrain_amplitude >= 0.0 && *options.terrain_amplitude <= 10.0)) {
      throw EvolveError("--terrain-amplitude must be between 0 and 10 m");
    }
    config.terrain.amplitude = *options.terrain_amplitude;
  }
  if (options.terrain_seed) config.terrain.seed = *options.terrain_seed;
  if (options.init) config.algorithm.start_from = fs::absolute(*options.init).string();
  config.physics.insert(config.physics.end(), options.engine_options.begin(),
                        options.engine_options.end());
  if (config.generations < 0 || config.generations > kMaxGenerations) {
    throw EvolveError("--generations must be from 0 to " + std::to_string(kMaxGenerations));
  }
  if (config.threads < 0 || config.threads > kMaxThreads) {
    throw EvolveError("--threads must be from 0 (all cores) to " + std::to_string(kMaxThreads));
  }
}

RunInputs new_run_inputs(const RunOptions& options) {
  if (!options.robot) throw EvolveError("a new run needs --robot");
  if (!options.backend) throw EvolveError("a new run needs --backend");
  RunInputs in(options.out);
  in.robot = load_robot(*options.robot);
  in.robot_file = *options.robot;
  in.robot_copy = read_file(*options.robot);
  make_backend(*options.backend);  // throws, naming the known backends
  in.backend = *options.backend;
  check_run_dir(options, in.folder);
  if (options.config) in.config = load_config(*options.config);
  in.config_file = options.config;
  return in;
}

// A --resume with no checkpoint yet (the run was killed in its first generation, or never
// began) has nothing to continue: it starts the run, which gives what its first session would
// have. The inputs come from the options, or else from what the folder already holds
// (robot.toml, config.toml); the backend is recorded only in the checkpoint, so it must be
// given.
RunInputs restart_inputs(const RunOptions& options) {
  const RunFolder folder(options.out);
  const std::string cannot = "cannot resume " + folder.dir().string() +
                             ": it has no checkpoint.bin yet, so the run starts from the beginning";
  RunOptions fresh = options;
  fresh.resume = false;
  if (!fresh.robot && fs::exists(folder.robot_copy())) fresh.robot = folder.robot_copy();
  const bool config_from_folder = !fresh.config && fs::exists(folder.config());
  if (config_from_folder) fresh.config = folder.config();
  if (!fresh.robot) throw EvolveError(cannot + ", and needs --robot");
  if (!fresh.backend) {
    throw EvolveError(cannot + ", and needs --backend (recorded only in the checkpoint)");
  }
  RunInputs in = new_run_inputs(fresh);
  // The copy's start_from was written as the run's --config gave it, relative to that file.
  if (config_from_folder && !in.config.algorithm.start_from.empty() &&
      fs::path(in.config.algorithm.start_from).is_relative()) {
    throw EvolveError(cannot + ", and its start_from '" + in.config.algorithm.start_from +
                      "' is relative to the config it was started with: give that --config");
  }
  return in;
}

std::string cannot_resume(const RunInputs& in) {
  return "cannot resume " + in.folder.dir().string() + ": ";
}

bool is_the_runs(const RobotDescription& robot, const Checkpoint& checkpoint) {
  return robot.name == checkpoint.robot_name && robot.hash == checkpoint.robot_hash;
}

// How `robot`, read from `file`, differs from the robot of the checkpoint.
std::string robot_difference(const Checkpoint& checkpoint, const RobotDescription& robot,
                             const fs::path& file) {
  const std::string made_for = "it was made for robot " + quote_for_message(checkpoint.robot_name);
  if (robot.name != checkpoint.robot_name) {
    return made_for + ", not '" + robot.name + "' (" + file.string() + ")";
  }
  return made_for + " with another description than " + file.string();
}

// Reads the run's robot from `file`; it must be the checkpoint's.
void load_run_robot(RunInputs& in, const fs::path& file) {
  in.robot_file = file;
  in.robot = load_robot(file);
  if (!is_the_runs(in.robot, *in.checkpoint)) {
    throw EvolveError(cannot_resume(in) + robot_difference(*in.checkpoint, in.robot, file));
  }
}

// The run's robot is its copy in the folder; a --robot given as well must be the same robot.
// A folder made before run folders kept their robot needs --robot, and keeps a copy from now
// on.
void take_robot(RunInputs& in, const std::optional<fs::path>& given) {
  if (!fs::exists(in.folder.robot_copy())) {
    if (!given) {
      throw EvolveError(cannot_resume(in) +
                        "it has no robot.toml (it was made before run folders kept their "
                        "robot); give --robot with the file of robot '" +
                        in.checkpoint->robot_name + "' it was made for");
    }
    load_run_robot(in, *given);
    in.robot_copy = read_file(*given);
    return;
  }
  load_run_robot(in, in.folder.robot_copy());
  if (!given) return;
  if (const RobotDescription other = load_robot(*given); !is_the_runs(other, *in.checkpoint)) {
    throw EvolveError(cannot_resume(in) + robot_difference(*in.checkpoint, other, *given) +
                      "; leave --robot out to use the run's (" + in.robot_file.string() + ")");
  }
}

void take_backend(RunInputs& in, const std::optional<std::string>& given) {
  in.backend = in.checkpoint->backend;
  if (given && *given != in.backend) {
    throw EvolveError(cannot_resume(in) + "it was made with backend '" + in.backend + "', not '" +
                      *given + "'; leave --backend out to use the run's");
  }
}

RunInputs resume_inputs(const RunOptions& options) {
  RunInputs in(options.out);
  check_run_dir(options, in.folder);
  in.checkpoint = read_checkpoint(in.folder.checkpoint());
  take_robot(in, options.robot);
  take_backend(in, options.backend);
  in.config = load_config(options.config ? *options.config : in.folder.config());
  return in;
}

// The first line where two configs differ, for a resume error message.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(sa, la));
    const bool gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (!ga) la = "(nothing)";
    if (!gb) lb = "(nothing)";
    if (la != lb) return "'" + la + "' in the run, '" + lb + "' now";
  }
}

// " (the first differing line)", from the run's config.toml, or nothing if it cannot be read.
std::string config_difference(const RunInputs& in) {
  if (!fs::exists(in.folder.config())) return "";
  try {
    EvolutionConfig saved = load_config(in.folder.config());
    resolve_physics(saved, in.robot);
    const std::string diff = first_difference(to_toml(saved, true), to_toml(in.config, true));
    return diff.empty() ? "" : " (" + diff + ")";
  } catch (const std::exception&) {
    return "";
  }
}

// "; leave --config and --seed out to use the run's": the options that made the config differ.
std::string config_hint(const RunOptions& options) {
  std::vector<std::string> given;
  if (options.config) given.emplace_back("--config");
  if (options.seed) given.emplace_back("--seed");
  if (options.init) given.emplace_back("--init");
  if (options.terrain_amplitude) given.emplace_back("--terrain-amplitude");
  if (options.terrain_seed) given.emplace_back("--terrain-seed");
  if (!options.engine_options.empty()) given.emplace_back("--engine-option");
  if (given.empty()) return "";
  std::string list = given.front();
  for (std::size_t i = 1; i < given.size(); ++i) {
    list += (i + 1 == given.size() ? " and " : ", ") + given[i];
  }
  return "; leave " + list + " out to use the run's";
}

// [episode] start_from's bytes: the run folder's copy once it has one (a resumed run goes on
// with the controller it began with, whatever became of the file), else the file, relative to
// the config file's folder. It must be a controller for the run's robot.
void read_take_over_source(RunInputs& in) {
  EpisodeConfig& episode = in.config.episode;
  if (episode.start_from.empty()) return;
  fs::path path = in.folder.start_from_copy();
  if (!fs::exists(path)) {
    if (in.checkpoint) {
      throw EvolveError(cannot_resume(in) + "it has no " + path.filename().string() +
                        ", the copy of its [episode] start_from");
    }
    path = episode.start_from;
    if (path.is_relative() && in.config_file) path = in.config_file->parent_path() / path;
  }
  episode.start_from_text = read_controller_text(path);
  parse_controller(episode.start_from_text, path.string(), in.robot);
}

void check_config(const RunInputs& in, const RunOptions& options) {
  if (in.checkpoint->config_hash == config_hash(in.config)) return;
  throw EvolveError(cannot_resume(in) + "the config differs from the run's" +
                    config_difference(in) + config_hint(options));
}

}  // namespace

RunInputs read_run_inputs(const RunOptions& options) {
  RunInputs in = !options.resume                                   ? new_run_inputs(options)
                 : fs::exists(RunFolder(options.out).checkpoint()) ? resume_inputs(options)
                                                                   : restart_inputs(options);
  apply_options(in.config, options);
  resolve_physics(in.config, in.robot);
  if (in.checkpoint) check_config(in, options);
  read_take_over_source(in);
  try {
    episode_control_steps(in.config.episode.seconds,
                          world_settings(in.config, in.robot).control_dt);
  } catch (const Error& e) {
    throw EvolveError(std::string("[episode] seconds: ") + e.what());
  }
  return in;
}

}  // namespace gaitlab
