#include "learning/run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <limits>
#include <ostream>
#include <sstream>
#include <vector>

#include "control/controller_file.h"
#include "control/episode.h"
#include "control/q_policy.h"
#include "learning/checkpoint.h"
#include "learning/config.h"
#include "learning/error.h"
#include "learning/q_agent.h"
#include "learning/q_learner.h"
#include "learning/q_tree.h"
#include "physics/registry.h"
#include "robots/loader.h"
#include "util/atomic_file.h"
#include "util/csv_log.h"
#include "util/format.h"
#include "util/interrupt.h"
#include "util/live_line.h"
#include "util/random.h"
#include "util/read_file.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kLogHeader =
    "batch,episodes,return,distance,distance_max,upright_s,td_error,updates,failed,"
    "greedy_distance,greedy_upright_s,wall_s\n";

struct Folder {
  fs::path dir;
  fs::path config() const { return dir / "config.toml"; }
  fs::path robot() const { return dir / "robot.toml"; }
  fs::path log() const { return dir / "log.csv"; }
  fs::path policy() const { return dir / "policy.controller.toml"; }
  fs::path checkpoint() const { return dir / "checkpoint.bin"; }
};

// What a session runs with, read and checked before anything is written.
struct Inputs {
  Folder folder;
  fs::path robot_file;
  std::string robot_text;
  RobotDescription robot;
  std::string backend;
  LearnConfig config;
  std::optional<LearnCheckpoint> checkpoint;
};

std::string cannot_resume(const Folder& f) {
  return "cannot resume " + f.dir.string() + ": ";
}

void read_robot(Inputs& in, const fs::path& file) {
  in.robot_file = file;
  try {
    in.robot_text = read_file_bounded(file, kTextFileLimit);
  } catch (const FileReadError& e) {
    throw LearnError(e.what());
  }
  in.robot = parse_robot(in.robot_text, file.string());
}

// A resume: the checkpoint, and the robot, backend and config of the run (given ones must be
// the same).
void resume_inputs(Inputs& in, const LearnOptions& o) {
  try {
    in.checkpoint = read_learn_checkpoint(in.folder.checkpoint());
  } catch (const CheckpointError& e) {
    throw LearnError(cannot_resume(in.folder) + e.what());
  }
  read_robot(in, o.robot ? *o.robot : in.folder.robot());
  if (in.robot.name != in.checkpoint->robot_name || in.robot.hash != in.checkpoint->robot_hash) {
    throw LearnError(
        cannot_resume(in.folder) + "it was made for robot '" + in.checkpoint->robot_name +
        "' with hash " + format_hex64(in.checkpoint->robot_hash) + ", not '" + in.robot.name +
        "' with hash " + format_hex64(in.robot.hash) + " (" + in.robot_file.string() + ")");
  }
  in.backend = in.checkpoint->backend;
  if (o.backend && *o.backend != in.backend) {
    throw LearnError(cannot_resume(in.folder) + "it was made with backend '" + in.backend +
                     "', not '" + *o.backend + "'; leave --backend out to use the run's");
  }
  in.config = load_learn_config(o.config ? *o.config : in.folder.config());
}

// A new run (or --resume of a folder without a checkpoint yet, which starts it).
void new_inputs(Inputs& in, const LearnOptions& o) {
  const bool has_copy = o.resume && fs::exists(in.folder.robot());
  if (!o.robot && !has_copy) throw LearnError("a new run needs --robot");
  if (!o.backend) throw LearnError("a new run needs --backend");
  read_robot(in, o.robot ? *o.robot : in.folder.robot());
  in.backend = *o.backend;
  if (o.config) {
    in.config = load_learn_config(*o.config);
  } else if (o.resume && fs::exists(in.folder.config())) {
    in.config = load_learn_config(in.folder.config());
  }
}

