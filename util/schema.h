// One definition of a struct's settable fields: for each, its key, kind, limits and a line of
// documentation, beside the struct's own defaults (a default-constructed T), in the manner of
// Box2D v3's b2WorldDef or MuJoCo's mjOption. From it come, once for every such struct: reading
// the fields from a TOML table or from Settings (util/value.h: a robot file's [world], an
// evolution config's tables, --engine-option on the command line), the checks and their
// messages, writing every value back as TOML, a hash of the values (of those that differ from
// the defaults, so that a field added later, at its default, changes no earlier hash), and the
// documentation of every key with its default.
//
// Every error is a SettingError "WHERE: CONTEXT: KEY: what was wrong; expected what", WHERE
// being the setting's position ("config.toml:12:3") or its origin ("--engine-option").
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "util/error.h"
#include "util/hash.h"
#include "util/value.h"

namespace gaitlab {

class SettingError : public Error {
 public:
  using Error::Error;
};

enum class FieldKind {
  kReal,          // a number (an integer is taken as a float)
  kInteger,       // an integer
  kFlag,          // true or false
  kChoice,        // one of a few names
  kRealArray,     // an array of numbers
  kIntegerArray,  // an array of integers
  kRealPairs,     // an array of [a, b] pairs of numbers
  kIndexedReals,  // an array of [integer, number] pairs
  kChoiceArray,   // an array of names, each one of a few, none twice
  kText,          // a string (a path, a name)
};

// The values a number may take: [lo, hi], either end open, and whether +-inf may be given.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;
  bool hi_open = false;
  bool infinite = false;  // +inf allowed beyond hi (e.g. "infinite" friction); -inf if lo is

  static Range any() { return {}; }
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range at_least(double lo) { return {lo}; }
  static Range between(double lo, double hi) { return {lo, hi}; }
  Range with_infinity() const {
    Range r = *this;
    r.infinite = true;
    return r;
  }
};

struct FieldSpec {
  std::string key;
  FieldKind kind = FieldKind::kReal;
  std::string doc;  // one line: what it is, with its unit
  Range range;      // kReal, kRealArray, kRealPairs (each element)
  std::int64_t min_integer = std::numeric_limits<std::int64_t>::min();  // kInteger(Array)
  std::int64_t max_integer = std::numeric_limits<std::int64_t>::max();
  std::vector<std::string> choices;  // kChoice, kChoiceArray
  std::size_t min_size = 0;          // arrays
  std::size_t max_size = std::numeric_limits<std::size_t>::max();
};

inline FieldSpec spec(std::string key, FieldKind kind, std::string doc) {
  FieldSpec s;
  s.key = std::move(key);
  s.kind = kind;
  s.doc = std::move(doc);
  return s;
}

// The kind and limits in words: "a number > 0", "an integer from 1 to 10000", ...
std::string expected_text(const FieldSpec& spec);

// The non-template part of a schema: its fields' specs and the checks of single values.
class SchemaBase {
 public:
  explicit SchemaBase(std::string name) : name_(std::move(name)) {}
  virtual ~SchemaBase() = default;

  // The table's name: "world", "ode", "algorithm".
  const std::string& name() const { return name_; }
  std::span<const FieldSpec> fields() const { return specs_; }
  // The field with this key, or nullptr.
  const FieldSpec* find(std::string_view key) const;
  std::vector<std::string> keys() const;

  // The setting's value checked against its field and normalised (an integer given for a
  // real becomes a float); throws SettingError "WHERE: CONTEXT: KEY: ..." for an unknown key
  // (with the closest key) or a value of the wrong kind or out of range.
  Value check(const Setting& setting, std::string_view context) const;

  // Every field's default value, in the order of fields().
  virtual std::vector<Value> defaults() const = 0;
  // "PREFIXkey = default  # doc (expected ...)", a line per field: the documentation.
  std::string describe(std::string_view key_prefix = "") const;

 protected:
  void add_spec(FieldSpec spec);
  // Writes "key = value" lines from the fields' current values, of the fields marked in `used`.
  std::string write_values(std::span<const Value> values, const std::vector<bool>& used) const;
  // FNV-1a over the (key, value) of every used field whose value differs from its default.
  void hash_values(Fnv1a& hash, std::span<const Value> values, std::span<const Value> defaults,
                   const std::vector<bool>& used) const;
  [[noreturn]] void fail(std::string_view where, std::string_view context, std::string_view key,
                         const std::string& message) const;

 private:
  std::string name_;
  std::vector<FieldSpec> specs_;
};

