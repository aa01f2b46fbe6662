#include "control/controller_file.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "util/atomic_file.h"
#include "util/format.h"
#include "util/hash.h"
#include "util/toml_table.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

std::string shape_text(std::span<const int> layers) {
  std::string out = "[";
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (i > 0) out += ", ";
    out += std::to_string(layers[i]);
  }
  return out + "]";
}

// The shortest decimal that reads back to exactly `value`, always a TOML float ("1.0", not "1").
std::string float_text(double value, const fs::path& path) {
  const std::string text = format_toml_double(value);
  double back = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), back);
  if (std::memcmp(&back, &value, sizeof value) != 0) {
    throw ControllerError(path.string() + ": weight " + text + " does not read back exactly");
  }
  return text;
}

constexpr std::string_view kChecksumPrefix = "fnv1a64:";

std::string checksum_line(std::uint64_t checksum) {
  // format_hex64 is "0x" and 16 digits.
  return "checksum = \"" + std::string(kChecksumPrefix) + format_hex64(checksum).substr(2) + "\"\n";
}

// `text` without its line `line` (1-based; the line's newline included).
std::string without_line(std::string_view text, std::size_t line) {
  std::size_t begin = 0;
  for (std::size_t n = 1; n < line && begin != std::string_view::npos; ++n) {
    begin = text.find('\n', begin);
    if (begin != std::string_view::npos) ++begin;
  }
  if (begin == std::string_view::npos) return std::string(text);
  const std::size_t end = text.find('\n', begin);
  std::string out(text.substr(0, begin));
  if (end != std::string_view::npos) out += text.substr(end + 1);
  return out;
}

// The top-level checksum, when the file has one: "fnv1a64:" and 16 hex digits, the FNV-1a 64 of
// the file's bytes without the checksum's own line. A file without one is accepted (that is how
// a file edited on purpose is accepted: by removing the line).
void check_checksum(const TomlTable& root, std::string_view text) {
  const toml::node* node = root.get("checksum");
  if (node == nullptr) return;
  const std::string value = root.string(*node, "checksum");
  std::uint64_t expected = 0;
  const char* end = value.data() + value.size();
  const bool ok =
      value.size() == kChecksumPrefix.size() + 16 && value.starts_with(kChecksumPrefix) &&
      std::from_chars(value.data() + kChecksumPrefix.size(), end, expected, 16).ptr == end;
  if (!ok) {
    root.fail_at(*node, "checksum",
                 "expected \"fnv1a64:\" and 16 hex digits, got \"" + value + "\"");
  }
  if (fnv1a64(without_line(text, node->source().begin.line)) != expected) {
    root.fail_at(*node, "checksum",
                 "the file does not match its checksum: it changed since it was saved (to "
                 "accept a change made on purpose, remove the checksum line)");
  }
}

const std::vector<int>& hidden_of(const ControllerFile& file) {
  return file.kind == ControllerKind::kQNet ? file.qnet.hidden : file.spec.hidden;
}

std::string robot_table(const ControllerFile& file) {
  std::string out = "\n[robot]\nname = " + to_toml_text(Value{file.robot_name}) + "\nhash = \"" +
                    format_hex64(file.robot_hash) + "\"\n";
  if (!file.joint_layout.empty()) {
    out += "joints = \"" + file.joint_layout +
           "\"  # per joint: r revolute, p passive prismatic, a actuated prismatic\n";
  }
  return out + "\n";
}

// "key = [a, b, ...]" of integers or of doubles (in the exact decimal form).
std::string int_array(std::string_view key, std::span<const int> values) {
  std::string out = std::string(key) + " = [";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += (i > 0 ? ", " : "") + std::to_string(values[i]);
  }
  return out + "]\n";
}
std::string double_array(std::string_view key, std::span<const double> values,
                         const fs::path& path) {
  std::string out = std::string(key) + " = [";
  for (std::size_t i = 0; i < values.size(); ++i) {
    out += (i % 8 == 0 ? "\n  " : " ") + float_text(values[i], path) + ",";
  }
  return out + "\n]\n";
}

