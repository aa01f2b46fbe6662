#include "util/schema.h"

#include <cmath>
#include <optional>

#include "util/format.h"
#include "util/toml_table.h"

namespace gaitlab {

namespace {

std::string number_text(double v) {
  return message_number(v);
}

std::string range_text(const Range& r) {
  const bool has_lo = std::isfinite(r.lo), has_hi = std::isfinite(r.hi);
  std::string out;
  if (has_lo && has_hi && !r.lo_open && !r.hi_open) {
    out = " from " + number_text(r.lo) + " to " + number_text(r.hi);
  } else {
    if (has_lo) out += std::string(r.lo_open ? " > " : " >= ") + number_text(r.lo);
    if (has_lo && has_hi) out += " and";
    if (has_hi) out += std::string(r.hi_open ? " < " : " <= ") + number_text(r.hi);
  }
  if (r.infinite) out += " (inf allowed)";
  return out;
}

std::string integer_range_text(const FieldSpec& s) {
  constexpr auto kMin = std::numeric_limits<std::int64_t>::min();
  constexpr auto kMax = std::numeric_limits<std::int64_t>::max();
  if (s.min_integer != kMin && s.max_integer != kMax) {
    return " from " + std::to_string(s.min_integer) + " to " + std::to_string(s.max_integer);
  }
  if (s.min_integer != kMin) return " >= " + std::to_string(s.min_integer);
  if (s.max_integer != kMax) return " <= " + std::to_string(s.max_integer);
  return "";
}

std::string size_text(const FieldSpec& s) {
  if (s.min_size == s.max_size) return std::to_string(s.min_size) + " ";
  if (s.max_size == std::numeric_limits<std::size_t>::max()) {
    return s.min_size > 0 ? std::to_string(s.min_size) + " or more " : "";
  }
  return std::to_string(s.min_size) + " to " + std::to_string(s.max_size) + " ";
}

bool in_range(double v, const Range& r) {
  if (std::isnan(v)) return false;
  // inf, when allowed, stands beyond any finite upper end (friction "inf" beside a finite limit).
  if (std::isinf(v))
    return r.infinite && (v > 0 || r.lo == -std::numeric_limits<double>::infinity());
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo)) return false;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi)) return false;
  return true;
}

// A number given for a real: an integer becomes a float. False if not a number.
bool as_real(const Value& v, double& out) {
  if (const auto* d = std::get_if<double>(&v.v)) {
    out = *d;
    return true;
  }
  if (const auto* i = std::get_if<std::int64_t>(&v.v)) {
    out = static_cast<double>(*i);
    return true;
  }
  return false;
}

std::string got(const Value& v) {
  if (const auto* d = std::get_if<double>(&v.v)) return format_toml_double(*d);
  if (const auto* i = std::get_if<std::int64_t>(&v.v)) return std::to_string(*i);
  if (const auto* s = std::get_if<std::string>(&v.v)) return quote_for_message(*s, '"');
  return std::string(kind_name(v));
}

void hash_value(Fnv1a& h, const Value& v) {
  h.u64(v.v.index());
  if (const auto* b = std::get_if<bool>(&v.v)) h.u64(*b ? 1 : 0);
  if (const auto* i = std::get_if<std::int64_t>(&v.v)) h.i64(*i);
  if (const auto* d = std::get_if<double>(&v.v)) h.real(*d);
  if (const auto* s = std::get_if<std::string>(&v.v)) h.str(*s);
  if (const auto* l = std::get_if<ValueList>(&v.v)) {
    h.u64(l->size());
    for (const Value& e : *l) hash_value(h, e);
  }
}

}  // namespace

std::string expected_text(const FieldSpec& s) {
  switch (s.kind) {
    case FieldKind::kReal:
      return "a number" + range_text(s.range);
    case FieldKind::kInteger:
      return "an integer" + integer_range_text(s);
    case FieldKind::kFlag:
      return "true or false";
    case FieldKind::kChoice: {
      std::string out = "one of ";
      for (std::size_t i = 0; i < s.choices.size(); ++i) {
        out += (i == 0                      ? "\""
                : i + 1 == s.choices.size() ? " or \""
                                            : ", \"") +
               s.choices[i] + "\"";
      }
      return out;
    }
    case FieldKind::kRealArray:
      return "an array of " + size_text(s) + "numbers" + range_text(s.range);
    case FieldKind::kChoiceArray: {
      std::string out = "an array of " + size_text(s) + "different names from ";
      for (std::size_t i = 0; i < s.choices.size(); ++i) {
        out += (i == 0 ? "\"" : ", \"") + s.choices[i] + "\"";
      }
      return out;
    }
    case FieldKind::kIntegerArray:
      return "an array of " + size_text(s) + "integers" + integer_range_text(s);
    case FieldKind::kRealPairs:
      return "an array of " + size_text(s) + "[a, b] pairs of numbers" + range_text(s.range);
    case FieldKind::kIndexedReals:
      return "an array of " + size_text(s) + "[integer" + integer_range_text(s) + ", number" +
             range_text(s.range) + "] pairs";
    case FieldKind::kText:
      return "a string";
  }
  return "";
}

