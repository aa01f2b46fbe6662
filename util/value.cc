#include "util/value.h"

#include <toml++/toml.h>

#include "util/format.h"
#include "util/toml_table.h"

namespace gaitlab {

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
// C++20 deduces this for an aggregate; clang 14 (the fuzz build, scripts/fuzz) does not yet.
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

std::string quoted(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      static constexpr char kHex[] = "0123456789abcdef";
      out += "\\u00";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  return out + "\"";
}

}  // namespace

std::string_view kind_name(const Value& value) {
  return std::visit(
      Overloaded{[](bool) { return "a boolean"; }, [](std::int64_t) { return "an integer"; },
                 [](double) { return "a float"; }, [](const std::string&) { return "a string"; },
                 [](const ValueList&) { return "an array"; }},
      value.v);
}

std::string to_toml_text(const Value& value) {
  return std::visit(Overloaded{[](bool b) { return std::string(b ? "true" : "false"); },
                               [](std::int64_t i) { return std::to_string(i); },
                               [](double d) { return format_toml_double(d); },
                               [](const std::string& s) { return quoted(s); },
                               [](const ValueList& list) {
                                 std::string out = "[";
                                 for (std::size_t i = 0; i < list.size(); ++i) {
                                   if (i > 0) out += ", ";
                                   out += to_toml_text(list[i]);
                                 }
                                 return out + "]";
                               }},
                    value.v);
}

Value parse_value_text(std::string_view text) {
  try {
    const toml::table t = toml::parse("v = " + std::string(text));
    if (const toml::node* n = t.get("v"); n != nullptr && !n->is_table()) return to_value(*n);
  } catch (const toml::parse_error&) {
  }
  return {std::string(text)};
}

}  // namespace gaitlab