// A tree policy's file (kind "qtree").
std::string render_trees(const ControllerFile& file, const fs::path& path) {
  try {
    file.trees.check(path.string());
  } catch (const ControllerError& e) {
    throw ControllerError(std::string(e.what()) + ", refusing to save");
  }
  const TreeModel& t = file.trees;
  std::string out =
      "# gaitlab controller: a learned Q function of regression trees (its greedy policy) and "
      "the robot it was made for.\n# Values are decimal, in the shortest form that reads back to "
      "the same double.\nformat = " +
      std::to_string(kControllerFormatVersion) + "\nkind = \"qtree\"\n";
  const std::size_t checksum_at = out.size();
  out += robot_table(file);
  out += "[qtree]\n" + q_tree_policy_spec_schema().to_toml(file.qtree) + "\n";
  out +=
      "[trees]\n# control/tree_q.h: node i splits on x[feature] < threshold (left, else "
      "right), or is a leaf (feature -1, its leaf index in left)\n";
  out += "inputs = " + std::to_string(t.inputs) + "\n";
  out += "base = " + float_text(t.base, path) + "\n";
  out += std::string("linear_leaves = ") + (t.linear_leaves ? "true" : "false") + "\n";
  out += std::string("float_splits = ") + (t.float_splits ? "true" : "false") + "\n";
  out += int_array("roots", t.roots) + int_array("feature", t.feature);
  out += double_array("threshold", t.threshold, path);
  out += int_array("left", t.left) + int_array("right", t.right);
  out += "# per leaf: " +
         std::string(t.linear_leaves ? "a weight per input, then the intercept" : "its value") +
         "\n" + double_array("leaf_values", t.leaf_values, path);
  out.insert(checksum_at, checksum_line(fnv1a64(out)));
  return out;
}

