// A robot file through the loader and one control step on every engine: whatever loads must
// build and step on each (a non-finite result is a SimulationError, never an engine's abort).
#include <vector>

#include "physics/error.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace gaitlab;
  RobotDescription robot;
  WorldSettings world;
  try {
    robot = parse_robot(fuzz::as_text(data, size), "fuzz.toml");
    world = world_for(robot);
  } catch (const LoadError& e) {
    fuzz::check_message(e);
    return 0;
  }
  const std::vector<double> torques(robot.joints.size(), 0.0);
  State state;
  for (const std::string& name : backend_names()) {
    const auto backend = make_backend(name);
    try {
      backend->reset(robot, world);
      for (int s = 0; s < world.substeps; ++s) backend->step(torques, world.physics_dt());
      backend->read_state(state);
    } catch (const SimulationError& e) {
      fuzz::check_message(e);
    }
  }
  return 0;
}