template <class T>
class Schema : public SchemaBase {
 public:
  using Get = std::function<Value(const T&)>;
  using Set = std::function<void(T&, const Value&)>;
  // A check of the whole struct after settings were applied: "" when fine, else the message;
  // it is reported at the first of `keys` that was set (or at the table).
  using Rule = std::function<std::string(const T&)>;

  explicit Schema(std::string name) : SchemaBase(std::move(name)) {}

  Schema& field(FieldSpec spec, Get get, Set set) {
    add_spec(std::move(spec));
    gets_.push_back(std::move(get));
    sets_.push_back(std::move(set));
    return *this;
  }
  // Fields by an accessor: `at(t)` returns a reference to the field in t (so a field of a
  // nested struct, [](Cfg& c) -> int& { return c.simple.pool; }, is as easy as a member).
  template <class At>
  Schema& real(std::string key, At at, Range range, std::string doc) {
    using M = std::remove_reference_t<std::invoke_result_t<At, T&>>;
    FieldSpec s = spec(std::move(key), FieldKind::kReal, std::move(doc));
    s.range = range;
    return field(
        std::move(s), [at](const T& t) { return Value{static_cast<double>(at(mut(t)))}; },
        [at](T& t, const Value& v) { at(t) = static_cast<M>(std::get<double>(v.v)); });
  }
  template <class At>
  Schema& integer(std::string key, At at, std::int64_t lo, std::int64_t hi, std::string doc) {
    using M = std::remove_reference_t<std::invoke_result_t<At, T&>>;
    FieldSpec s = spec(std::move(key), FieldKind::kInteger, std::move(doc));
    s.min_integer = lo;
    s.max_integer = hi;
    return field(
        std::move(s), [at](const T& t) { return Value{static_cast<std::int64_t>(at(mut(t)))}; },
        [at](T& t, const Value& v) { at(t) = static_cast<M>(std::get<std::int64_t>(v.v)); });
  }
  template <class At>
  Schema& text(std::string key, At at, std::string doc) {
    return field(
        spec(std::move(key), FieldKind::kText, std::move(doc)),
        [at](const T& t) { return Value{std::string(at(mut(t)))}; },
        [at](T& t, const Value& v) { at(t) = std::get<std::string>(v.v); });
  }
  template <class At>
  Schema& flag(std::string key, At at, std::string doc) {
    return field(
        spec(std::move(key), FieldKind::kFlag, std::move(doc)),
        [at](const T& t) { return Value{static_cast<bool>(at(mut(t)))}; },
        [at](T& t, const Value& v) { at(t) = std::get<bool>(v.v); });
  }
  // A table by generation: [generation, number] pairs, generations (integers >= 0) rising,
  // each number within `range`; `at(t)` is a std::vector<std::pair<int, double>>&.
  template <class At>
  Schema& generation_table(std::string key, At at, Range range, std::string doc) {
    FieldSpec s = spec(key, FieldKind::kIndexedReals, std::move(doc));
    s.min_integer = 0;
    s.max_integer = std::numeric_limits<int>::max();
    s.range = range;
    field(
        std::move(s),
        [at](const T& t) {
          ValueList l;
          for (const auto& [g, x] : at(mut(t))) {
            l.push_back({ValueList{{static_cast<std::int64_t>(g)}, {x}}});
          }
          return Value{l};
        },
        [at](T& t, const Value& v) {
          auto& table = at(t);
          table.clear();
          for (const Value& p : std::get<ValueList>(v.v)) {
            const auto& pair = std::get<ValueList>(p.v);
            table.emplace_back(static_cast<int>(std::get<std::int64_t>(pair[0].v)),
                               std::get<double>(pair[1].v));
          }
        });
    return rule({key}, [at](const T& t) {
      const auto& table = at(mut(t));
      for (std::size_t i = 1; i < table.size(); ++i) {
        if (table[i].first <= table[i - 1].first) return std::string("generations must rise");
      }
      return std::string();
    });
  }
  // An enum named by strings: names[i].first stands for names[i].second.
  template <class At, class E>
  Schema& choice(std::string key, At at, std::vector<std::pair<std::string, E>> names,
                 std::string doc) {
    FieldSpec s = spec(std::move(key), FieldKind::kChoice, std::move(doc));
    for (const auto& [name, value] : names) s.choices.push_back(name);
    return field(
        std::move(s),
        [at, names](const T& t) {
          for (const auto& [name, value] : names) {
            if (value == at(mut(t))) return Value{name};
          }
          return Value{std::string("?")};
        },
        [at, names](T& t, const Value& v) {
          for (const auto& [name, value] : names) {
            if (name == std::get<std::string>(v.v)) at(t) = value;
          }
        });
  }
  // The same with a member pointer.
  template <class M>
  Schema& real(std::string key, M T::*m, Range range, std::string doc) {
    return real(std::move(key), member(m), range, std::move(doc));
  }
  template <class M>
  Schema& integer(std::string key, M T::*m, std::int64_t lo, std::int64_t hi, std::string doc) {
    return integer(std::move(key), member(m), lo, hi, std::move(doc));
  }
  Schema& flag(std::string key, bool T::*m, std::string doc) {
    return flag(std::move(key), member(m), std::move(doc));
  }
  Schema& text(std::string key, std::string T::*m, std::string doc) {
    return text(std::move(key), member(m), std::move(doc));
  }
  template <class E>
  Schema& choice(std::string key, E T::*m, std::vector<std::pair<std::string, E>> names,
                 std::string doc) {
    return choice(std::move(key), member(m), std::move(names), std::move(doc));
  }
  Schema& rule(std::vector<std::string> keys, Rule check) {
    rules_.push_back({std::move(keys), std::move(check)});
    return *this;
  }
  // The fields `keys` apply only when `applies(t)` returns "" (an algorithm's own parameters,
  // with that algorithm only); otherwise it says why not, and a setting of any of them is the
  // error "KEY: why", whatever its value. Fields that do not apply keep their defaults and are
  // left out of to_toml, settings and hash, so a config says only what it uses.
  Schema& only_if(std::vector<std::string> keys, Rule applies) {
    for (const std::string& k : keys) {
      if (find(k) == nullptr) throw std::logic_error("only_if: no field '" + k + "'");
    }
    conditions_.push_back({std::move(keys), std::move(applies)});
    return *this;
  }

