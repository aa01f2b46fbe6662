// The learn config: every parameter of a Q-learning run in one TOML file, parsed as an
// evolution config is (util/schema.h: each table's keys, limits and documentation defined once,
// in config.cc; unknown keys and wrong values are LearnErrors "FILE:LINE:COL: TABLE: KEY: why";
// `learn --help-config` prints them). The resolved config (every value, the world after the
// robot's [world]) is what a run folder keeps; its hash (of the values that differ from the
// defaults; episodes and threads left out) is what --resume checks.
//
//   seed, episodes, batch, threads, evaluate, method
//   [qnet]     method qnet: the Q-network policy (control/q_policy.h: its network, features, what
//              an action value drives, the greedy ascent) and its learner (learning/q_learner.h)
//   [qtree]    method qtree: the tree policy (control/tree_q.h: features, what an action value
//              drives, the sampled greedy search) and its learner (learning/q_tree.h: learner =
//              "model-tree", the seed paper's, or "fitted-q", fitted Q-iteration with xgboost),
//              each learner's keys allowed with it only
// Both tables are read and checked whatever the method; the resolved config has the method's.
//   [reward]   the paper's reward and the fall (learning/q_agent.h, RewardSpec)
//   [episode]  length, noise, start pose (control/episode.h, EpisodeSettings)
//   [physics]  the world: a robot file's [world] keys, and [physics.ENGINE]
//
// The defaults are the paper's where it gives one (the network's 74 hidden neurons, the 26 + 13
// inputs, the reward, gradient ascent with restarts) and Mnih et al.'s fixes on (replay, a
// target network, the error clipped to 1); learning/configs/paper.toml turns the fixes off.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "control/episode.h"
#include "control/features.h"
#include "control/q_policy.h"
#include "learning/q_agent.h"
#include "learning/q_learner.h"
#include "learning/q_tree.h"
#include "physics/settings.h"
#include "robots/description.h"
#include "util/value.h"

namespace gaitlab {

enum class Method { kQNet, kQTree };
std::string_view to_string(Method method);  // "qnet", "qtree"
// "qnet" or "qtree"; throws LearnError otherwise.
Method parse_method(std::string_view name);

// The most episodes a run may have (config episodes, --episodes).
inline constexpr int kMaxEpisodes = 100'000'000;

struct LearnConfig {
  std::uint64_t seed = 1;
  int episodes = 1000;  // episodes to learn from, in all
  int batch = 10;       // episodes per row of log.csv, per checkpoint and per policy file
  int threads = 0;      // 0 = all cores; does not change the result
  // After each batch, one episode of the greedy policy (no exploration, no learning), logged:
  // what the policy file does, beside what the learning episodes did. Not counted in episodes.
  bool evaluate = true;
  Method method = Method::kQNet;
  QPolicySpec policy;           // [qnet]: the policy learned
  QLearnerParams learner;       // [qnet]: how
  QTreePolicySpec tree_policy;  // [qtree]: the policy learned
  QTreeParams tree;             // [qtree]: how
  RewardSpec reward;
  double head_height_fraction = 0.9;  // [reward]: a fall is the head below this of its start
  EpisodeSettings episode;
  // The [physics] settings as written; resolve_physics makes them every value of the world.
  std::vector<Setting> physics;
};

// The features and action spec of the method's policy.
FeatureSet policy_features(const LearnConfig& config);
ActionSpec policy_action(const LearnConfig& config);

// Parses a config; `source` names it in messages. Throws LearnError "source:line:col: ...".
LearnConfig parse_learn_config(std::string_view text, std::string_view source);
LearnConfig load_learn_config(const std::filesystem::path& path);

// Makes config.physics every value of the world the robot's [world] and [physics] give.
void resolve_physics(LearnConfig& config, const RobotDescription& robot);
// The world an episode uses.
WorldSettings world_settings(const LearnConfig& config, const RobotDescription& robot);

// The config as TOML, every value written (doubles in shortest round-trip form). With
// `without_run_keys`, episodes and threads are left out (they do not change what any episode
// computes).
std::string to_toml(const LearnConfig& config, bool without_run_keys = false);
std::uint64_t config_hash(const LearnConfig& config);
// Every table's keys with their defaults and documentation (learn --help-config).
std::string describe_learn_config();

}  // namespace gaitlab
