#include "search/config.h"

#include <limits>

#include "control/episode_schema.h"
#include "physics/physics_table.h"
#include "search/error.h"
#include "util/config_errors.h"
#include "util/format.h"
#include "util/schema.h"
#include "util/toml_table.h"

namespace gaitlab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct TopKeys {
  SearchAlgorithm algorithm = SearchAlgorithm::kIdaStar;
  double weight = SearchConfig{}.weight;
  bool imitate = SearchConfig{}.imitate;
  WorldRemake successor = WorldRemake::kReplay;
};

Schema<TopKeys> make_top_schema() {
  Schema<TopKeys> s("");
  s.choice("algorithm", &TopKeys::algorithm,
           std::vector<std::pair<std::string, SearchAlgorithm>>{
               {"ida", SearchAlgorithm::kIdaStar}, {"wastar", SearchAlgorithm::kWeightedAStar}},
           "ida: IDA* (Korf 1985); wastar: weighted A*, the baseline where IDA* runs out of time");
  s.real("weight", &TopKeys::weight, Range::at_least(1.0),
         "wastar: f = g + weight h (1: A*; more: greedier, a path at most weight times the "
         "cheapest)");
  s.choice("successor", &TopKeys::successor,
           std::vector<std::pair<std::string, WorldRemake>>{{"replay", WorldRemake::kReplay},
                                                            {"restore", WorldRemake::kRestore}},
           "how a node's world is made again: replay (its actions from the start, exact) or "
           "restore (a fresh world started in its bodies' states: one action's steps a node, "
           "not exact; search/step_cycle.h)");
  s.flag("imitate", &TopKeys::imitate,
         "teach a controller the found cycle (search/imitation.h): DIR/imitation.controller.toml");
  return s;
}

Schema<StepCycleConfig> make_actions_schema() {
  using C = StepCycleConfig;
  Schema<C> s("actions");
  s.choice(
      "mode", [](C& c) -> ActionMode& { return c.actions.mode; },
      std::vector<std::pair<std::string, ActionMode>>{{"joint", ActionMode::kJoint},
                                                      {"pose", ActionMode::kPose}},
      "joint: every driven joint one of `levels` rest angles (levels^joints actions); pose: a "
      "pose of [[actions.pose]] per leg (poses^2 actions)");
  s.integer(
      "levels", [](C& c) -> int& { return c.actions.levels; }, 2, 64,
      "mode joint: rest angles per joint, evenly over its limits (an unlimited joint: "
      "orientations a full turn apart)");
  s.real(
      "hold", [](C& c) -> double& { return c.actions.hold; }, {0.0, 10.0, true, false},
      "s each action is held (whole control steps, at least 1)");
  s.real(
      "stiffness", [](C& c) -> double& { return c.actions.stiffness; }, Range::between(0.0, 1.0),
      "every spring's stiffness, a fraction of the joint's max_stiffness");
  s.flag("mirrored", &C::mirrored,
         "search half a cycle; the cycle is it and then its mirror image (left and right "
         "swapped)");
  return s;
}

Schema<StepCycleConfig> make_goal_schema() {
  using C = StepCycleConfig;
  Schema<C> s("goal");
  s.real(
      "advance", [](C& c) -> double& { return c.goal.advance; }, {0.0, 100.0, true, false},
      "m the centre of mass must advance");
  s.integer(
      "foot_changes", [](C& c) -> int& { return c.goal.foot_changes; }, 0, 100,
      "changes of the front foot (2: each foot stepped once; 0: none needed, a robot without "
      "feet)");
  s.real(
      "head_height_fraction", [](C& c) -> double& { return c.goal.head_height_fraction; },
      Range::between(0.0, 1.0), "the head must stay above this of its start height");
  s.integer(
      "repeats", [](C& c) -> int& { return c.goal.repeats; }, 1, 100,
      "the cycle must be walked this many times in a row (1: once; more rules out a lunge that "
      "ends in a fall)");
  return s;
}

