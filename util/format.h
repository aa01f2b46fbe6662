// Numbers as text, one way everywhere: the shortest decimal that reads back to the same double
// (std::to_chars), so files and messages round-trip bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace gaitlab {

// "0.1", "1", "1e-05", "inf", "-inf", "nan".
std::string format_double(double value);
// The same as a TOML float: always with a '.', an exponent, or inf/nan ("1.0", not "1").
std::string format_toml_double(double value);
// A JSON number: format_double, or null where JSON has no number (inf, nan).
std::string format_json_double(double value);
// "0x00000000deadbeef": 16 hex digits.
std::string format_hex64(std::uint64_t value);
// A time for a progress line in whole seconds ("42s", "3m7s", "1h0m5s"); "?" when not
// finite or negative.
std::string format_duration(double seconds);

// Text from a file or the command line (a name, a key, a string value) as a message may echo
// it: every byte that is not printable ASCII is escaped (\x1b, \n, \t, \r; an ESC
// sequence in a robot file must not recolour the user's terminal), and what is shown is cut at
// `limit` characters (escapes counted as shown) with "..." and the text's full length said, so
// that one line stays one readable line whatever the file holds:
//   quote_for_message("knee_l") == "'knee_l'"
//   quote_for_message("\x1b[31mred") == "'\\x1b[31mred'"
//   a 5000-character key: its first 60 characters, then "...' (5000 characters)"
// `quote` is put around the text ('\0': none, for a key at the start of a message); a path
// read from a file gets the longer kMessagePathLimit, so that its file name stays readable.
inline constexpr std::size_t kMessageTextLimit = 60;
inline constexpr std::size_t kMessagePathLimit = 240;
std::string quote_for_message(std::string_view text, char quote = '\'',
                              std::size_t limit = kMessageTextLimit);

}  // namespace gaitlab
