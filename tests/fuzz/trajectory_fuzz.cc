// The trajectory reader (apps/TRAJECTORY.md): refused with one TrajectoryError line, or read.
// The seed corpus names tests/data/box.toml relative to the source folder, where the targets
// run.
#include <sstream>

#include "apps/viz/trajectory.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitlab;
  std::istringstream in{std::string(fuzz::as_text(data, size))};
  try {
    read_trajectory(in, "fuzz.trajectory");
  } catch (const TrajectoryError& e) {
    fuzz::check_message(e);
  }
  return 0;
}
