// The controller file reader: refused with one ControllerError line, or read.
#include "control/controller_file.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitlab;
  try {
    parse_controller_file(fuzz::as_text(data, size), "fuzz.controller.toml");
  } catch (const ControllerError& e) {
    fuzz::check_message(e);
  }
  return 0;
}
