#include "evolution/config.h"

#include <toml++/toml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "evolution/bytes.h"
#include "evolution/random.h"

namespace gaitlab {

namespace {

std::string where(std::string_view source, const toml::source_region& region) {
  std::ostringstream s;
  s << source << ':' << region.begin.line << ':' << region.begin.column;
  return s.str();
}

// Reads one table, remembering which keys it used; finish() rejects the others.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string prefix, std::string_view source)
      : table_(table), prefix_(std::move(prefix)), source_(source) {}

  [[noreturn]] void fail(const toml::node& node, std::string_view key, std::string_view why) const {
    throw ConfigError(where(source_, node.source()) + ": " + prefix_ + std::string(key) + ": " +
                      std::string(why));
  }

  const toml::node* find(std::string_view key) {
    used_.insert(std::string(key));
    return table_.get(key);
  }

  void get(std::string_view key, double& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (!n->is_number()) fail(*n, key, "expected a number");
    out = n->is_integer() ? static_cast<double>(*n->value<std::int64_t>()) : *n->value<double>();
  }
  void get(std::string_view key, std::optional<double>& out) {
    double v = 0.0;
    if (table_.get(key) == nullptr) {
      used_.insert(std::string(key));
      return;
    }
    get(key, v);
    out = v;
  }
  void get(std::string_view key, int& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (!n->is_integer()) fail(*n, key, "expected an integer");
    const std::int64_t v = *n->value<std::int64_t>();
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      fail(*n, key, "integer out of range");
    }
    out = static_cast<int>(v);
  }
  void get(std::string_view key, std::optional<int>& out) {
    int v = 0;
    if (table_.get(key) == nullptr) {
      used_.insert(std::string(key));
      return;
    }
    get(key, v);
    out = v;
  }
  void get(std::string_view key, std::uint64_t& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (!n->is_integer() || *n->value<std::int64_t>() < 0) {
      fail(*n, key, "expected an integer >= 0");
    }
    out = static_cast<std::uint64_t>(*n->value<std::int64_t>());
  }
  void get(std::string_view key, bool& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (!n->is_boolean()) fail(*n, key, "expected true or false");
    out = *n->value<bool>();
  }
  void get(std::string_view key, std::optional<bool>& out) {
    bool v = false;
    if (table_.get(key) == nullptr) {
      used_.insert(std::string(key));
      return;
    }
    get(key, v);
    out = v;
  }
  void get(std::string_view key, std::string& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    if (!n->is_string()) fail(*n, key, "expected a string");
    out = *n->value<std::string>();
  }
  void get(std::string_view key, std::vector<int>& out) {
    const toml::node* n = find(key);
    if (n == nullptr) return;
    const toml::array* a = n->as_array();
    if (a == nullptr) fail(*n, key, "expected an array of integers");
    std::vector<int> v;
    for (const toml::node& e : *a) {
      if (!e.is_integer()) fail(e, key, "expected an array of integers");
      const std::int64_t x = *e.value<std::int64_t>();
      if (x < 1 || x > 100000) fail(e, key, "layer sizes must be between 1 and 100000");
      v.push_back(static_cast<int>(x));
    }
    out = std::move(v);
  }
  // A sub-table; absent is fine (all defaults).
  const toml::table* table(std::string_view key) {
    const toml::node* n = find(key);
    if (n == nullptr) return nullptr;
    if (!n->is_table()) fail(*n, key, "expected a table [" + prefix_ + std::string(key) + "]");
    return n->as_table();
  }

  void finish() const {
    for (auto&& [key, node] : table_) {
      if (used_.count(std::string(key.str())) == 0) {
        throw ConfigError(where(source_, key.source()) + ": " + prefix_ + std::string(key.str()) +
                          ": unknown key");
      }
    }
  }

  // Checks a parsed value, reporting at the key's position.
  void check(bool ok, std::string_view key, std::string_view why) const {
    if (ok) return;
    const toml::node* n = table_.get(key);
    if (n != nullptr) fail(*n, key, why);
    throw ConfigError(std::string(source_) + ": " + prefix_ + std::string(key) + ": " +
                      std::string(why));
  }

 private:
  const toml::table& table_;
  std::string prefix_;
  std::string_view source_;
  std::set<std::string> used_;
};

bool finite_at_least(double v, double lo) {
  return std::isfinite(v) && v >= lo;
}

