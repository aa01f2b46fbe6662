// What every fuzz target shares. Each target is one file defining libFuzzer's entry point,
//   extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
// built with clang and -fsanitize=fuzzer by scripts/fuzz (cmake -DGAITLAB_FUZZ=ON), and in the
// normal GCC build with fuzz_replay.cc's main, which ctest runs over the seed corpus and a fixed
// number of deterministic mutations of it. A target returns normally for an input that is
// refused with the reader's own error class; anything else (another exception, a crash, an
// engine's assertion, a message that is not one safe line) ends the process: a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <string_view>

namespace gaitlab::fuzz {

// The longest error message a target accepts: a file's text is cut to 60 characters wherever
// it is echoed, so a message is a few such pieces and the file's name.
inline constexpr std::size_t kMaxMessageLength = 1000;

[[noreturn]] inline void finding(std::string_view what, std::string_view message) {
  std::fprintf(stderr, "fuzz finding: %.*s: %.*s\n", static_cast<int>(what.size()), what.data(),
               static_cast<int>(message.size()), message.data());
  std::abort();
}

// An error message must be one line of printable ASCII, of a readable length.
inline void check_message(const std::exception& e) {
  const std::string_view message = e.what();
  if (message.empty()) finding("empty message", message);
  if (message.size() > kMaxMessageLength) finding("message too long", message.substr(0, 300));
  for (const char c : message) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte >= 0x7f) finding("unescaped byte in the message", message);
  }
}

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace gaitlab::fuzz