Schema<StepCycleConfig> make_heuristic_schema() {
  using C = StepCycleConfig;
  Schema<C> s("heuristic");
  s.real(
      "max_speed", [](C& c) -> double& { return c.heuristic.max_speed; },
      {0.0, 1000.0, true, false}, "m/s, a bound on the centre of mass's speed");
  s.real(
      "max_acceleration", [](C& c) -> double& { return c.heuristic.max_acceleration; },
      Range::positive().with_infinity(), "m/s^2, a bound on its acceleration (inf: none)");
  return s;
}

Schema<StepCycleConfig> make_duplicates_schema() {
  using C = StepCycleConfig;
  Schema<C> s("duplicates");
  s.flag(
      "enabled", [](C& c) -> bool& { return c.duplicates.enabled; },
      "nodes whose quantized worlds are equal count as one");
  s.real(
      "position", [](C& c) -> double& { return c.duplicates.position; }, Range::positive(),
      "m, the quantum of x and y");
  s.real(
      "angle", [](C& c) -> double& { return c.duplicates.angle; }, Range::positive(),
      "rad, of body angles");
  s.real(
      "speed", [](C& c) -> double& { return c.duplicates.speed; }, Range::positive(),
      "m/s, of body speeds");
  s.real(
      "angular_speed", [](C& c) -> double& { return c.duplicates.angular_speed; },
      Range::positive(), "rad/s, of body angular speeds");
  return s;
}