// Shortest text that parses back to the same double, always with a '.', 'e', "inf" or "nan"
// so TOML reads it as a float.
std::string toml_double(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

EvolutionConfig parse_config(std::string_view text, std::string_view source) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(where(source, e.source()) + ": " + std::string(e.description()));
  }
  EvolutionConfig c;
  TableReader top(root, "", source);
  top.get("seed", c.seed);
  top.get("generations", c.generations);
  top.get("threads", c.threads);
  const toml::table* algorithm = top.table("algorithm");
  const toml::table* fitness = top.table("fitness");
  const toml::table* episode = top.table("episode");
  const toml::table* network = top.table("network");
  const toml::table* physics = top.table("physics");
  const toml::table* terrain = top.table("terrain");
  top.finish();  // unknown keys first: a misspelt key explains a bad value
  top.check(c.generations >= 0, "generations", "must be >= 0");
  top.check(c.threads >= 0, "threads", "must be >= 0 (0 = all cores)");

  if (const toml::table* t = algorithm) {
    TableReader r(*t, "algorithm.", source);
    SimpleEvolutionParams& p = c.algorithm.simple;
    r.get("name", c.algorithm.name);
    r.get("pool", p.pool);
    r.get("elite", p.elite);
    r.get("mutated", p.mutated);
    r.get("sigma", p.sigma);
    r.get("init_sigma", p.init_sigma);
    r.get("crossover", p.crossover);
    r.get("median_fraction", p.median_fraction);
    r.finish();
    r.check(c.algorithm.name == "simple", "name", "unknown algorithm (known: simple)");
    r.check(p.pool >= 2, "pool", "must be at least 2");
    r.check(p.elite >= 1 && p.elite <= p.pool / 2, "elite", "must be between 1 and pool / 2");
    r.check(p.mutated >= 0 && p.mutated <= p.pool, "mutated", "must be between 0 and pool");
    r.check(finite_at_least(p.sigma, 0.0), "sigma", "must be a finite number >= 0");
    r.check(finite_at_least(p.init_sigma, 0.0), "init_sigma", "must be a finite number >= 0");
    r.check(p.median_fraction > 0.0 && p.median_fraction <= 1.0, "median_fraction",
            "must be in (0, 1]");
  }
  if (const toml::table* t = fitness) {
    TableReader r(*t, "fitness.", source);
    FitnessConfig& f = c.fitness;
    r.get("stand_generations", f.stand_generations);
    r.get("head_height_fraction", f.head_height_fraction);
    r.get("fall_penalty", f.fall_penalty);
    r.get("foot_switch_bonus", f.foot_switch_bonus);
    r.get("foot_switch_hysteresis", f.foot_switch_hysteresis);
    r.get("foot_switch_min_advance", f.foot_switch_min_advance);
    r.finish();
    r.check(f.stand_generations >= 0, "stand_generations", "must be >= 0");
    r.check(f.head_height_fraction > 0.0 && f.head_height_fraction <= 1.0, "head_height_fraction",
            "must be in (0, 1]");
    r.check(finite_at_least(f.fall_penalty, 0.0), "fall_penalty", "must be a finite number >= 0");
    r.check(finite_at_least(f.foot_switch_bonus, 0.0), "foot_switch_bonus",
            "must be a finite number >= 0");
    r.check(finite_at_least(f.foot_switch_hysteresis, 0.0), "foot_switch_hysteresis",
            "must be a finite number >= 0");
    r.check(finite_at_least(f.foot_switch_min_advance, 0.0), "foot_switch_min_advance",
            "must be a finite number >= 0");
  }
  if (const toml::table* t = episode) {
    TableReader r(*t, "episode.", source);
    r.get("seconds", c.episode.seconds);
    r.get("state_noise", c.episode.state_noise);
    r.get("feature_noise", c.episode.feature_noise);
    r.get("torque_noise", c.episode.torque_noise);
    r.get("pose_noise", c.episode.pose_noise);
    r.get("stride", c.episode.stride);
    r.get("episodes", c.episode.episodes);
    r.get("aggregate", c.episode.aggregate);
    r.finish();
    r.check(std::isfinite(c.episode.seconds) && c.episode.seconds > 0.0, "seconds",
            "must be a finite number > 0");
    r.check(finite_at_least(c.episode.state_noise, 0.0), "state_noise",
            "must be a finite number >= 0");
    r.check(finite_at_least(c.episode.feature_noise, 0.0), "feature_noise",
            "must be a finite number >= 0");
    r.check(finite_at_least(c.episode.torque_noise, 0.0), "torque_noise",
            "must be a finite number >= 0");
    r.check(finite_at_least(c.episode.pose_noise, 0.0) && c.episode.pose_noise <= 1.0, "pose_noise",
            "must be between 0 and 1 rad");
    r.check(std::isfinite(c.episode.stride) && std::fabs(c.episode.stride) <= 1.0, "stride",
            "must be between -1 and 1 rad");
    r.check(c.episode.episodes >= 1 && c.episode.episodes <= 1000, "episodes",
            "must be between 1 and 1000");
    r.check(c.episode.aggregate == "mean" || c.episode.aggregate == "worst", "aggregate",
            "must be \"mean\" or \"worst\"");
  }
  if (const toml::table* t = terrain) {
    TableReader r(*t, "terrain.", source);
    TerrainConfig& p = c.terrain;
    r.get("amplitude", p.amplitude);
    r.get("seed", p.seed);
    r.get("per_generation", p.per_generation);
    r.get("schedule", p.schedule);
    r.get("tau", p.tau);
    r.get("from_generation", p.from_generation);
    if (const toml::node* n = r.find("table")) {
      const toml::array* a = n->as_array();
      if (a == nullptr) r.fail(*n, "table", "expected an array of [generation, amplitude] pairs");
      for (const toml::node& e : *a) {
        const toml::array* pair = e.as_array();
        if (pair == nullptr || pair->size() != 2 || !(*pair)[0].is_integer() ||
            !(*pair)[1].is_number()) {
          r.fail(e, "table", "expected [generation, amplitude] pairs, e.g. [[0, 0.0], [50, 0.05]]");
        }
        const std::int64_t g = *(*pair)[0].value<std::int64_t>();
        const double amp = (*pair)[1].is_integer()
                               ? static_cast<double>(*(*pair)[1].value<std::int64_t>())
                               : *(*pair)[1].value<double>();
        if (g < 0 || g > std::numeric_limits<int>::max() || !std::isfinite(amp) || amp < 0.0 ||
            amp > 10.0 || (!p.table.empty() && g <= p.table.back().first)) {
          r.fail(e, "table",
                 "each pair needs a generation >= 0, rising, and an amplitude in [0, 10] m");
        }
        p.table.emplace_back(static_cast<int>(g), amp);
      }
    }
    r.get("length", p.length);
    r.get("resolution", p.resolution);
    r.get("roughness", p.roughness);
    r.get("start", p.start);
    r.finish();
    r.check(p.schedule == "constant" || p.schedule == "exponential" || p.schedule == "table",
            "schedule", "must be \"constant\", \"exponential\" or \"table\"");
    r.check(std::isfinite(p.tau) && p.tau > 0.0, "tau", "must be a finite number > 0");
    r.check(p.from_generation >= 0, "from_generation", "must be >= 0");
    r.check(p.schedule != "table" || !p.table.empty(), "table",
            "schedule \"table\" needs a non-empty table");
    TerrainParams probe;
    probe.amplitude = p.amplitude;
    probe.length = p.length;
    probe.resolution = p.resolution;
    probe.roughness = p.roughness;
    probe.start = p.start;
    const std::string why = check_terrain_params(probe);
    const char* key = why.find("amplitude") != std::string::npos    ? "amplitude"
                      : why.find("length /") != std::string::npos   ? "resolution"
                      : why.find("length") != std::string::npos     ? "length"
                      : why.find("resolution") != std::string::npos ? "resolution"
                      : why.find("roughness") != std::string::npos  ? "roughness"
                                                                    : "start";
    r.check(why.empty(), key, why);
  }
  if (const toml::table* t = network) {
    TableReader r(*t, "network.", source);
    r.get("hidden", c.network.hidden);
    r.get("activation", c.network.activation);
    r.get("features", c.network.features);
    r.get("mirrored", c.network.mirrored);
    r.finish();
  }
  if (const toml::table* t = physics) {
    TableReader r(*t, "physics.", source);
    PhysicsConfig& p = c.physics;
    r.get("control_dt", p.control_dt);
    r.get("substeps", p.substeps);
    r.get("ground_friction", p.ground_friction);
    r.get("ground_restitution", p.ground_restitution);
    r.get("spring_damping", p.spring_damping);
    r.get("anchoring", p.anchoring);
    r.finish();
    r.check(!p.control_dt || (std::isfinite(*p.control_dt) && *p.control_dt > 0.0), "control_dt",
            "must be a finite number > 0");
    r.check(!p.substeps || (*p.substeps >= 1 && *p.substeps <= 10000), "substeps",
            "must be between 1 and 10000");
    r.check(!p.ground_friction || *p.ground_friction >= 0.0, "ground_friction", "must be >= 0");
    r.check(!p.ground_restitution || (*p.ground_restitution >= 0.0 && *p.ground_restitution <= 1.0),
            "ground_restitution", "must be in [0, 1]");
    r.check(!p.spring_damping || finite_at_least(*p.spring_damping, 0.0), "spring_damping",
            "must be a finite number >= 0");
  }
  return c;
}

