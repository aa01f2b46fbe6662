#include "learning/config.h"

#include <limits>

#include "control/episode_schema.h"
#include "learning/error.h"
#include "physics/physics_table.h"
#include "util/config_errors.h"
#include "util/schema.h"
#include "util/thread_pool.h"
#include "util/toml_table.h"

namespace gaitlab {
namespace {

// The top level's own keys (the tables are read by their schemas).
struct RunKeys {
  std::uint64_t seed = 1;
  int episodes = LearnConfig{}.episodes;
  int batch = LearnConfig{}.batch;
  int threads = 0;
  bool evaluate = LearnConfig{}.evaluate;
  Method method = Method::kQNet;
};

Schema<RunKeys> make_run_schema() {
  Schema<RunKeys> s("");
  s.integer("seed", &RunKeys::seed, 0, std::numeric_limits<std::int64_t>::max(),
            "the run seed: every random draw derives from it (util/random.h)");
  s.integer("episodes", &RunKeys::episodes, 0, kMaxEpisodes, "episodes to learn from, in all");
  s.integer("batch", &RunKeys::batch, 1, 100'000,
            "episodes per row of log.csv, per checkpoint and per policy file");
  s.integer("threads", &RunKeys::threads, 0, kMaxThreads,
            "worker threads, 0 = all cores; the result does not depend on it");
  s.flag("evaluate", &RunKeys::evaluate,
         "after each batch, one episode of the greedy policy (no exploration, no learning; not "
         "counted in episodes), logged as greedy_distance and greedy_upright_s");
  s.choice("method", &RunKeys::method,
           std::vector<std::pair<std::string, Method>>{{"qnet", Method::kQNet},
                                                       {"qtree", Method::kQTree}},
           "the learner: qnet, the network Q-learner ([qnet]); qtree, regression trees "
           "([qtree])");
  return s;
}

// [qnet]'s learning keys (the policy's are control/q_policy.h's q_policy_spec_schema()).
Schema<QLearnerParams> make_learner_schema() {
  using Q = QLearnerParams;
  Schema<Q> s("qnet");
  s.real(
      "gamma", [](Q& q) -> double& { return q.gamma; }, Range::between(0.0, 1.0),
      "discount per control step (0.99: a horizon of about 100 steps, 1.7 s at 60 Hz)");
  s.choice(
      "optimizer", [](Q& q) -> StepRule& { return q.step.rule; },
      std::vector<std::pair<std::string, StepRule>>{{"adam", StepRule::kAdam},
                                                    {"sgd", StepRule::kSgd}},
      "the gradient step: adam, or sgd (plain backpropagation, the paper's)");
  s.real(
      "learning_rate", [](Q& q) -> double& { return q.step.learning_rate; },
      {0.0, 1.0, true, false}, "the step size");
  s.real(
      "td_clip", [](Q& q) -> double& { return q.td_clip; }, Range::at_least(0.0),
      "Huber threshold of the TD error (Mnih et al.'s clipping to 1); 0 = the squared error");
  s.flag(
      "replay", [](Q& q) -> bool& { return q.replay; },
      "experience replay (Mnih et al. 2015); false = the paper's online update on each step");
  s.integer(
      "replay_capacity", [](Q& q) -> int& { return q.replay_capacity; }, 1, 10'000'000,
      "transitions the replay keeps (the oldest replaced)");
  s.integer(
      "replay_start", [](Q& q) -> int& { return q.replay_start; }, 1, 10'000'000,
      "transitions stored before the first update");
  s.integer(
      "batch_size", [](Q& q) -> int& { return q.batch_size; }, 1, 100'000,
      "transitions per update, drawn uniformly from the replay");
  s.integer(
      "train_every", [](Q& q) -> int& { return q.train_every; }, 1, 100'000,
      "control steps per update");
  s.flag(
      "target_network", [](Q& q) -> bool& { return q.target_network; },
      "targets from a periodic copy of the network (Mnih et al. 2015); false = the network");
  s.integer(
      "target_period", [](Q& q) -> int& { return q.target_period; }, 1, 100'000'000,
      "updates between copies of the network into the target network");
  s.real(
      "exploration_sigma", [](Q& q) -> double& { return q.exploration_sigma; },
      Range::between(0.0, 10.0),
      "std dev of the Gaussian noise on each greedy action value while learning");
  s.real(
      "exploration_epsilon", [](Q& q) -> double& { return q.exploration_epsilon; },
      Range::between(0.0, 1.0),
      "share of the control steps that act uniformly at random instead while learning "
      "(epsilon-greedy)");
  s.rule({"replay_start", "replay_capacity"}, [](const Q& q) -> std::string {
    if (!q.replay || q.replay_start <= q.replay_capacity) return "";
    return "replay_start " + std::to_string(q.replay_start) + " is more than " +
           "replay_capacity " + std::to_string(q.replay_capacity);
  });
  return s;
}

// [qtree]'s learning keys (the policy's are control/tree_q.h's q_tree_policy_spec_schema()).
Schema<QTreeParams> make_tree_schema() {
  using Q = QTreeParams;
  Schema<Q> s("qtree");
  s.choice(
      "learner", &Q::learner,
      std::vector<std::pair<std::string, TreeLearnerKind>>{
          {"model-tree", TreeLearnerKind::kModelTree}, {"fitted-q", TreeLearnerKind::kFittedQ}},
      "model-tree: the seed paper's online model tree; fitted-q: fitted Q-iteration with "
      "xgboost's tree ensembles (learning/q_tree.h)");
  s.real("gamma", &Q::gamma, Range::between(0.0, 1.0), "discount per control step");
  s.real("exploration_sigma", &Q::exploration_sigma, Range::between(0.0, 10.0),
         "std dev of the Gaussian noise on each greedy action value while learning");
  s.real("exploration_epsilon", &Q::exploration_epsilon, Range::between(0.0, 1.0),
         "share of the control steps that act uniformly at random instead while learning "
         "(epsilon-greedy)");
  s.real(
      "split_error", [](Q& q) -> double& { return q.tree.split_error; }, Range::at_least(0.0),
      "a leaf splits in two when the RMS error of its samples passes this (the paper's "
      "threshold)");
  s.integer(
      "max_leaves", [](Q& q) -> int& { return q.tree.max_leaves; }, 1, 100'000,
      "the memory bound: leaves at most");
  s.integer(
      "leaf_capacity", [](Q& q) -> int& { return q.tree.leaf_capacity; }, 2, 1'000'000,
      "the memory bound: samples a leaf keeps (the oldest replaced)");
  s.integer(
      "min_split_samples", [](Q& q) -> int& { return q.tree.min_split_samples; }, 2, 1'000'000,
      "samples a leaf needs before it may split");
  s.real(
      "ridge", [](Q& q) -> double& { return q.tree.ridge; }, Range::at_least(0.0),
      "ridge penalty on each leaf regression's weights (per sample)");
  s.integer("refit_every", &Q::refit_every, 0, 100'000'000,
            "transitions between recomputing every stored sample's target from the current tree "
            "and refitting every leaf; 0 = never");
  s.integer("capacity", &Q::capacity, 1, 10'000'000,
            "transitions kept for the fits (the oldest replaced)");
  s.integer("fit_every", &Q::fit_every, 1, 1'000'000, "episodes between fits");
  s.integer("iterations", &Q::iterations, 1, 1000, "fitted Q-iterations per fit");
  s.integer(
      "trees", [](Q& q) -> int& { return q.boost.trees; }, 1, 10'000,
      "boosting rounds (trees) of each fitted ensemble");
  s.integer(
      "max_depth", [](Q& q) -> int& { return q.boost.max_depth; }, 1, 30, "depth of each tree");
  s.real(
      "eta", [](Q& q) -> double& { return q.boost.eta; }, {0.0, 1.0, true, false},
      "shrinkage of each tree (xgboost's eta)");
  s.real(
      "lambda", [](Q& q) -> double& { return q.boost.lambda; }, Range::at_least(0.0),
      "L2 penalty on the leaf values (xgboost's lambda)");
  s.real(
      "min_child_weight", [](Q& q) -> double& { return q.boost.min_child_weight; },
      Range::at_least(0.0), "the least samples a leaf holds (xgboost's min_child_weight)");
  s.only_if(
      {"split_error", "max_leaves", "leaf_capacity", "min_split_samples", "ridge", "refit_every"},
      [](const Q& q) -> std::string {
        return q.learner == TreeLearnerKind::kModelTree ? "" : "only with learner = \"model-tree\"";
      });
  s.only_if({"capacity", "fit_every", "iterations", "trees", "max_depth", "eta", "lambda",
             "min_child_weight"},
            [](const Q& q) -> std::string {
              return q.learner == TreeLearnerKind::kFittedQ ? ""
                                                            : "only with learner = \"fitted-q\"";
            });
  return s;
}

Schema<LearnConfig> make_reward_schema() {
  using L = LearnConfig;
  Schema<L> s("reward");
  s.real(
      "fall_penalty", [](L& l) -> double& { return l.reward.fall_penalty; }, Range::at_least(0.0),
      "subtracted from the reward (the change of the least x of any body, m) at each step "
      "with the head low");
  s.flag(
      "end_on_fall", [](L& l) -> bool& { return l.reward.end_on_fall; },
      "a fall ends the episode as a terminal state");
  s.real("head_height_fraction", &L::head_height_fraction, {0.0, 1.0, true, false},
         "a fall: the head below this fraction of its start height (the evolver's 90%)");
  return s;
}

Schema<EpisodeSettings> make_episode_schema() {
  Schema<EpisodeSettings> s("episode");
  add_episode_settings_keys(s, [](EpisodeSettings& e) -> EpisodeSettings& { return e; });
  return s;
}

const Schema<RunKeys>& run_schema() {
  static const Schema<RunKeys> s = make_run_schema();
  return s;
}
const Schema<QLearnerParams>& learner_schema() {
  static const Schema<QLearnerParams> s = make_learner_schema();
  return s;
}
const Schema<QTreeParams>& tree_schema() {
  static const Schema<QTreeParams> s = make_tree_schema();
  return s;
}
const Schema<LearnConfig>& reward_schema() {
  static const Schema<LearnConfig> s = make_reward_schema();
  return s;
}
const Schema<EpisodeSettings>& episode_schema() {
  static const Schema<EpisodeSettings> s = make_episode_schema();
  return s;
}

// One table of the config through its schema (absent: all defaults).
template <class T>
void read_table(const TomlTable& root, const Schema<T>& schema, T& out) {
  const toml::table* t = root.table(schema.name());
  if (t == nullptr) return;
  const TomlTable table(*t, root.source(), schema.name());
  table.check_keys(schema.keys());
  for (auto&& [key, node] : *t) {
    if (node.is_table()) table.fail_at(node, key.str(), "expected a value, got a table");
  }
  schema.apply(out, settings_of(*t, root.source()), schema.name());
}

// A method's table ([qnet], [qtree]): its policy's keys and its learner's in one table.
template <class Policy, class Learner>
void read_method_table(const TomlTable& root, const Schema<Policy>& policy_schema, Policy& policy,
                       const Schema<Learner>& learner_schema, Learner& learner) {
  const std::string name = policy_schema.name();
  const toml::table* t = root.table(name);
  if (t == nullptr) return;
  const TomlTable table(*t, root.source(), name);
  std::vector<std::string> keys = policy_schema.keys();
  for (const std::string& k : learner_schema.keys()) keys.push_back(k);
  table.check_keys(keys);
  for (auto&& [key, node] : *t) {
    if (node.is_table()) table.fail_at(node, key.str(), "expected a value, got a table");
  }
  std::vector<Setting> policy_settings, learner_settings;
  for (Setting& s : settings_of(*t, root.source())) {
    (policy_schema.find(s.key) != nullptr ? policy_settings : learner_settings)
        .push_back(std::move(s));
  }
  policy_schema.apply(policy, policy_settings, name);
  learner_schema.apply(learner, learner_settings, name);
}

RunKeys run_keys(const LearnConfig& c) {
  return {c.seed, c.episodes, c.batch, c.threads, c.evaluate, c.method};
}

}  // namespace

std::string_view to_string(Method method) {
  switch (method) {
    case Method::kQTree:
      return "qtree";
    case Method::kQNet:
      break;
  }
  return "qnet";
}

Method parse_method(std::string_view name) {
  if (name == "qnet") return Method::kQNet;
  if (name == "qtree") return Method::kQTree;
  throw LearnError("method '" + std::string(name) + "': expected qnet or qtree");
}

FeatureSet policy_features(const LearnConfig& c) {
  return c.method == Method::kQTree ? c.tree_policy.features : c.policy.features;
}

ActionSpec policy_action(const LearnConfig& c) {
  return c.method == Method::kQTree ? c.tree_policy.action : c.policy.action;
}

LearnConfig parse_learn_config(std::string_view text, std::string_view source) {
  return with_error_type<LearnError>([&] {
    const toml::table doc = parse_toml(text, source);
    const TomlTable root(doc, source, "");
    std::vector<std::string> keys = run_schema().keys();
    for (const char* table : {"qnet", "qtree", "reward", "episode", "physics"}) {
      keys.emplace_back(table);
    }
    root.check_keys(keys);
    std::vector<Setting> top;
    for (const Setting& s : settings_of(doc, source)) {
      if (run_schema().find(s.key) != nullptr) top.push_back(s);
    }
    RunKeys run;
    run_schema().apply(run, top, "");
    LearnConfig c;
    c.seed = run.seed;
    c.episodes = run.episodes;
    c.batch = run.batch;
    c.threads = run.threads;
    c.evaluate = run.evaluate;
    c.method = run.method;
    read_method_table(root, q_policy_spec_schema(), c.policy, learner_schema(), c.learner);
    read_method_table(root, q_tree_policy_spec_schema(), c.tree_policy, tree_schema(), c.tree);
    read_table(root, reward_schema(), c);
    read_table(root, episode_schema(), c.episode);
    c.physics = read_physics_table(root);
    return c;
  });
}

LearnConfig load_learn_config(const std::filesystem::path& path) {
  const std::string text = with_error_type<LearnError>(
      [&] { return read_text_file(path.string(), "a learn config (.toml)"); });
  return parse_learn_config(text, path.string());
}

WorldSettings world_settings(const LearnConfig& config, const RobotDescription& robot) {
  return with_error_type<LearnError>([&] { return physics_world(robot, config.physics); });
}

void resolve_physics(LearnConfig& config, const RobotDescription& robot) {
  config.physics =
      with_error_type<LearnError>([&] { return resolved_physics(robot, config.physics); });
}

std::string to_toml(const LearnConfig& c, bool without_run_keys) {
  RunKeys run = run_keys(c);
  std::string s = "# gaitlab learn config (resolved: every value)\n";
  s += "seed = " + std::to_string(c.seed) + "\n";
  if (!without_run_keys) {
    s += "episodes = " + std::to_string(c.episodes) + "\n";
    s += "threads = " + std::to_string(c.threads) + "\n";
  }
  s += "batch = " + std::to_string(run.batch) + "\n";
  s += std::string("evaluate = ") + (run.evaluate ? "true" : "false") + "\n";
  s += "method = \"" + std::string(to_string(run.method)) + "\"\n";
  if (c.method == Method::kQTree) {
    s += "\n[qtree]\n" + q_tree_policy_spec_schema().to_toml(c.tree_policy) +
         tree_schema().to_toml(c.tree);
  } else {
    s += "\n[qnet]\n" + q_policy_spec_schema().to_toml(c.policy) +
         learner_schema().to_toml(c.learner);
  }
  s += "\n[reward]\n" + reward_schema().to_toml(c);
  s += "\n[episode]\n" + episode_schema().to_toml(c.episode);
  s += "\n[physics]\n" + physics_keys_toml(c.physics);
  s += physics_engine_tables_toml(c.physics);
  return s;
}

std::uint64_t config_hash(const LearnConfig& c) {
  Fnv1a h;
  h.str("gaitlab-learn-config/1");
  RunKeys run = run_keys(c);
  run.episodes = RunKeys{}.episodes;
  run.threads = RunKeys{}.threads;
  run_schema().hash(h, run);
  // The method's table only (a qnet run's hash is the one it had before qtree existed).
  if (c.method == Method::kQTree) {
    h.str("qtree");
    q_tree_policy_spec_schema().hash(h, c.tree_policy);
    tree_schema().hash(h, c.tree);
  } else {
    h.str("qnet");
    q_policy_spec_schema().hash(h, c.policy);
    learner_schema().hash(h, c.learner);
  }
  h.str("reward");
  reward_schema().hash(h, c);
  h.str("episode");
  episode_schema().hash(h, c.episode);
  h.str("physics");
  hash_physics(h, c.physics);
  return h.value();
}

std::string describe_learn_config() {
  std::string out = run_schema().describe();
  out +=
      "\n[qnet]  (method qnet)\n" + q_policy_spec_schema().describe() + learner_schema().describe();
  out += "\n[qtree]  (method qtree)\n" + q_tree_policy_spec_schema().describe() +
         tree_schema().describe();
  out += "\n[reward]\n" + reward_schema().describe();
  out += "\n[episode]\n" + episode_schema().describe();
  out +=
      "\n[physics]  (a robot file's [world] takes the same keys, and [physics.ENGINE] an "
      "engine's options: see evolve --help-config)\n";
  return out;
}

}  // namespace gaitlab
