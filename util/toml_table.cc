#include "util/toml_table.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "util/format.h"
#include "util/read_file.h"

namespace gaitlab {

namespace {

std::string join(std::span<const std::string> items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    out += items[i];
  }
  return out;
}

// Levenshtein distance.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + cost});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

void throw_at(std::string_view source, const toml::source_region& region,
              const std::string& message) {
  std::string line = position(source, region) + ": " + message;
  std::replace(line.begin(), line.end(), '\n', ' ');
  throw TomlError(line);
}

toml::table parse_toml(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    // toml++ quotes the characters it saw, raw: escaped like any text from the file.
    throw_at(source, e.source(),
             "TOML syntax error: " + quote_for_message(e.description(), '\0', kMessagePathLimit));
  }
}

std::string read_text_file(const std::string& path, std::string_view expected) {
  try {
    return read_file_bounded(path, kTextFileLimit);
  } catch (const FileReadError& e) {
    throw TomlError(path + ":1:1: file: " + e.reason() + "; expected " + std::string(expected));
  }
}

std::string position(std::string_view source, const toml::source_region& region) {
  const auto line = region.begin.line == 0 ? 1u : region.begin.line;
  const auto column = region.begin.line == 0 ? 1u : region.begin.column;
  return std::string(source) + ":" + std::to_string(line) + ":" + std::to_string(column);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a float";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
      return "a date";
    case toml::node_type::time:
      return "a time";
    case toml::node_type::date_time:
      return "a date-time";
    case toml::node_type::none:
      break;
  }
  return "nothing";
}

Value to_value(const toml::node& node) {
  if (const auto* b = node.as_boolean()) return {b->get()};
  if (const auto* i = node.as_integer()) return {i->get()};
  if (const auto* f = node.as_floating_point()) return {f->get()};
  if (const auto* s = node.as_string()) return {s->get()};
  ValueList list;
  if (const auto* a = node.as_array()) {
    for (const toml::node& e : *a) list.push_back(to_value(e));
  }
  return {std::move(list)};
}

std::vector<Setting> settings_of(const toml::table& table, std::string_view source,
                                 std::string_view prefix) {
  std::vector<Setting> out;
  for (auto&& [key, node] : table) {
    if (node.is_table()) continue;
    out.push_back({std::string(prefix) + std::string(key.str()), to_value(node),
                   position(source, node.source())});
  }
  return out;
}

std::string message_number(double v) {
  return format_double(v);
}

std::string in_quotes(std::string_view s) {
  return quote_for_message(s);
}

std::string closest(std::string_view word, std::span<const std::string> candidates) {
  std::string best;
  std::size_t best_distance = 3;
  for (const std::string& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_distance) {
      best_distance = d;
      best = c;
    }
  }
  return best;
}

bool is_plain_name(std::string_view s) {
  if (s.empty()) return false;
  for (const char c : s) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '-' || c == '.';
    if (!plain) return false;
  }
  return true;
}

void TomlTable::use_name_in_context(std::string_view kind) {
  const toml::node* n = get("name");
  if (n == nullptr || !n->is_string() || !is_plain_name(n->as_string()->get())) return;
  context_ = std::string(kind) + " " + in_quotes(n->as_string()->get());
}

void TomlTable::check_keys(std::span<const std::string> allowed) const {
  for (auto&& [key, value] : table_) {
    const std::string name(key.str());
    if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) continue;
    const std::string guess = closest(name, allowed);
    std::string message = "unknown key";
    if (!guess.empty()) {
      message += " (did you mean " + in_quotes(guess) + "?)";
    } else {
      message += "; expected one of " + join(allowed);
    }
    throw_at(source_, key.source(), key_prefix(name) + message);
  }
}

const toml::node& TomlTable::required(std::string_view key, const std::string& expected) const {
  const toml::node* n = get(key);
  if (n == nullptr) fail_missing(key, expected);
  return *n;
}

const toml::table* TomlTable::table(std::string_view key) const {
  const toml::node* n = get(key);
  if (n == nullptr) return nullptr;
  const auto* t = n->as_table();
  if (t == nullptr) {
    const std::string name =
        context_.empty() ? std::string(key) : context_ + "." + std::string(key);
    fail_at(*n, key, "expected a table [" + name + "], got " + type_name(*n));
  }
  return t;
}

std::vector<const toml::table*> TomlTable::array_of_tables(std::string_view key,
                                                           bool required) const {
  std::vector<const toml::table*> out;
  const toml::node* n = get(key);
  const std::string header = "[[" + std::string(key) + "]]";
  if (n == nullptr) {
    if (required) fail_missing(key, "at least one " + header + " table");
    return out;
  }
  const auto* a = n->as_array();
  if (a == nullptr) {
    fail_at(*n, key,
            "expected " + header + " tables, got " + type_name(*n) +
                (n->is_table() ? " (write " + header + ", not [" + std::string(key) + "])" : ""));
  }
  if (a->empty() && required) fail_at(*n, key, "expected at least one " + header + " table");
  for (const toml::node& e : *a) {
    const auto* t = e.as_table();
    if (t == nullptr) fail_at(e, key, "expected " + header + " tables, got " + type_name(e));
    out.push_back(t);
  }
  return out;
}