EvolutionConfig load_config(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path.string() + ": cannot read the config file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_config(text.str(), path.string());
}

void resolve_physics(EvolutionConfig& config, const RobotDescription& robot) {
  const WorldSettings w = world_settings(config, robot);
  PhysicsConfig& p = config.physics;
  p.control_dt = w.control_dt;
  p.substeps = w.substeps;
  p.ground_friction = w.ground_friction;
  p.ground_restitution = w.ground_restitution;
  p.spring_damping = w.spring_damping;
  p.anchoring = w.anchoring.enabled;
}

WorldSettings world_settings(const EvolutionConfig& config, const RobotDescription& robot) {
  WorldSettings w = with_defaults(WorldSettings{}, robot.world);
  const PhysicsConfig& p = config.physics;
  if (p.control_dt) w.control_dt = *p.control_dt;
  if (p.substeps) w.substeps = *p.substeps;
  if (p.ground_friction) w.ground_friction = *p.ground_friction;
  if (p.ground_restitution) w.ground_restitution = *p.ground_restitution;
  if (p.spring_damping) w.spring_damping = *p.spring_damping;
  if (p.anchoring) w.anchoring.enabled = *p.anchoring;
  return w;
}

double terrain_amplitude(const TerrainConfig& t, int generation) {
  const int n = generation - t.from_generation;
  if (n < 0) return 0.0;
  if (t.schedule == "exponential") {
    return t.amplitude * (1.0 - std::exp(-static_cast<double>(n) / t.tau));
  }
  if (t.schedule == "table") {
    if (t.table.empty()) return 0.0;
    if (n <= t.table.front().first) return t.table.front().second;
    for (std::size_t i = 1; i < t.table.size(); ++i) {
      const auto [g1, a1] = t.table[i];
      if (n <= g1) {
        const auto [g0, a0] = t.table[i - 1];
        return a0 + (a1 - a0) * static_cast<double>(n - g0) / static_cast<double>(g1 - g0);
      }
    }
    return t.table.back().second;
  }
  return t.amplitude;
}

