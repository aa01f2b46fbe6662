// The checkpoint reader: refused with one CheckpointError line, or decoded.
#include "evolution/checkpoint.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitlab;
  try {
    decode_checkpoint(fuzz::as_text(data, size), "fuzz.checkpoint");
  } catch (const CheckpointError& e) {
    fuzz::check_message(e);
  }
  return 0;
}