Schema<SearchLimits> make_limits_schema() {
  Schema<SearchLimits> s("limits");
  s.integer("nodes", &SearchLimits::nodes, 1, std::numeric_limits<std::int64_t>::max(),
            "nodes expanded at most");
  s.integer("depth", &SearchLimits::depth, 1, 10'000, "actions from the start at most");
  s.real("seconds", &SearchLimits::seconds, Range::positive().with_infinity(),
         "wall time at most (inf: none; a search ended by it depends on the machine)");
  return s;
}

Schema<StepCycleConfig> make_episode_schema() {
  Schema<StepCycleConfig> s("episode");
  add_episode_settings_keys(s, [](StepCycleConfig& c) -> EpisodeSettings& { return c.episode; });
  return s;
}

Schema<ImitationConfig> make_imitation_schema() {
  using I = ImitationConfig;
  Schema<I> s("imitation");
  s.integer("epochs", &I::epochs, 0, 10'000'000, "full-batch gradient steps");
  s.real(
      "learning_rate", [](I& i) -> double& { return i.step.learning_rate; },
      {0.0, 1.0, true, false}, "Adam's step size");
  s.integer("seed", &I::seed, 0, std::numeric_limits<std::int64_t>::max(),
            "of the network's initial weights");
  s.flag("cycle_clock", &I::cycle_clock,
         "the network gets a clock of the found cycle's period (overrides network's "
         "clock_period)");
  return s;
}

const Schema<TopKeys>& top_schema() {
  static const Schema<TopKeys> s = make_top_schema();
  return s;
}
const Schema<StepCycleConfig>& actions_schema() {
  static const Schema<StepCycleConfig> s = make_actions_schema();
  return s;
}
const Schema<StepCycleConfig>& goal_schema() {
  static const Schema<StepCycleConfig> s = make_goal_schema();
  return s;
}
const Schema<StepCycleConfig>& heuristic_schema() {
  static const Schema<StepCycleConfig> s = make_heuristic_schema();
  return s;
}
const Schema<StepCycleConfig>& duplicates_schema() {
  static const Schema<StepCycleConfig> s = make_duplicates_schema();
  return s;
}
const Schema<SearchLimits>& limits_schema() {
  static const Schema<SearchLimits> s = make_limits_schema();
  return s;
}
const Schema<StepCycleConfig>& episode_schema() {
  static const Schema<StepCycleConfig> s = make_episode_schema();
  return s;
}
const Schema<ImitationConfig>& imitation_schema() {
  static const Schema<ImitationConfig> s = make_imitation_schema();
  return s;
}

// A table of the config through its schema, skipping the sub-tables and arrays `skip` names.
template <class T>
void read_table(const TomlTable& root, const Schema<T>& schema, T& out,
                std::vector<std::string> skip = {}) {
  const toml::table* t = root.table(schema.name());
  if (t == nullptr) return;
  const TomlTable table(*t, root.source(), schema.name());
  std::vector<std::string> keys = schema.keys();
  keys.insert(keys.end(), skip.begin(), skip.end());
  table.check_keys(keys);
  std::vector<Setting> settings;
  for (Setting& setting : settings_of(*t, root.source())) {
    if (std::find(skip.begin(), skip.end(), setting.key) == skip.end()) {
      settings.push_back(std::move(setting));
    }
  }
  schema.apply(out, settings, schema.name());
}

std::vector<PoseSpec> read_poses(const TomlTable& root) {
  std::vector<PoseSpec> poses;
  const toml::table* actions = root.table("actions");
  if (actions == nullptr) return poses;
  const TomlTable table(*actions, root.source(), "actions");
  for (const toml::table* p : table.array_of_tables("pose", false)) {
    TomlTable pose(*p, root.source(), "actions: pose " + std::to_string(poses.size() + 1));
    pose.check_keys({"name", "rest_deg"});
    PoseSpec spec;
    const toml::node& name = pose.required("name", "a string");
    if (!name.is_string()) pose.fail_at(name, "name", "expected a string, got " + type_name(name));
    spec.name = *name.value<std::string>();
    for (const PoseSpec& other : poses) {
      if (other.name == spec.name)
        pose.fail_at(name, "name", "a second pose named " + in_quotes(spec.name));
    }
    pose.set_context("actions: pose " + in_quotes(spec.name));
    const toml::node& rest = pose.required("rest_deg", "a table of joint = degrees");
    if (!rest.is_table()) {
      pose.fail_at(rest, "rest_deg", "expected a table of joint = degrees, got " + type_name(rest));
    }
    for (auto&& [joint, value] : *rest.as_table()) {
      const std::optional<double> degrees = value.value<double>();
      if (!degrees || !std::isfinite(*degrees)) {
        pose.fail_at(value, "rest_deg." + std::string(joint.str()),
                     "expected a number of degrees, got " + type_name(value));
      }
      spec.rest_deg.emplace_back(std::string(joint.str()), *degrees);
    }
    poses.push_back(std::move(spec));
  }
  return poses;
}

std::string poses_toml(const std::vector<PoseSpec>& poses) {
  std::string s;
  for (const PoseSpec& p : poses) {
    s += "\n[[actions.pose]]\nname = \"" + p.name + "\"\nrest_deg = {";
    for (std::size_t i = 0; i < p.rest_deg.size(); ++i) {
      s +=
          (i == 0 ? " " : ", ") + p.rest_deg[i].first + " = " + format_double(p.rest_deg[i].second);
    }
    s += " }\n";
  }
  return s;
}

}  // namespace

std::string_view to_string(SearchAlgorithm a) {
  return a == SearchAlgorithm::kWeightedAStar ? "wastar" : "ida";
}