TerrainParams episode_terrain_params(const EvolutionConfig& config, int generation, int k) {
  const TerrainConfig& t = config.terrain;
  TerrainParams p;
  p.amplitude = terrain_amplitude(t, generation);
  p.length = t.length;
  p.resolution = t.resolution;
  p.roughness = t.roughness;
  p.start = t.start;
  p.seed = t.per_generation ? derive_seed(config.seed, SeedStream::kTerrain,
                                          static_cast<std::uint64_t>(generation),
                                          static_cast<std::uint64_t>(k)) ^
                                  splitmix64(t.seed)
                            : t.seed + static_cast<std::uint64_t>(k);
  return p;
}

std::string to_toml(const EvolutionConfig& c, bool for_hash) {
  std::ostringstream s;
  const SimpleEvolutionParams& a = c.algorithm.simple;
  const char* t = "true";
  const char* f = "false";
  s << "# gaitlab evolve config (resolved: every value)\n";
  s << "seed = " << c.seed << "\n";
  if (!for_hash) {
    s << "generations = " << c.generations << "\n";
    s << "threads = " << c.threads << "\n";
  }
  s << "\n[algorithm]\n";
  s << "name = " << toml_string(c.algorithm.name) << "\n";
  s << "pool = " << a.pool << "\n";
  s << "elite = " << a.elite << "\n";
  s << "mutated = " << a.mutated << "\n";
  s << "sigma = " << toml_double(a.sigma) << "\n";
  s << "init_sigma = " << toml_double(a.init_sigma) << "\n";
  s << "crossover = " << (a.crossover ? t : f) << "\n";
  s << "median_fraction = " << toml_double(a.median_fraction) << "\n";
  s << "\n[fitness]\n";
  s << "stand_generations = " << c.fitness.stand_generations << "\n";
  s << "head_height_fraction = " << toml_double(c.fitness.head_height_fraction) << "\n";
  s << "fall_penalty = " << toml_double(c.fitness.fall_penalty) << "\n";
  s << "foot_switch_bonus = " << toml_double(c.fitness.foot_switch_bonus) << "\n";
  s << "foot_switch_hysteresis = " << toml_double(c.fitness.foot_switch_hysteresis) << "\n";
  s << "foot_switch_min_advance = " << toml_double(c.fitness.foot_switch_min_advance) << "\n";
  s << "\n[episode]\n";
  s << "seconds = " << toml_double(c.episode.seconds) << "\n";
  s << "state_noise = " << toml_double(c.episode.state_noise) << "\n";
  s << "feature_noise = " << toml_double(c.episode.feature_noise) << "\n";
  s << "torque_noise = " << toml_double(c.episode.torque_noise) << "\n";
  s << "pose_noise = " << toml_double(c.episode.pose_noise) << "\n";
  // Only when on, so that every config from before the option keeps its text and hash.
  if (c.episode.stride != 0.0) s << "stride = " << toml_double(c.episode.stride) << "\n";
  s << "episodes = " << c.episode.episodes << "\n";
  s << "aggregate = " << toml_string(c.episode.aggregate) << "\n";
  s << "\n[network]\n";
  s << "hidden = [";
  for (std::size_t i = 0; i < c.network.hidden.size(); ++i) {
    s << (i ? ", " : "") << c.network.hidden[i];
  }
  s << "]\n";
  s << "activation = " << toml_string(c.network.activation) << "\n";
  s << "features = " << toml_string(c.network.features) << "\n";
  s << "mirrored = " << (c.network.mirrored ? t : f) << "\n";
  s << "\n[physics]\n";
  const PhysicsConfig& p = c.physics;
  if (p.control_dt) s << "control_dt = " << toml_double(*p.control_dt) << "\n";
  if (p.substeps) s << "substeps = " << *p.substeps << "\n";
  if (p.ground_friction) s << "ground_friction = " << toml_double(*p.ground_friction) << "\n";
  if (p.ground_restitution) {
    s << "ground_restitution = " << toml_double(*p.ground_restitution) << "\n";
  }
  if (p.spring_damping) s << "spring_damping = " << toml_double(*p.spring_damping) << "\n";
  if (p.anchoring) s << "anchoring = " << (*p.anchoring ? t : f) << "\n";
  const TerrainConfig& tr = c.terrain;
  s << "\n[terrain]\n";
  s << "amplitude = " << toml_double(tr.amplitude) << "\n";
  s << "seed = " << tr.seed << "\n";
  s << "per_generation = " << (tr.per_generation ? t : f) << "\n";
  s << "schedule = " << toml_string(tr.schedule) << "\n";
  s << "tau = " << toml_double(tr.tau) << "\n";
  s << "from_generation = " << tr.from_generation << "\n";
  s << "table = [";
  for (std::size_t i = 0; i < tr.table.size(); ++i) {
    s << (i ? ", " : "") << "[" << tr.table[i].first << ", " << toml_double(tr.table[i].second)
      << "]";
  }
  s << "]\n";
  s << "length = " << toml_double(tr.length) << "\n";
  s << "resolution = " << toml_double(tr.resolution) << "\n";
  s << "roughness = " << toml_double(tr.roughness) << "\n";
  s << "start = " << toml_double(tr.start) << "\n";
  return s.str();
}

std::uint64_t config_hash(const EvolutionConfig& config) {
  return fnv1a64(to_toml(config, true));
}

std::unique_ptr<Optimizer> make_optimizer(const AlgorithmConfig& config, int dimension,
                                          std::uint64_t seed) {
  if (config.name == "simple") {
    return std::make_unique<SimpleEvolution>(config.simple, dimension, seed);
  }
  throw ConfigError("unknown algorithm '" + config.name + "' (known: simple)");
}

}  // namespace gaitlab