Inputs read_inputs(const LearnOptions& o) {
  Inputs in;
  in.folder.dir = o.out;
  if (!o.resume && fs::exists(in.folder.checkpoint())) {
    throw LearnError(o.out.string() +
                     " already holds a run (checkpoint.bin); add --resume to continue it, or "
                     "choose another --out");
  }
  if (o.resume && fs::exists(in.folder.checkpoint())) {
    resume_inputs(in, o);
  } else {
    new_inputs(in, o);
  }
  if (o.method) in.config.method = parse_method(*o.method);
  if (o.episodes) in.config.episodes = *o.episodes;
  if (o.threads) in.config.threads = *o.threads;
  if (o.seed) {
    if (in.checkpoint && *o.seed != in.checkpoint->seed) {
      throw LearnError(cannot_resume(in.folder) + "it was made with seed " +
                       std::to_string(in.checkpoint->seed) + ", not " + std::to_string(*o.seed) +
                       "; leave --seed out to use the run's");
    }
    in.config.seed = *o.seed;
  }
  resolve_physics(in.config, in.robot);
  if (in.checkpoint && in.checkpoint->config_hash != config_hash(in.config)) {
    throw LearnError(cannot_resume(in.folder) + "the config differs from the run's (" +
                     in.folder.config().string() + "); leave --config out to use the run's");
  }
  try {
    episode_control_steps(in.config.episode.seconds,
                          world_settings(in.config, in.robot).control_dt);
  } catch (const Error& e) {
    throw LearnError(std::string("[episode] seconds: ") + e.what());
  }
  return in;
}

// Creates the folder, removes a killed session's temporaries, starts log.csv (or cuts it back to
// the checkpoint's batches), and writes config.toml and robot.toml.
void set_up(const Inputs& in) {
  fs::create_directories(in.folder.dir);
  remove_atomic_temporaries(in.folder.dir);
  if (in.checkpoint) {
    cut_csv_rows(in.folder.log(), kLogHeader, in.checkpoint->batches, "batch", "batches");
  } else {
    write_file_atomically(in.folder.log(), kLogHeader);
  }
  write_file_atomically(in.folder.config(), to_toml(in.config));
  write_file_atomically(in.folder.robot(), in.robot_text);
}

// A batch's episodes, summed.
struct BatchSums {
  int episodes = 0, failed = 0, updated = 0;
  double reward = 0.0, distance = 0.0, upright_s = 0.0, td_error = 0.0;
  double distance_max = -std::numeric_limits<double>::infinity();

  void add(const EpisodeReturn& r, bool failed_episode) {
    ++episodes;
    failed += failed_episode ? 1 : 0;
    reward += r.reward;
    distance += r.distance;
    distance_max = std::max(distance_max, r.distance);
    upright_s += r.upright_s;
    if (r.updates > 0) {
      td_error += r.td_error;
      ++updated;
    }
  }
  double mean(double sum) const { return sum / episodes; }
  double mean_td() const { return updated > 0 ? td_error / updated : 0.0; }
};

// What the greedy policy did in the batch's evaluation episode (NaN without one).
struct Greedy {
  double distance = std::numeric_limits<double>::quiet_NaN();
  double upright_s = std::numeric_limits<double>::quiet_NaN();
};

std::string log_row(int batch, int episodes, const BatchSums& b, std::uint64_t updates,
                    const Greedy& greedy, double wall_s) {
  std::ostringstream row;
  row << batch << ',' << episodes << ',' << format_double(b.mean(b.reward)) << ','
      << format_double(b.mean(b.distance)) << ',' << format_double(b.distance_max) << ','
      << format_double(b.mean(b.upright_s)) << ',' << format_double(b.mean_td()) << ',' << updates
      << ',' << b.failed << ',' << format_double(greedy.distance) << ','
      << format_double(greedy.upright_s) << ','
      << format_double(std::round(wall_s * 1000.0) / 1000.0) << '\n';
  return row.str();
}

class Progress {
 public:
  Progress(std::ostream& out, bool live, int total) : line_(out, live), total_(total) {}

  void show(int done, const BatchSums& b, const Greedy& greedy, double batch_seconds) {
    const double per_episode = batch_seconds / b.episodes;
    std::ostringstream line;
    line << std::fixed << std::setprecision(3) << "episode " << done << "/" << total_
         << " | return " << b.mean(b.reward) << " distance " << b.mean(b.distance) << " m (best "
         << b.distance_max << ") upright " << std::setprecision(1) << b.mean(b.upright_s)
         << " s | td " << std::setprecision(4) << b.mean_td() << " | " << std::setprecision(2)
         << 1.0 / std::max(per_episode, 1e-9) << " episodes/s | left "
         << format_duration(per_episode * (total_ - done));
    if (!std::isnan(greedy.distance)) {
      line << " | greedy " << std::setprecision(3) << greedy.distance << " m, upright "
           << std::setprecision(1) << greedy.upright_s << " s";
    }
    if (b.failed > 0) line << " | " << b.failed << " failed";
    line_.show(line.str());
  }
  void end() { line_.end(); }

 private:
  LiveLine line_;
  int total_;
};