const FieldSpec* SchemaBase::find(std::string_view key) const {
  for (const FieldSpec& s : specs_) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

std::vector<std::string> SchemaBase::keys() const {
  std::vector<std::string> out;
  for (const FieldSpec& s : specs_) out.push_back(s.key);
  return out;
}

void SchemaBase::add_spec(FieldSpec spec) {
  specs_.push_back(std::move(spec));
}

void SchemaBase::fail(std::string_view where, std::string_view context, std::string_view key,
                      const std::string& message) const {
  std::string line;
  if (!where.empty()) line += std::string(where) + ": ";
  if (!context.empty()) line += std::string(context) + ": ";
  // The key may be a file's unknown one: echoed safely.
  line += quote_for_message(key, '\0') + ": " + message;
  throw SettingError(line);
}

namespace {

// Each check returns the value as the field keeps it (an integer given for a real is a float),
// or nullopt when it does not fit the field.
std::optional<Value> real_value(const FieldSpec& spec, const Value& v) {
  double d = 0.0;
  if (!as_real(v, d) || !in_range(d, spec.range)) return std::nullopt;
  return Value{d};
}

std::optional<Value> integer_value(const FieldSpec& spec, const Value& v) {
  const auto* i = std::get_if<std::int64_t>(&v.v);
  if (i == nullptr || *i < spec.min_integer || *i > spec.max_integer) return std::nullopt;
  return v;
}

std::optional<Value> choice_value(const FieldSpec& spec, const Value& v) {
  const auto* s = std::get_if<std::string>(&v.v);
  for (const std::string& c : spec.choices) {
    if (s != nullptr && c == *s) return v;
  }
  return std::nullopt;
}

// A pair [a, b] (kRealPairs) or [integer, b] (kIndexedReals).
std::optional<Value> pair_value(const FieldSpec& spec, const Value& v) {
  const auto* pair = std::get_if<ValueList>(&v.v);
  if (pair == nullptr || pair->size() != 2) return std::nullopt;
  const std::optional<Value> a = spec.kind == FieldKind::kIndexedReals
                                     ? integer_value(spec, (*pair)[0])
                                     : real_value(spec, (*pair)[0]);
  const std::optional<Value> b = real_value(spec, (*pair)[1]);
  if (!a || !b) return std::nullopt;
  return Value{ValueList{*a, *b}};
}

// One element of an array field; `before` are the elements already checked.
std::optional<Value> element_value(const FieldSpec& spec, const Value& e, const ValueList& before) {
  switch (spec.kind) {
    case FieldKind::kRealArray:
      return real_value(spec, e);
    case FieldKind::kIntegerArray:
      return integer_value(spec, e);
    case FieldKind::kChoiceArray:
      for (const Value& b : before) {
        if (b == e) return std::nullopt;  // none twice
      }
      return choice_value(spec, e);
    default:
      return pair_value(spec, e);
  }
}

}  // namespace

Value SchemaBase::check(const Setting& setting, std::string_view context) const {
  const FieldSpec* spec = find(setting.key);
  if (spec == nullptr) {
    const std::string guess = closest(setting.key, keys());
    std::string why = "unknown key";
    if (!guess.empty()) {
      why += " (did you mean " + in_quotes(guess) + "?)";
    } else {
      why += "; expected one of ";
      for (std::size_t i = 0; i < specs_.size(); ++i) why += (i ? ", " : "") + specs_[i].key;
    }
    fail(setting.where, context, setting.key, why);
  }
  const Value& v = setting.value;
  const auto bad = [&](const std::string& got_text) {
    fail(setting.where, context, setting.key,
         "expected " + expected_text(*spec) + ", got " + got_text);
  };
  std::optional<Value> checked;
  switch (spec->kind) {
    case FieldKind::kReal:
      checked = real_value(*spec, v);
      break;
    case FieldKind::kInteger:
      checked = integer_value(*spec, v);
      break;
    case FieldKind::kFlag:
      if (std::holds_alternative<bool>(v.v)) checked = v;
      break;
    case FieldKind::kText:
      if (std::holds_alternative<std::string>(v.v)) checked = v;
      break;
    case FieldKind::kChoice:
      checked = choice_value(*spec, v);
      break;
    default: {
      const auto* list = std::get_if<ValueList>(&v.v);
      if (list == nullptr || list->size() < spec->min_size || list->size() > spec->max_size) {
        bad(list == nullptr ? got(v) : std::to_string(list->size()) + " elements");
      }
      ValueList out;
      for (std::size_t i = 0; i < list->size(); ++i) {
        std::optional<Value> e = element_value(*spec, (*list)[i], out);
        if (!e) bad(got((*list)[i]) + " as element " + std::to_string(i + 1));
        out.push_back(std::move(*e));
      }
      return Value{std::move(out)};
    }
  }
  if (!checked) bad(got(v));
  return *checked;
}

std::string SchemaBase::describe(std::string_view key_prefix) const {
  std::string out;
  const std::vector<Value> d = defaults();
  for (std::size_t i = 0; i < d.size(); ++i) {
    out += std::string(key_prefix) + specs_[i].key + " = " + to_toml_text(d[i]) + "  # " +
           specs_[i].doc + " (" + expected_text(specs_[i]) + ")\n";
  }
  return out;
}

std::string SchemaBase::write_values(std::span<const Value> values,
                                     const std::vector<bool>& used) const {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (used[i]) out += specs_[i].key + " = " + to_toml_text(values[i]) + "\n";
  }
  return out;
}

void SchemaBase::hash_values(Fnv1a& hash, std::span<const Value> values,
                             std::span<const Value> defaults, const std::vector<bool>& used) const {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!used[i] || values[i] == defaults[i]) continue;
    hash.str(specs_[i].key);
    hash_value(hash, values[i]);
  }
}

}  // namespace gaitlab