  // Applies `settings` (every key one of this schema's) to `target` in order, then the rules.
  void apply(T& target, std::span<const Setting> settings, std::string_view context) const {
    for (const Setting& s : settings) {
      const Value v = check(s, context);
      sets_[index_of(s.key)](target, v);
    }
    // After every setting, so that the order of the keys in a file does not matter.
    for (const Setting& s : settings) {
      if (const std::string why = why_not_applied(target, s.key); !why.empty()) {
        fail(s.where, context, s.key, why);
      }
    }
    for (const auto& [keys, check_rule] : rules_) {
      const std::string why = check_rule(target);
      if (why.empty()) continue;
      const Setting* at = nullptr;
      for (const std::string& k : keys) {
        for (const Setting& s : settings) {
          if (s.key == k && at == nullptr) at = &s;
        }
      }
      fail(at != nullptr ? at->where : std::string_view(), context,
           at != nullptr ? at->key : keys.front(), why);
    }
  }
  // The value of every field of `t`, as Settings from `where`.
  std::vector<Setting> settings(const T& t, std::string_view where = "") const {
    std::vector<Setting> out;
    const std::vector<Value> v = values(t);
    const std::vector<bool> used = applying(t);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (used[i]) out.push_back({fields()[i].key, v[i], std::string(where)});
    }
    return out;
  }
  // "key = value" lines, one per field that applies, in the order of definition.
  std::string to_toml(const T& t) const { return write_values(values(t), applying(t)); }
  // Feeds the fields that apply and differ from a default-constructed T into `hash`.
  void hash(Fnv1a& hash, const T& t) const {
    hash_values(hash, values(t), values(T{}), applying(t));
  }
  std::vector<Value> defaults() const override { return values(T{}); }

 private:
  // Getters read through the same accessors as setters; they never write.
  static T& mut(const T& t) { return const_cast<T&>(t); }
  template <class M>
  static auto member(M T::*m) {
    return [m](T& t) -> M& { return t.*m; };
  }
  std::vector<Value> values(const T& t) const {
    std::vector<Value> out;
    out.reserve(gets_.size());
    for (const Get& g : gets_) out.push_back(g(t));
    return out;
  }
  // "" when the field `key` applies to `t`, else why not (the first condition that fails).
  std::string why_not_applied(const T& t, std::string_view key) const {
    for (const auto& [keys, applies] : conditions_) {
      for (const std::string& k : keys) {
        if (k != key) continue;
        if (std::string why = applies(t); !why.empty()) return why;
      }
    }
    return "";
  }
  std::vector<bool> applying(const T& t) const {
    std::vector<bool> out;
    for (const FieldSpec& f : fields()) out.push_back(why_not_applied(t, f.key).empty());
    return out;
  }
  std::size_t index_of(std::string_view key) const {
    const auto f = fields();
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f[i].key == key) return i;
    }
    return 0;  // check() rejected unknown keys already
  }

  std::vector<Get> gets_;
  std::vector<Set> sets_;
  std::vector<std::pair<std::vector<std::string>, Rule>> rules_;
  std::vector<std::pair<std::vector<std::string>, Rule>> conditions_;
};

}  // namespace gaitlab