// The method's learner, for the robot's features and joints.
std::unique_ptr<ValueLearner> make_learner(const LearnConfig& c, const RobotDescription& robot) {
  const int features = FeatureExtractor(robot, policy_features(c)).size();
  const int joints = static_cast<int>(robot.driven_joints().size());
  if (c.method == Method::kQTree) {
    return make_tree_learner(c.tree_policy, c.tree, features, joints);
  }
  return std::make_unique<QLearner>(c.policy, c.learner, features, joints,
                                    derive_seed(c.seed, SeedStream::kInitial, 0, 0));
}

int learn(const Inputs& in, bool live, std::ostream& out) {
  const LearnConfig& c = in.config;
  const WorldSettings world = world_settings(c, in.robot);
  StepTermsConfig terms;
  terms.head_height_fraction = c.head_height_fraction;
  Episode episode(in.robot, make_backend(in.backend), terms);
  const std::unique_ptr<ValueLearner> learner = make_learner(c, in.robot);
  LearnCheckpoint state;
  if (in.checkpoint) {
    state = *in.checkpoint;
    ByteReader bytes(state.learner);
    try {
      learner->load(bytes);
      if (!bytes.at_end()) throw CheckpointError("unexpected bytes after the learner's state");
    } catch (const CheckpointError& e) {
      throw LearnError(cannot_resume(in.folder) + in.folder.checkpoint().string() + ": " +
                       e.what());
    }
  } else {
    state.config_hash = config_hash(c);
    state.robot_name = in.robot.name;
    state.robot_hash = in.robot.hash;
    state.backend = in.backend;
    state.seed = c.seed;
  }
  QAgent agent(in.robot, policy_features(c), policy_action(c), *learner, c.reward,
               world.control_dt);
  Progress progress(out, live, c.episodes);
  const auto session_start = std::chrono::steady_clock::now();
  const double wall_before = state.wall_s;
  const auto wall_now = [&] {
    return wall_before +
           std::chrono::duration<double>(std::chrono::steady_clock::now() - session_start).count();
  };
  try {
    while (state.episodes < c.episodes) {
      const auto batch_start = std::chrono::steady_clock::now();
      const int n = std::min(c.batch, c.episodes - state.episodes);
      BatchSums sums;
      for (int k = 0; k < n; ++k) {
        const auto e = static_cast<std::uint64_t>(state.episodes + k);
        agent.start_episode(derive_seed(c.seed, SeedStream::kLearner, e, 0));
        const EpisodeOutcome outcome = episode.run(
            &agent, world, c.episode, derive_seed(c.seed, SeedStream::kEpisode, e, 0), {&agent});
        agent.finish_episode();
        sums.add(agent.result(), outcome.failed);
      }
      state.episodes += n;
      state.failures += static_cast<std::uint64_t>(sums.failed);
      const ControllerFile policy_file = learner->policy_file(in.robot);
      Greedy greedy;
      if (c.evaluate) {
        // Its noise from the last learning episode's index, stream index 1 (theirs is 0).
        const std::unique_ptr<Policy> policy = make_policy(policy_file, in.robot);
        RewardTracker watch(in.robot, c.reward, world.control_dt);
        const auto last = static_cast<std::uint64_t>(state.episodes - 1);
        episode.run(policy.get(), world, c.episode,
                    derive_seed(c.seed, SeedStream::kEpisode, last, 1), {&watch});
        greedy = {watch.result().distance, watch.result().upright_s};
      }
      save_controller(in.folder.policy(), policy_file);
      state.wall_s = wall_now();
      append_to_file(in.folder.log(), log_row(state.batches, state.episodes, sums,
                                              learner->updates(), greedy, state.wall_s));
      ++state.batches;
      ByteWriter bytes;
      learner->save(bytes);
      state.learner = bytes.take();
      write_learn_checkpoint(in.folder.checkpoint(), state);
      progress.show(
          state.episodes, sums, greedy,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count());
    }
  } catch (const InterruptedError& e) {
    progress.end();
    out << "learn: " << e.what() << ": batch " << state.batches << " dropped; "
        << in.folder.dir.string() << " keeps " << state.episodes
        << " episodes (learn --resume continues)\n";
    return 130;
  }
  progress.end();
  return 0;
}

}  // namespace

int run_learn(const LearnOptions& options, std::ostream& out) {
  const Inputs in = read_inputs(options);
  set_up(in);
  return learn(in, options.live, out);
}

}  // namespace gaitlab
