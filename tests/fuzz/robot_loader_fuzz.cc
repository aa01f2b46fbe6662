// The robot loader and the world it asks for: a robot file is refused with one LoadError line
// or loads into a description every engine can take (validate_for_engines agrees).
#include "physics/engine_limits.h"
#include "physics/error.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitlab;
  try {
    const RobotDescription robot = parse_robot(fuzz::as_text(data, size), "fuzz.toml");
    const WorldSettings world = world_for(robot);
    try {
      validate_for_engines(robot, world);
    } catch (const SimulationError& e) {
      fuzz::finding("the loader accepted what the engines' check refuses", e.what());
    }
  } catch (const LoadError& e) {
    fuzz::check_message(e);
  }
  return 0;
}
