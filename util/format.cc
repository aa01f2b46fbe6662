#include "util/format.h"

#include <charconv>
#include <cmath>

namespace gaitlab {

std::string format_double(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto result = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, result.ptr);
}

std::string format_toml_double(double value) {
  std::string text = format_double(value);
  if (text.find_first_of(".ena") == std::string::npos) text += ".0";
  return text;
}

std::string format_json_double(double value) {
  return std::isfinite(value) ? format_double(value) : "null";
}

std::string quote_for_message(std::string_view text, char quote, std::size_t limit) {
  static constexpr char kHex[] = "0123456789abcdef";
  const std::string_view shown = text.substr(0, limit);
  std::string out;
  out.reserve(shown.size() + 16);
  if (quote != '\0') out.push_back(quote);
  for (const char c : shown) {
    const auto byte = static_cast<unsigned char>(c);
    switch (c) {
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (byte < 0x20 || byte >= 0x7f) {
          out += "\\x";
          out.push_back(kHex[byte >> 4]);
          out.push_back(kHex[byte & 0xf]);
        } else {
          out.push_back(c);
        }
    }
  }
  if (shown.size() < text.size()) out += "...";
  if (quote != '\0') out.push_back(quote);
  if (shown.size() < text.size()) out += " (" + std::to_string(text.size()) + " characters)";
  return out;
}

std::string format_hex64(std::uint64_t value) {
  char buf[17];
  const auto result = std::to_chars(buf, buf + sizeof buf, value, 16);
  const std::string digits(buf, result.ptr);
  return "0x" + std::string(16 - digits.size(), '0') + digits;
}

}  // namespace gaitlab