std::string render(const ControllerFile& file, const fs::path& path) {
  if (file.kind == ControllerKind::kQTree) return render_trees(file, path);
  for (std::size_t i = 0; i < file.weights.size(); ++i) {
    if (!std::isfinite(file.weights[i])) {
      throw ControllerError(path.string() + ": weight " + std::to_string(i) +
                            " is not finite, refusing to save");
    }
  }
  const bool has_layers = !file.layers.empty();
  if (has_layers) {
    const std::size_t count = network_parameter_count(file.layers);
    if (count != file.weights.size()) {
      throw ControllerError(path.string() + ": " + std::to_string(file.weights.size()) +
                            " weights for network " + shape_text(file.layers) + ", which has " +
                            std::to_string(count));
    }
    const bool fits =
        file.layers.size() >= 2 &&
        std::vector<int>(file.layers.begin() + 1, file.layers.end() - 1) == hidden_of(file);
    if (!fits) {
      throw ControllerError(path.string() + ": network layers " + shape_text(file.layers) +
                            " disagree with the hidden layers " + shape_text(hidden_of(file)));
    }
  }

  const bool qnet = file.kind == ControllerKind::kQNet;
  std::string out;
  out.reserve(32 * file.weights.size() + 1024);
  out += qnet
             ? "# gaitlab controller: a learned Q-network (its greedy policy) and the robot it was "
               "made for.\n"
             : "# gaitlab controller: a neural network and the robot it was made for.\n";
  out += "# Weights are decimal, in the shortest form that reads back to the same double.\n";
  out += "format = " + std::to_string(kControllerFormatVersion) + "\n";
  if (qnet) out += "kind = \"qnet\"\n";
  const std::size_t checksum_at = out.size();
  out += robot_table(file);
  if (qnet) {
    out += "[qnet]\n";
    if (has_layers) {
      out += "layers = " + shape_text(file.layers) +
             "  # features + one action per joint, hidden..., Q\n";
    }
    out += q_policy_spec_schema().to_toml(file.qnet);
  } else {
    out += "[network]\n";
    if (has_layers) {
      out += "layers = " + shape_text(file.layers) + "  # input, hidden..., output\n";
    }
    out += "hidden = " + shape_text(file.spec.hidden) + "\n";
    out += "activation = \"" + std::string(to_string(file.spec.activation)) + "\"\n";
    out += "features = \"" + std::string(to_string(file.spec.features)) + "\"\n";
    out += std::string("mirrored = ") + (file.spec.mirrored ? "true" : "false") + "\n";
    if (file.spec.clock_period > 0.0) {
      out += "clock_period = " + format_toml_double(file.spec.clock_period) + "  # s\n";
    }
  }
  out += "\n";
  out += "[weights]\n";
  out += "count = " + std::to_string(file.weights.size()) + "\n";
  out += "# Per layer from the input side: the weight matrix row-major (row i: the weights into\n";
  out += "# neuron i), then the layer's biases. See control/network.h.\n";
  out += "values = [\n";
  std::size_t k = 0;
  auto line = [&](std::size_t n) {
    out += " ";
    for (std::size_t i = 0; i < n; ++i, ++k) {
      out += ' ';
      out += float_text(file.weights[k], path);
      out += ',';
    }
    out += "\n";
  };
  if (has_layers) {
    for (std::size_t l = 1; l < file.layers.size(); ++l) {
      const auto rows = static_cast<std::size_t>(file.layers[l]);
      const auto cols = static_cast<std::size_t>(file.layers[l - 1]);
      out += "  # layer " + std::to_string(l) + ": " + std::to_string(rows) + " neurons x " +
             std::to_string(cols) + " inputs, one line per neuron\n";
      for (std::size_t r = 0; r < rows; ++r) line(cols);
      out += "  # layer " + std::to_string(l) + ": " + std::to_string(rows) + " biases\n";
      line(rows);
    }
  } else {
    while (k < file.weights.size()) line(std::min<std::size_t>(8, file.weights.size() - k));
  }
  out += "]\n";
  // The checksum covers the file as it is without its own line.
  out.insert(checksum_at, checksum_line(fnv1a64(out)));
  return out;
}

void write_atomically(const fs::path& path, const std::string& content) {
  try {
    write_file_atomically(path, content);
  } catch (const Error& e) {
    throw ControllerError(e.what());
  }
}

