#include "control/controller_file.h"

#include <toml++/toml.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "util/atomic_file.h"

namespace gaitlab {
namespace {

namespace fs = std::filesystem;

std::string one_line(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

std::string shape_text(std::span<const int> layers) {
  std::string out = "[";
  for (std::size_t i = 0; i < layers.size(); ++i) {
    if (i > 0) out += ", ";
    out += std::to_string(layers[i]);
  }
  return out + "]";
}

// 'key', built by appends (GCC 12 warns falsely on "'" + std::string(...)).
std::string quoted(std::string_view key) {
  std::string out = "'";
  out += key;
  out += '\'';
  return out;
}

std::string hash_text(std::uint64_t hash) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(hash));
  return buf;
}

// A TOML basic string.
std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

// The shortest decimal that reads back to exactly `value`, always a TOML float ("1.0", not "1").
std::string float_text(double value, const fs::path& path) {
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  std::string text(buf, result.ptr);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  double back = 0.0;
  std::from_chars(text.data(), text.data() + text.size(), back);
  if (std::memcmp(&back, &value, sizeof value) != 0) {
    throw ControllerError(path.string() + ": weight " + text + " does not read back exactly");
  }
  return text;
}

std::string render(const ControllerFile& file, const fs::path& path) {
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
        std::vector<int>(file.layers.begin() + 1, file.layers.end() - 1) == file.spec.hidden;
    if (!fits) {
      throw ControllerError(path.string() + ": network layers " + shape_text(file.layers) +
                            " disagree with the hidden layers " + shape_text(file.spec.hidden));
    }
  }

  std::string out;
  out.reserve(32 * file.weights.size() + 1024);
  out += "# gaitlab controller: a neural network and the robot it was made for.\n";
  out += "# Weights are decimal, in the shortest form that reads back to the same double.\n";
  out += "format = " + std::to_string(kControllerFormatVersion) + "\n\n";
  out += "[robot]\n";
  out += "name = " + toml_string(file.robot_name) + "\n";
  out += "hash = \"" + hash_text(file.robot_hash) + "\"\n\n";
  out += "[network]\n";
  if (has_layers) {
    out += "layers = " + shape_text(file.layers) + "  # input, hidden..., output\n";
  }
  out += "hidden = " + shape_text(file.spec.hidden) + "\n";
  out += "activation = \"" + std::string(to_string(file.spec.activation)) + "\"\n";
  out += "features = \"" + std::string(to_string(file.spec.features)) + "\"\n";
  out += std::string("mirrored = ") + (file.spec.mirrored ? "true" : "false") + "\n\n";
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
  return out;
}

std::string errno_text() {
  return std::strerror(errno);
}

void write_atomically(const fs::path& path, const std::string& content) {
  try {
    write_file_atomically(path, content);
  } catch (const std::runtime_error& e) {
    throw ControllerError(e.what());
  }
}

// Reads values out of a parsed controller file; every failure names the file, and the line and
// column when the value is there but wrong.
class Reader {
 public:
  Reader(std::string file, const toml::table& root) : file_(std::move(file)), root_(root) {}

  [[noreturn]] void fail(const toml::node* node, const std::string& problem) const {
    std::string where = file_;
    if (node != nullptr && node->source().begin.line > 0) {
      where += ":" + std::to_string(node->source().begin.line) + ":" +
               std::to_string(node->source().begin.column);
    }
    throw ControllerError(where + ": " + problem);
  }

  const toml::node& require(std::string_view key) const {
    const toml::node* node = root_.at_path(key).node();
    if (node == nullptr) fail(nullptr, "missing key " + quoted(key));
    return *node;
  }

  std::string string(std::string_view key) const {
    const toml::node& node = require(key);
    if (!node.is_string()) fail(&node, quoted(key) + " must be a string");
    return node.as_string()->get();
  }

  std::int64_t integer(std::string_view key) const {
    const toml::node& node = require(key);
    if (!node.is_integer()) fail(&node, quoted(key) + " must be an integer");
    return node.as_integer()->get();
  }

  bool boolean(std::string_view key) const {
    const toml::node& node = require(key);
    if (!node.is_boolean()) fail(&node, quoted(key) + " must be true or false");
    return node.as_boolean()->get();
  }

  std::vector<int> sizes(std::string_view key) const {
    const toml::node& node = require(key);
    const toml::array* array = node.as_array();
    if (array == nullptr) fail(&node, quoted(key) + " must be an array of sizes");
    std::vector<int> out;
    for (const toml::node& element : *array) {
      const auto* value = element.as_integer();
      if (value == nullptr || value->get() < 1 || value->get() > 1'000'000) {
        fail(&element, quoted(key) + " must hold layer sizes from 1 to 1000000");
      }
      out.push_back(static_cast<int>(value->get()));
    }
    return out;
  }

  const toml::node* find(std::string_view key) const { return root_.at_path(key).node(); }

 private:
  std::string file_;
  const toml::table& root_;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ControllerError(path.string() + ": cannot open: " + errno_text());
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ControllerError(path.string() + ": cannot read: " + errno_text());
  return std::move(text).str();
}

}  // namespace