SearchConfig parse_search_config(std::string_view text, std::string_view source) {
  return with_error_type<SearchError>([&] {
    const toml::table doc = parse_toml(text, source);
    const TomlTable root(doc, source, "");
    std::vector<std::string> keys = top_schema().keys();
    for (const char* table : {"actions", "goal", "heuristic", "duplicates", "limits", "episode",
                              "imitation", "physics"}) {
      keys.emplace_back(table);
    }
    root.check_keys(keys);
    std::vector<Setting> top;
    for (const Setting& s : settings_of(doc, source)) {
      if (top_schema().find(s.key) != nullptr) top.push_back(s);
    }
    TopKeys t;
    top_schema().apply(t, top, "");
    SearchConfig c;
    c.algorithm = t.algorithm;
    c.weight = t.weight;
    c.imitate = t.imitate;
    c.cycle.successor = t.successor;
    read_table(root, actions_schema(), c.cycle, {"pose"});
    c.cycle.actions.poses = read_poses(root);
    read_table(root, goal_schema(), c.cycle);
    read_table(root, heuristic_schema(), c.cycle);
    read_table(root, duplicates_schema(), c.cycle);
    read_table(root, limits_schema(), c.limits);
    read_table(root, episode_schema(), c.cycle);
    read_table(root, imitation_schema(), c.imitation, {"network"});
    if (const toml::table* imitation = root.table("imitation")) {
      const TomlTable i(*imitation, source, "imitation");
      if (const toml::table* network = i.table("network")) {
        const TomlTable n(*network, source, "imitation.network");
        n.check_keys(controller_spec_schema().keys());
        controller_spec_schema().apply(c.imitation.network, settings_of(*network, source),
                                       "imitation.network");
      }
    }
    c.physics = read_physics_table(root);
    return c;
  });
}

SearchConfig load_search_config(const std::filesystem::path& path) {
  const std::string text = with_error_type<SearchError>(
      [&] { return read_text_file(path.string(), "a search config (.toml)"); });
  return parse_search_config(text, path.string());
}

void resolve_physics(SearchConfig& config, const RobotDescription& robot) {
  config.physics =
      with_error_type<SearchError>([&] { return resolved_physics(robot, config.physics); });
}

WorldSettings world_settings(const SearchConfig& config, const RobotDescription& robot) {
  return with_error_type<SearchError>([&] { return physics_world(robot, config.physics); });
}

std::string to_toml(const SearchConfig& c) {
  TopKeys t{c.algorithm, c.weight, c.imitate, c.cycle.successor};
  std::string s = "# gaitlab search config (resolved: every value)\n";
  s += top_schema().to_toml(t);
  s += "\n[actions]\n" + actions_schema().to_toml(c.cycle);
  s += poses_toml(c.cycle.actions.poses);
  s += "\n[goal]\n" + goal_schema().to_toml(c.cycle);
  s += "\n[heuristic]\n" + heuristic_schema().to_toml(c.cycle);
  s += "\n[duplicates]\n" + duplicates_schema().to_toml(c.cycle);
  s += "\n[limits]\n" + limits_schema().to_toml(c.limits);
  s += "\n[episode]\n" + episode_schema().to_toml(c.cycle);
  s += "\n[imitation]\n" + imitation_schema().to_toml(c.imitation);
  s += "\n[imitation.network]\n" + controller_spec_schema().to_toml(c.imitation.network);
  s += "\n[physics]\n" + physics_keys_toml(c.physics);
  s += physics_engine_tables_toml(c.physics);
  return s;
}

std::string describe_search_config() {
  std::string out = top_schema().describe();
  out += "\n[actions]\n" + actions_schema().describe();
  out +=
      "[[actions.pose]]  (mode pose, one per pose) name = \"NAME\", rest_deg = { JOINT = "
      "DEGREES, ... }: the rest angles of one leg's joints (the other leg's through their "
      "mirror partners)\n";
  out += "\n[goal]\n" + goal_schema().describe();
  out += "\n[heuristic]\n" + heuristic_schema().describe();
  out += "\n[duplicates]\n" + duplicates_schema().describe();
  out += "\n[limits]\n" + limits_schema().describe();
  out += "\n[episode]  (stride: the start pose; seconds: the imitated controller's check)\n" +
         episode_schema().describe();
  out += "\n[imitation]\n" + imitation_schema().describe();
  out += "\n[imitation.network]\n" + controller_spec_schema().describe();
  out +=
      "\n[physics]  (a robot file's [world] keys, and [physics.ENGINE] an engine's options: "
      "see evolve --help-config)\n";
  return out;
}

}  // namespace gaitlab