// The [weights] table: count and values, every value a finite number.
std::vector<double> read_weights(const TomlTable& root) {
  const toml::table* t = root.table("weights");
  if (t == nullptr) root.fail_missing("weights", "a [weights] table with count and values");
  const TomlTable weights(*t, root.source(), "weights");
  weights.check_keys({"count", "values"});
  const toml::node& count_node = weights.required("count", "count = N (the number of weights)");
  const std::int64_t count = weights.integer(count_node, "count", 0, 1'000'000'000);
  const toml::node& values_node = weights.required("values", "values = [ ... ] (the weights)");
  const toml::array* values = values_node.as_array();
  if (values == nullptr) {
    weights.fail_at(values_node, "values",
                    "expected an array of numbers, got " + type_name(values_node));
  }
  std::vector<double> out;
  out.reserve(values->size());
  for (std::size_t i = 0; i < values->size(); ++i) {
    out.push_back(weights.finite(*values->get(i), "values",
                                 "a finite number as element " + std::to_string(i + 1)));
  }
  if (static_cast<std::uint64_t>(count) != out.size()) {
    weights.fail_at(values_node, "values",
                    "holds " + std::to_string(out.size()) + " numbers but count is " +
                        std::to_string(count) + " (truncated or edited?)");
  }
  return out;
}

// An array of numbers under `key` of `table`, each read by `element(node, what)`.
template <class Element>
auto read_array(const TomlTable& table, std::string_view key, Element element) {
  const toml::node& node = table.required(key, std::string(key) + " = [ ... ]");
  const toml::array* values = node.as_array();
  if (values == nullptr) {
    table.fail_at(node, key, "expected an array of numbers, got " + type_name(node));
  }
  std::vector<decltype(element(node, std::string()))> out;
  out.reserve(values->size());
  for (std::size_t i = 0; i < values->size(); ++i) {
    out.push_back(element(*values->get(i), "element " + std::to_string(i + 1)));
  }
  return out;
}

// [trees]: a TreeModel, checked whole (control/tree_q.h).
TreeModel read_trees(const TomlTable& root) {
  const toml::table* t = root.table("trees");
  if (t == nullptr) root.fail_missing("trees", "a [trees] table (control/tree_q.h)");
  const TomlTable trees(*t, root.source(), "trees");
  trees.check_keys({"inputs", "base", "linear_leaves", "float_splits", "roots", "feature",
                    "threshold", "left", "right", "leaf_values"});
  const auto ints = [&](std::string_view key, std::int64_t lo) {
    return read_array(trees, key, [&](const toml::node& n, const std::string&) {
      return static_cast<int>(trees.integer(n, key, lo, 1'000'000'000));
    });
  };
  const auto reals = [&](std::string_view key) {
    return read_array(trees, key, [&](const toml::node& n, const std::string& what) {
      return trees.finite(n, key, "a finite number as " + what);
    });
  };
  TreeModel m;
  m.inputs = static_cast<int>(
      trees.integer(trees.required("inputs", "inputs = N"), "inputs", 1, 1'000'000));
  m.base = trees.finite(trees.required("base", "base = X"), "base", "a finite number");
  m.linear_leaves =
      trees.boolean(trees.required("linear_leaves", "true or false"), "linear_leaves");
  m.float_splits = trees.boolean(trees.required("float_splits", "true or false"), "float_splits");
  m.roots = ints("roots", 0);
  m.feature = ints("feature", -1);
  m.threshold = reals("threshold");
  m.left = ints("left", 0);
  m.right = ints("right", 0);
  m.leaf_values = reals("leaf_values");
  m.check(root.source());
  return m;
}

// [robot]: the name and the description hash, "0x" and up to 16 hex digits.
void read_robot(const TomlTable& root, ControllerFile& file) {
  const toml::table* t = root.table("robot");
  if (t == nullptr) root.fail_missing("robot", "a [robot] table with name and hash");
  const TomlTable robot(*t, root.source(), "robot");
  robot.check_keys({"name", "hash", "joints"});
  file.robot_name = robot.string(robot.required("name", "name = \"ROBOT\""), "name");
  if (const toml::node* n = robot.get("joints")) {
    file.joint_layout = robot.string(*n, "joints");
    const bool ok = !file.joint_layout.empty() &&
                    file.joint_layout.find_first_not_of("rpa") == std::string::npos;
    if (!ok) {
      robot.fail_at(*n, "joints",
                    "expected one letter per joint (r revolute, p passive prismatic, a actuated "
                    "prismatic), got " +
                        quote_for_message(file.joint_layout, '"'));
    }
  }
  const toml::node& hash_node = robot.required("hash", "hash = \"0x...\"");
  const std::string hash = robot.string(hash_node, "hash");
  const char* begin = hash.data() + 2;
  const char* end = hash.data() + hash.size();
  const bool ok = hash.size() > 2 && hash.size() <= 18 && hash.starts_with("0x") &&
                  std::from_chars(begin, end, file.robot_hash, 16).ptr == end;
  if (!ok) {
    robot.fail_at(hash_node, "hash",
                  "expected \"0x\" and up to 16 hex digits, got " + quote_for_message(hash, '"'));
  }
}

// The optional `layers` of a [network] or [qnet] table: the whole shape, which must agree with
// the table's hidden layers.
void read_layers(const TomlTable& table, ControllerFile& file) {
  const toml::node* n = table.get("layers");
  if (n == nullptr) return;
  const toml::array* a = n->as_array();
  if (a == nullptr || a->size() < 2) {
    table.fail_at(*n, "layers", "expected [inputs, hidden..., outputs], got " + type_name(*n));
  }
  for (const toml::node& e : *a) {
    file.layers.push_back(static_cast<int>(table.integer(e, "layers", 1, 1'000'000)));
  }
  const bool fits =
      std::vector<int>(file.layers.begin() + 1, file.layers.end() - 1) == hidden_of(file);
  if (!fits) {
    table.fail_at(
        *n, "layers",
        shape_text(file.layers) + " disagrees with hidden " + shape_text(hidden_of(file)));
  }
}

// A spec table ([network], [qnet] or [qtree]) through its schema: every key required (a file says
// what it was made with) but those in `optional`, and for a network (any but kind qtree)
// optionally the whole shape as layers.
template <class T>
void read_spec_table(const TomlTable& root, const Schema<T>& schema, T& out,
                     std::initializer_list<std::string_view> optional, ControllerFile& file) {
  const std::string name = schema.name();
  const toml::table* t = root.table(name);
  if (t == nullptr) root.fail_missing(name, "a [" + name + "] table");
  const TomlTable table(*t, root.source(), name);
  std::vector<std::string> keys = schema.keys();
  const bool network = file.kind != ControllerKind::kQTree;
  if (network) keys.push_back("layers");
  table.check_keys(keys);
  for (const FieldSpec& f : schema.fields()) {
    if (std::find(optional.begin(), optional.end(), f.key) == optional.end()) {
      table.required(f.key, expected_text(f));
    }
  }
  std::vector<Setting> settings;
  for (Setting& s : settings_of(*t, root.source())) {
    if (s.key != "layers") settings.push_back(std::move(s));
  }
  schema.apply(out, settings, name);
  if (network) read_layers(table, file);
}

// The kind line: absent (an evolved network, as every file before the kinds), "network" or
// "qnet".
ControllerKind read_kind(const TomlTable& root) {
  const toml::node* node = root.get("kind");
  if (node == nullptr) return ControllerKind::kNetwork;
  const std::string kind = root.string(*node, "kind");
  if (kind == "network") return ControllerKind::kNetwork;
  if (kind == "qnet") return ControllerKind::kQNet;
  if (kind == "qtree") return ControllerKind::kQTree;
  root.fail_at(*node, "kind",
               "expected \"network\", \"qnet\" or \"qtree\", got " + quote_for_message(kind, '"'));
}

ControllerFile parse_controller_text(std::string_view text, const std::string& name) {
  const toml::table doc = parse_toml(text, name);
  const TomlTable root(doc, name, "");
  const toml::node* format = root.get("format");
  if (format == nullptr) {
    root.fail_missing("format", "format = " + std::to_string(kControllerFormatVersion) +
                                    " (not a gaitlab controller file?)");
  }
  const std::int64_t version = root.integer(*format, "format", 0, 1'000'000);
  if (version != kControllerFormatVersion) {
    root.fail_at(*format, "format",
                 "version " + std::to_string(version) + " is not supported (this gaitlab reads " +
                     std::to_string(kControllerFormatVersion) + ")");
  }
  ControllerFile file;
  file.kind = read_kind(root);
  if (file.kind == ControllerKind::kQTree) {
    root.check_keys({"format", "kind", "checksum", "robot", "qtree", "trees"});
    read_robot(root, file);
    read_spec_table(root, q_tree_policy_spec_schema(), file.qtree, {}, file);
    file.trees = read_trees(root);
    check_checksum(root, text);
    return file;
  }
  const bool qnet = file.kind == ControllerKind::kQNet;
  root.check_keys({"format", "kind", "checksum", "robot", qnet ? "qnet" : "network", "weights"});
  read_robot(root, file);
  if (qnet) {
    read_spec_table(root, q_policy_spec_schema(), file.qnet, {}, file);
  } else {
    // clock_period may be left out: a network without a clock does (so the files written
    // before the clock existed read as they did, and new files of such networks are the same
    // bytes).
    read_spec_table(root, controller_spec_schema(), file.spec, {"clock_period"}, file);
  }
  file.weights = read_weights(root);
  // Last, so that a truncated or mistyped file is reported for what is wrong with it.
  check_checksum(root, text);
  return file;
}

}  // namespace

std::string joint_layout(const RobotDescription& robot) {
  std::string out;
  bool prismatic = false;
  for (const JointDesc& j : robot.joints) {
    prismatic = prismatic || j.prismatic();
    out += !j.prismatic() ? 'r' : j.actuated ? 'a' : 'p';
  }
  return prismatic ? out : std::string();
}

ControllerFile make_controller_file(const Controller& controller, const RobotDescription& robot) {
  ControllerFile file;
  file.spec = controller.spec();
  file.robot_name = robot.name;
  file.robot_hash = robot.hash;
  file.joint_layout = joint_layout(robot);
  file.weights.assign(controller.parameters().begin(), controller.parameters().end());
  file.layers = controller.layer_sizes();
  return file;
}

ControllerFile make_controller_file(const QPolicySpec& spec, std::span<const double> weights,
                                    const RobotDescription& robot) {
  ControllerFile file;
  file.kind = ControllerKind::kQNet;
  file.qnet = spec;
  file.robot_name = robot.name;
  file.robot_hash = robot.hash;
  file.joint_layout = joint_layout(robot);
  file.weights.assign(weights.begin(), weights.end());
  file.layers = q_network_shape(robot, spec);
  return file;
}

ControllerFile make_controller_file(const QTreePolicySpec& spec, TreeModel trees,
                                    const RobotDescription& robot) {
  ControllerFile file;
  file.kind = ControllerKind::kQTree;
  file.qtree = spec;
  file.trees = std::move(trees);
  file.robot_name = robot.name;
  file.robot_hash = robot.hash;
  file.joint_layout = joint_layout(robot);
  return file;
}

void save_controller(const fs::path& path, const ControllerFile& file) {
  write_atomically(path, render(file, path));
}

ControllerFile parse_controller_file(std::string_view text, const std::string& source) {
  try {
    return parse_controller_text(text, source);
  } catch (const TomlError& e) {
    throw ControllerError(e.what());
  } catch (const SettingError& e) {
    throw ControllerError(e.what());
  }
}

std::string read_controller_text(const fs::path& path) {
  try {
    return read_text_file(path.string(), "a controller file (.controller.toml)");
  } catch (const TomlError& e) {
    throw ControllerError(e.what());
  }
}

ControllerFile read_controller_file(const fs::path& path) {
  return parse_controller_file(read_controller_text(path), path.string());
}

namespace {

// "revolute joints only" for the empty layout (files without one), else the counts of each
// kind and the layout itself: "13 revolute and 2 passive prismatic joints (rrpprrrrrrrrrrr)".
std::string describe_layout(const std::string& layout) {
  if (layout.empty()) return "revolute joints only";
  const auto count = [&](char c) { return std::count(layout.begin(), layout.end(), c); };
  std::string out;
  const std::pair<char, const char*> kinds[] = {
      {'r', "revolute"}, {'p', "passive prismatic"}, {'a', "actuated prismatic"}};
  for (const auto& [c, what] : kinds) {
    if (count(c) == 0) continue;
    out += (out.empty() ? "" : " and ") + std::to_string(count(c)) + " " + what;
  }
  return out + (layout.size() == 1 ? " joint (" : " joints (") + layout + ")";
}

void check_tree_inputs(const ControllerFile& file, const RobotDescription& robot,
                       const std::string& name) {
  int inputs = 0;
  try {
    inputs = q_tree_inputs(robot, file.qtree);
  } catch (const ControllerError& e) {
    throw ControllerError(name + ": " + e.what());
  }
  if (file.trees.inputs != inputs) {
    throw ControllerError(name + ": trees of " + std::to_string(file.trees.inputs) +
                          " inputs do not fit robot '" + robot.name + "', which needs " +
                          std::to_string(inputs));
  }
}

}  // namespace

ControllerFile load_controller(const fs::path& path, const RobotDescription& robot) {
  ControllerFile file = read_controller_file(path);
  return checked_for_robot(std::move(file), path.string(), robot);
}

ControllerFile parse_controller(std::string_view text, const std::string& source,
                                const RobotDescription& robot) {
  return checked_for_robot(parse_controller_file(text, source), source, robot);
}

ControllerFile checked_for_robot(ControllerFile file, const std::string& name,
                                 const RobotDescription& robot) {
  // The joint kinds first: they decide the network's inputs and outputs, and say why a
  // controller of the plain humanoid cannot drive the sprung one.
  if (const std::string layout = joint_layout(robot); file.joint_layout != layout) {
    throw ControllerError(name + ": made for robot " + quote_for_message(file.robot_name) +
                          " with " + describe_layout(file.joint_layout) + ", but robot '" +
                          robot.name + "' has " + describe_layout(layout) +
                          ": the controller's inputs and outputs do not fit its joints");
  }
  if (file.robot_name != robot.name) {
    throw ControllerError(name + ": made for robot " + quote_for_message(file.robot_name) +
                          ", not for robot '" + robot.name + "'" +
                          (robot.source.empty() ? "" : " (" + robot.source + ")"));
  }
  if (file.robot_hash != robot.hash) {
    throw ControllerError(name + ": made for robot " + quote_for_message(file.robot_name) +
                          " with description hash " + format_hex64(file.robot_hash) +
                          ", but this robot '" + robot.name + "' has hash " +
                          format_hex64(robot.hash) + " (its description changed)");
  }
  if (file.kind == ControllerKind::kQTree) {
    check_tree_inputs(file, robot, name);
    return file;
  }
  std::vector<int> shape;
  try {
    shape = file.kind == ControllerKind::kQNet ? q_network_shape(robot, file.qnet)
                                               : network_shape(robot, file.spec);
  } catch (const ControllerError& e) {
    throw ControllerError(name + ": " + e.what());
  }
  if (!file.layers.empty() && file.layers != shape) {
    throw ControllerError(name + ": network " + shape_text(file.layers) + " does not fit robot '" +
                          robot.name + "', which needs " + shape_text(shape));
  }
  const std::size_t count = network_parameter_count(shape);
  if (file.weights.size() != count) {
    throw ControllerError(name + ": " + std::to_string(file.weights.size()) +
                          " weights, but network " + shape_text(shape) + " has " +
                          std::to_string(count));
  }
  file.layers = shape;
  return file;
}

Controller make_controller(const ControllerFile& file, const RobotDescription& robot) {
  if (file.kind != ControllerKind::kNetwork) {
    throw ControllerError(std::string("a learned Q policy (kind \"") +
                          (file.kind == ControllerKind::kQNet ? "qnet" : "qtree") +
                          "\") where an evolved network controller is needed");
  }
  Controller controller(robot, file.spec);
  controller.set_parameters(file.weights);
  return controller;
}

std::unique_ptr<Policy> make_policy(const ControllerFile& file, const RobotDescription& robot) {
  if (file.kind == ControllerKind::kQNet) {
    return std::make_unique<QPolicy>(robot, file.qnet, file.weights);
  }
  if (file.kind == ControllerKind::kQTree) {
    return std::make_unique<QTreePolicy>(robot, file.qtree, file.trees);
  }
  return std::make_unique<Controller>(make_controller(file, robot));
}

}  // namespace gaitlab