ControllerFile make_controller_file(const Controller& controller, const RobotDescription& robot) {
  ControllerFile file;
  file.spec = controller.spec();
  file.robot_name = robot.name;
  file.robot_hash = robot.hash;
  file.weights.assign(controller.parameters().begin(), controller.parameters().end());
  file.layers = controller.layer_sizes();
  return file;
}

void save_controller(const fs::path& path, const ControllerFile& file) {
  write_atomically(path, render(file, path));
}

ControllerFile read_controller_file(const fs::path& path) {
  const std::string name = path.string();
  const std::string text = read_text(path);
  toml::table root;
  try {
    root = toml::parse(text, name);
  } catch (const toml::parse_error& e) {
    throw ControllerError(name + ":" + std::to_string(e.source().begin.line) + ":" +
                          std::to_string(e.source().begin.column) +
                          ": not valid TOML (corrupt or truncated?): " + one_line(e.description()));
  }
  const Reader reader(name, root);

  const toml::node* format = reader.find("format");
  if (format == nullptr) {
    reader.fail(nullptr, "missing key 'format' (not a gaitlab controller file?)");
  }
  const std::int64_t version = reader.integer("format");
  if (version != kControllerFormatVersion) {
    reader.fail(format, "format version " + std::to_string(version) +
                            " is not supported (this gaitlab reads version " +
                            std::to_string(kControllerFormatVersion) + ")");
  }

  ControllerFile file;
  file.robot_name = reader.string("robot.name");
  {
    const std::string hash = reader.string("robot.hash");
    std::uint64_t value = 0;
    const char* begin = hash.data() + 2;
    const char* end = hash.data() + hash.size();
    const bool ok = hash.size() > 2 && hash.size() <= 18 && hash.starts_with("0x") &&
                    std::from_chars(begin, end, value, 16).ptr == end;
    if (!ok) {
      reader.fail(&reader.require("robot.hash"),
                  "'robot.hash' must be \"0x\" and up to 16 hex digits, not '" + hash + "'");
    }
    file.robot_hash = value;
  }

  file.spec.hidden = reader.sizes("network.hidden");
  {
    const std::string name_text = reader.string("network.activation");
    const auto activation = parse_activation(name_text);
    if (!activation) {
      reader.fail(&reader.require("network.activation"),
                  "'network.activation' is '" + name_text + "', not one of: sigmoid, tanh");
    }
    file.spec.activation = *activation;
  }
  {
    const std::string name_text = reader.string("network.features");
    const auto features = parse_feature_set(name_text);
    if (!features) {
      reader.fail(&reader.require("network.features"),
                  "'network.features' is '" + name_text +
                      "', not one of: " + std::string(feature_set_names()));
    }
    file.spec.features = *features;
  }
  file.spec.mirrored = reader.boolean("network.mirrored");
  if (reader.find("network.layers") != nullptr) {
    file.layers = reader.sizes("network.layers");
    const bool fits =
        file.layers.size() >= 2 &&
        std::vector<int>(file.layers.begin() + 1, file.layers.end() - 1) == file.spec.hidden;
    if (!fits) {
      reader.fail(&reader.require("network.layers"), "'network.layers' " + shape_text(file.layers) +
                                                         " disagrees with 'network.hidden' " +
                                                         shape_text(file.spec.hidden));
    }
  }

  const std::int64_t count = reader.integer("weights.count");
  const toml::node& values_node = reader.require("weights.values");
  const toml::array* values = values_node.as_array();
  if (values == nullptr) reader.fail(&values_node, "'weights.values' must be an array of numbers");
  file.weights.reserve(values->size());
  for (std::size_t i = 0; i < values->size(); ++i) {
    const toml::node& element = *values->get(i);
    double value = 0.0;
    if (const auto* f = element.as_floating_point()) {
      value = f->get();
    } else if (const auto* n = element.as_integer()) {
      value = static_cast<double>(n->get());
    } else {
      reader.fail(&element, "weights.values[" + std::to_string(i) + "] is not a number");
    }
    if (!std::isfinite(value)) {
      reader.fail(&element, "weights.values[" + std::to_string(i) + "] is not finite");
    }
    file.weights.push_back(value);
  }
  if (count < 0 || static_cast<std::uint64_t>(count) != file.weights.size()) {
    reader.fail(&values_node,
                "'weights.count' is " + std::to_string(count) + " but 'weights.values' holds " +
                    std::to_string(file.weights.size()) + " numbers (truncated or edited?)");
  }
  return file;
}

ControllerFile load_controller(const fs::path& path, const RobotDescription& robot) {
  const std::string name = path.string();
  ControllerFile file = read_controller_file(path);
  if (file.robot_name != robot.name) {
    throw ControllerError(name + ": made for robot '" + file.robot_name + "', not for robot '" +
                          robot.name + "'" +
                          (robot.source.empty() ? "" : " (" + robot.source + ")"));
  }
  if (file.robot_hash != robot.hash) {
    throw ControllerError(name + ": made for robot '" + file.robot_name +
                          "' with description hash " + hash_text(file.robot_hash) +
                          ", but this robot '" + robot.name + "' has hash " +
                          hash_text(robot.hash) + " (its description changed)");
  }
  std::vector<int> shape;
  try {
    shape = network_shape(robot, file.spec);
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
  Controller controller(robot, file.spec);
  controller.set_parameters(file.weights);
  return controller;
}

}  // namespace gaitlab