std::string TomlTable::key_prefix(std::string_view key) const {
  // The key may come from the file (an unknown one): echoed safely.
  return (context_.empty() ? std::string() : context_ + ": ") + quote_for_message(key, '\0') + ": ";
}

void TomlTable::fail_at(const toml::node& node, std::string_view key,
                        const std::string& message) const {
  throw_at(source_, node.source(), key_prefix(key) + message);
}

void TomlTable::fail_here(const std::string& message) const {
  throw_at(source_, table_.source(),
           (context_.empty() ? std::string() : context_ + ": ") + message);
}

void TomlTable::fail_missing(std::string_view key, const std::string& expected) const {
  fail_here(std::string(key) + ": missing; expected " + expected);
}

std::string TomlTable::string(const toml::node& n, std::string_view key) const {
  const auto* s = n.as_string();
  if (s == nullptr) fail_at(n, key, "expected a string, got " + type_name(n));
  return s->get();
}

std::string TomlTable::name(const toml::node& n, std::string_view key) const {
  std::string s = string(n, key);
  if (s.empty()) fail_at(n, key, "expected a non-empty name");
  if (!is_plain_name(s)) {
    fail_at(n, key,
            "name " + quote_for_message(s, '"') +
                " has a character other than letters, digits, '_', "
                "'-' and '.'; expected a plain name like \"knee_l\"");
  }
  return s;
}

bool TomlTable::boolean(const toml::node& n, std::string_view key) const {
  const auto* b = n.as_boolean();
  if (b == nullptr) fail_at(n, key, "expected true or false, got " + type_name(n));
  return b->get();
}

double TomlTable::number(const toml::node& n, std::string_view key,
                         const std::string& expected) const {
  double v = 0.0;
  if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    fail_at(n, key, "expected " + expected + ", got " + type_name(n));
  }
  if (std::isnan(v)) fail_at(n, key, "expected " + expected + ", got nan");
  return v;
}

double TomlTable::finite(const toml::node& n, std::string_view key,
                         const std::string& expected) const {
  const double v = number(n, key, expected);
  if (!std::isfinite(v)) fail_at(n, key, "expected " + expected + ", got " + message_number(v));
  return v;
}

double TomlTable::positive(const toml::node& n, std::string_view key,
                           const std::string& unit) const {
  const std::string expected = "a positive number (" + unit + ")";
  const double v = finite(n, key, expected);
  if (!(v > 0.0)) fail_at(n, key, "expected " + expected + ", got " + message_number(v));
  return v;
}

double TomlTable::non_negative(const toml::node& n, std::string_view key,
                               const std::string& unit) const {
  const std::string expected = "a number >= 0 (" + unit + ")";
  const double v = finite(n, key, expected);
  if (v < 0.0) fail_at(n, key, "expected " + expected + ", got " + message_number(v));
  return v;
}

std::int64_t TomlTable::integer(const toml::node& n, std::string_view key, std::int64_t lo,
                                std::int64_t hi) const {
  const std::string expected =
      "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  const auto* i = n.as_integer();
  if (i == nullptr) fail_at(n, key, "expected " + expected + ", got " + type_name(n));
  if (i->get() < lo || i->get() > hi) {
    fail_at(n, key, "expected " + expected + ", got " + std::to_string(i->get()));
  }
  return i->get();
}

std::pair<double, double> TomlTable::pair(const toml::node& n, std::string_view key,
                                          const std::string& what) const {
  const auto* a = n.as_array();
  const std::string expected = "an array of 2 numbers " + what;
  if (a == nullptr) fail_at(n, key, "expected " + expected + ", got " + type_name(n));
  if (a->size() != 2) {
    fail_at(n, key,
            "expected " + expected + ", got " + std::to_string(a->size()) +
                (a->size() == 1 ? " element" : " elements"));
  }
  double v[2];
  for (std::size_t i = 0; i < 2; ++i) {
    const toml::node& e = *a->get(i);
    if (!e.is_number()) {
      fail_at(e, key,
              "expected " + expected + ", got " + type_name(e) + " as element " +
                  std::to_string(i + 1));
    }
    v[i] =
        e.is_integer() ? static_cast<double>(e.as_integer()->get()) : e.as_floating_point()->get();
    if (!std::isfinite(v[i])) {
      fail_at(e, key, "expected finite numbers " + what + ", got " + message_number(v[i]));
    }
  }
  return {v[0], v[1]};
}

}  // namespace gaitlab
