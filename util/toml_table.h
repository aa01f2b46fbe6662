// Reading TOML files (toml++) with one message style for every reader (robot files, evolution
// configs, controller files):
//   FILE:LINE:COLUMN: CONTEXT: KEY: what was wrong; expected what
// The position is the offending value's, an unknown key's own, or the enclosing table's when a
// key is missing. A TomlTable is one table being read with the context its messages start with
// ("body 'foot_l'", "algorithm"); its checks throw TomlError, which each reader re-throws as its
// own error class (LoadError, ConfigError, ControllerError).
#pragma once

#include <toml++/toml.h>

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "util/error.h"
#include "util/value.h"

namespace gaitlab {

class TomlError : public Error {
 public:
  using Error::Error;
};

// Parses a whole file's text; a syntax error throws "SOURCE:LINE:COL: TOML syntax error: ...".
toml::table parse_toml(std::string_view text, std::string_view source);
// Reads a file's text (util/read_file.h: a regular file of at most kTextFileLimit bytes); throws
// TomlError "PATH:1:1: file: cannot open (...); expected EXPECTED" and the like.
std::string read_text_file(const std::string& path, std::string_view expected);

// Throws TomlError "SOURCE:LINE:COL: message" (newlines in it become spaces: one line).
[[noreturn]] void throw_at(std::string_view source, const toml::source_region& region,
                           const std::string& message);

// "SOURCE:LINE:COL" of a node (the file's start for the root table, which has no region).
std::string position(std::string_view source, const toml::source_region& region);

// What a node is, for messages: "a table", "an integer", ...
std::string type_name(const toml::node& n);
// A node as a Value (tables become empty arrays: callers read tables as tables).
Value to_value(const toml::node& node);
// A number for messages: format_double's shortest round-trip text ("0.1",
// "1.7976931348623157e+308").
std::string message_number(double v);
// 'text', in quotes for messages, escaped and cut by quote_for_message (util/format.h).
std::string in_quotes(std::string_view s);
// The candidate within two edits of `word`, or empty: for "did you mean".
std::string closest(std::string_view word, std::span<const std::string> candidates);

// The settings of one table, each key with its value and position, `prefix` before each key;
// sub-tables (e.g. [world.ode]) are skipped: the caller reads them (settings_of them with the
// prefix "ode.").
std::vector<Setting> settings_of(const toml::table& table, std::string_view source,
                                 std::string_view prefix = "");

class TomlTable {
 public:
  TomlTable(const toml::table& table, std::string_view source, std::string context)
      : table_(table), source_(source), context_(std::move(context)) {}

  const toml::table& table() const { return table_; }
  std::string_view source() const { return source_; }
  const std::string& context() const { return context_; }
  void set_context(std::string context) { context_ = std::move(context); }
  // Messages say `KIND 'NAME'` as soon as the table has a usable name (a plain string under
  // "name"), so that even an unknown key is reported against the named thing.
  void use_name_in_context(std::string_view kind);

  // Every key must be one of `allowed`; a typo names the key and the closest match.
  void check_keys(std::span<const std::string> allowed) const;
  void check_keys(std::initializer_list<std::string> allowed) const {
    check_keys(std::span<const std::string>(allowed.begin(), allowed.size()));
  }

  const toml::node* get(std::string_view key) const { return table_.get(key); }
  const toml::node& required(std::string_view key, const std::string& expected) const;
  // A sub-table under `key`, or nullptr when absent; anything else there is an error.
  const toml::table* table(std::string_view key) const;
  // The tables of `key` ([[key]] or an array of inline tables), in order.
  std::vector<const toml::table*> array_of_tables(std::string_view key, bool required) const;

  // `CONTEXT: KEY: ` (or `KEY: ` without a context).
  std::string key_prefix(std::string_view key) const;
  [[noreturn]] void fail_at(const toml::node& node, std::string_view key,
                            const std::string& message) const;
  // A problem of the table as a whole (a missing key, a conflict): the table's position.
  [[noreturn]] void fail_here(const std::string& message) const;
  [[noreturn]] void fail_missing(std::string_view key, const std::string& expected) const;

  std::string string(const toml::node& n, std::string_view key) const;
  // A plain name: letters, digits, '_', '-', '.'.
  std::string name(const toml::node& n, std::string_view key) const;
  bool boolean(const toml::node& n, std::string_view key) const;
  // Any TOML number (integer or float), possibly inf; never nan.
  double number(const toml::node& n, std::string_view key, const std::string& expected) const;
  double finite(const toml::node& n, std::string_view key, const std::string& expected) const;
  double positive(const toml::node& n, std::string_view key, const std::string& unit) const;
  double non_negative(const toml::node& n, std::string_view key, const std::string& unit) const;
  std::int64_t integer(const toml::node& n, std::string_view key, std::int64_t lo,
                       std::int64_t hi) const;
  // `[x, y]`: exactly two finite numbers.
  std::pair<double, double> pair(const toml::node& n, std::string_view key,
                                 const std::string& what) const;

 private:
  const toml::table& table_;
  std::string_view source_;
  std::string context_;
};

// Names end up in CSV headers, JSON and messages: they are kept plain.
bool is_plain_name(std::string_view s);

}  // namespace gaitlab
