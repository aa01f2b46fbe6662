// A robot file through the loader and one control step on every engine, as every program steps
// (Simulation: the joint springs, the blow-up check): whatever loads must build and step on each
// (a non-finite or blown-up result is a SimulationError, never an engine's abort).
#include "physics/error.h"
#include "physics/registry.h"
#include "physics/simulation.h"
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
  for (const std::string& name : backend_names()) {
    Simulation sim(make_backend(name));
    try {
      sim.reset(robot, world);
      sim.step();
    } catch (const SimulationError& e) {
      fuzz::check_message(e);
    }
  }
  return 0;
}
