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
  std::string shown;     // escaped, at most `limit` characters
  std::size_t used = 0;  // of `text`
  for (; used < text.size(); ++used) {
    const char c = text[used];
    const auto byte = static_cast<unsigned char>(c);
    char escaped[4] = {'\\', c, 0, 0};
    std::size_t length = 2;
    if (c == '\n') {
      escaped[1] = 'n';
    } else if (c == '\t') {
      escaped[1] = 't';
    } else if (c == '\r') {
      escaped[1] = 'r';
    } else if (byte < 0x20 || byte >= 0x7f) {
      escaped[1] = 'x';
      escaped[2] = kHex[byte >> 4];
      escaped[3] = kHex[byte & 0xf];
      length = 4;
    } else {
      escaped[0] = c;
      length = 1;
    }
    if (shown.size() + length > limit) break;
    shown.append(escaped, length);
  }
  const bool cut = used < text.size();
  std::string out;
  out.reserve(shown.size() + 32);
  if (quote != '\0') out.push_back(quote);
  out += shown;
  if (cut) out += "...";
  if (quote != '\0') out.push_back(quote);
  if (cut) out += " (" + std::to_string(text.size()) + " characters)";
  return out;
}

std::string format_hex64(std::uint64_t value) {
  char buf[17];
  const auto result = std::to_chars(buf, buf + sizeof buf, value, 16);
  const std::string digits(buf, result.ptr);
  return "0x" + std::string(16 - digits.size(), '0') + digits;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  std::string out;
  if (s >= 3600) out += std::to_string(s / 3600) + "h";
  if (s >= 60) out += std::to_string((s / 60) % 60) + "m";
  return out + std::to_string(s % 60) + "s";
}

}  // namespace gaitlab
