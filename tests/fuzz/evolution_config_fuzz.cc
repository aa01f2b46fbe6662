// The evolution config reader: refused with one ConfigError line, or read.
#include "evolution/config.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitlab;
  try {
    parse_config(fuzz::as_text(data, size), "fuzz-config.toml");
  } catch (const ConfigError& e) {
    fuzz::check_message(e);
  }
  return 0;
}
