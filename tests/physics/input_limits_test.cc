// The issue's crashes, on every engine: each value that once reached an engine assertion and
// aborted the process (ODE's dxNormalize4, Box2D's b2Body::SetMassData) is refused, by the
// loader in a robot file with its position, and by the backends' own check
// (validate_for_engines) in a description built in code, which skips the loader.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "physics/error.h"
#include "physics/registry.h"
#include "physics/simulation.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "robots/mass_properties.h"
#include "tests/physics/scenes.h"

namespace gaitlab {
namespace {

// One circle of 1 kg; a finding replaces one of its lines (7: radius, 8: position, 9: mass).
std::string robot_file(int line, const std::string& replacement) {
  std::vector<std::string> lines = {"[robot]",      "name = \"r\"",          "",
                                    "[[body]]",     "name = \"b\"",          "shape = \"circle\"",
                                    "radius = 0.1", "position = [0.0, 1.0]", "mass = 1.0"};
  lines[static_cast<std::size_t>(line - 1)] = replacement;
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

std::string load_error(const std::string& text) {
  try {
    parse_robot(text, "t.toml");
  } catch (const LoadError& e) {
    return e.what();
  }
  return "(loaded)";
}

// The same circle built in code, then changed as the finding says.
RobotDescription circle_scene(const std::function<void(BodyDesc&)>& change) {
  RobotDescription r;
  r.name = "circle";
  scenes::add_body(r, "b", scenes::circle(0.1), 1.0, {0.0, 1.0});
  change(r.bodies[0]);
  return r;
}

struct Finding {
  const char* name;
  int line;
  const char* file_line;
  const char* load_message;
  std::function<void(BodyDesc&)> change;
  const char* reset_message;  // after "backend NAME: reset: "
};

const double kPi = 3.141592653589793;

std::vector<Finding> findings() {
  const auto mass = [](double m) {
    return [m](BodyDesc& b) { b.mass = compute_mass_properties(b.shape, m); };
  };
  const double area = kPi * 0.01;
  return {
      {"TinyMass", 9, "mass = 1e-8",
       "t.toml:9:8: body 'b': mass: expected a mass from 1e-06 to 1e+06 kg, got 1e-08", mass(1e-8),
       "body 'b': mass: expected a mass from 1e-06 to 1e+06 kg, got 1e-08"},
      {"TinyDensity", 9, "density = 1e-300",
       "t.toml:9:11: body 'b': density: gives a mass of 3.1415926535897933e-302 kg (1e-300 kg/m^2 "
       "times 0.031415926535897934 m^2); expected a mass from 1e-06 to 1e+06 kg",
       mass(1e-300 * area),
       "body 'b': mass: expected a mass from 1e-06 to 1e+06 kg, got 3.1415926535897933e-302"},
      {"HugeDensity", 9, "density = 1e300",
       "t.toml:9:11: body 'b': density: gives a mass of 3.1415926535897935e+298 kg (1e+300 kg/m^2 "
       "times 0.031415926535897934 m^2); expected a mass from 1e-06 to 1e+06 kg",
       mass(1e300 * area),
       "body 'b': mass: expected a mass from 1e-06 to 1e+06 kg, got 3.1415926535897935e+298"},
      {"HugeRadius", 7, "radius = 1e154",
       "t.toml:7:10: body 'b': radius: expected a length from 1e-04 to 1000 m, got 1e+154",
       [](BodyDesc& b) {
         b.shape.radius = 1e154;
         b.mass = compute_mass_properties(b.shape, 1.0);
       },
       "body 'b': radius: expected a length from 1e-04 to 1000 m, got 1e+154"},
      {"MassBeyondFloat", 9, "mass = 1e39",
       "t.toml:9:8: body 'b': mass: expected a mass from 1e-06 to 1e+06 kg, got 1e+39", mass(1e39),
       "body 'b': mass: expected a mass from 1e-06 to 1e+06 kg, got 1e+39"},
      {"LargestDouble", 9, "mass = 1.7976931348623157e308",
       "t.toml:9:8: body 'b': mass: expected a mass from 1e-06 to 1e+06 kg, got "
       "1.7976931348623157e+308",
       mass(std::numeric_limits<double>::max()),
       "body 'b': mass: expected a mass from 1e-06 to 1e+06 kg, got 1.7976931348623157e+308"},
      {"PositionBeyondFloat", 8, "position = [3.5e38, 1.0]",
       "t.toml:8:12: body 'b': position: expected a point within 10000 m of the origin, got "
       "[3.5e+38, 1] (3.5e+38 m away)",
       [](BodyDesc& b) { b.position.x = 3.5e38; },
       "body 'b': position: expected a point within 10000 m of the origin, got [3.5e+38, 1] "
       "(3.5e+38 m away)"},
      {"AngleInDegreesBeyondAFullTurn", 9, "mass = 1.0\nangle_deg = 1e308",
       "t.toml:10:13: body 'b': angle_deg: expected degrees, at most 360 in size, got 1e+308",
       [](BodyDesc& b) { b.angle = 1e308 / 180.0 * kPi; },
       "body 'b': angle: expected an angle within 6.283185307179586 rad in size, got "
       "1.7453292519943295e+306"},
  };
}

class InputLimits : public ::testing::TestWithParam<std::string> {};

TEST_P(InputLimits, TheIssuesCrashesAreRefusedByTheLoader) {
  for (const Finding& f : findings()) {
    SCOPED_TRACE(f.name);
    EXPECT_EQ(load_error(robot_file(f.line, f.file_line)), f.load_message);
  }
}

TEST_P(InputLimits, TheIssuesCrashesBuiltInCodeAreRefusedBeforeTheEngine) {
  const auto backend = make_backend(GetParam());
  for (const Finding& f : findings()) {
    SCOPED_TRACE(f.name);
    const RobotDescription robot = circle_scene(f.change);
    try {
      backend->reset(robot, WorldSettings{});
      ADD_FAILURE() << "no error";
    } catch (const SimulationError& e) {
      EXPECT_EQ(e.what(), "backend " + GetParam() + ": reset: " + f.reset_message);
    }
  }
  // And the backend still builds a good world after all that.
  const RobotDescription good = circle_scene([](BodyDesc&) {});
  EXPECT_NO_THROW(backend->reset(good, WorldSettings{}));
}

// A polygon whose centre of mass lies far from its body origin: Box2D subtracts m |c|^2 from
// the float inertia about the origin again and would assert that what is left is positive.
TEST_P(InputLimits, PolygonFarFromItsBodyOriginIsRefused) {
  const auto backend = make_backend(GetParam());
  RobotDescription r;
  r.name = "far_polygon";
  scenes::add_body(r, "far", scenes::polygon({{900.0, 0.0}, {900.01, 0.0}, {900.0, 0.01}}), 1.0,
                   {0.0, 1.0});
  try {
    backend->reset(r, WorldSettings{});
    ADD_FAILURE() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_EQ(e.what(), "backend " + GetParam() +
                            ": reset: body 'far': centre of mass: [900.0033333333333, "
                            "0.0033333333333333335] is 900.0033333395062 m from the body origin, "
                            "more than 100 times the radius of gyration 0.003333333333331817 m; "
                            "expected the shape nearer its body origin");
  }
}

// World settings built in code skip world_schema()'s checks too.
TEST_P(InputLimits, WorldSettingsBuiltInCodeAreRefusedBeforeTheEngine) {
  const auto backend = make_backend(GetParam());
  const RobotDescription robot = circle_scene([](BodyDesc&) {});
  const std::string prefix = "backend " + GetParam() + ": reset: world: ";
  WorldSettings strong;
  strong.gravity = {0.0, -1e4};
  WorldSettings fine_step;
  fine_step.substeps = 10000;
  fine_step.control_dt = 1e-3;
  WorldSettings slick;
  slick.ground_friction = 1e300;
  const std::vector<std::pair<WorldSettings, std::string>> cases = {
      {strong, "gravity: expected a length of at most 1000 m/s^2, got [0, -10000]"},
      {fine_step,
       "control_dt / substeps: expected a physics timestep from 1e-06 to 0.1 s, got 1e-07"},
      {slick, "ground_friction: expected a friction coefficient from 0 to 1000 or inf, got 1e+300"},
  };
  for (const auto& [settings, message] : cases) {
    try {
      backend->reset(robot, settings);
      ADD_FAILURE() << "no error for " << message;
    } catch (const SimulationError& e) {
      EXPECT_EQ(e.what(), prefix + message);
    }
  }
}

// Found probing the limits: the humanoid with every part at the lightest mass allowed (1e-6 kg)
// blows up under its own joint damping in the first control step (an explicit damper on a light
// segment), and ODE then aborted in dxLDLTRemove. Simulation stops at the substep where a joint
// passes explosion_angular_speed; each engine either holds together or says so.
TEST_P(InputLimits, ALightHumanoidBlowsUpWithAnErrorNotAnAbort) {
  std::string text;
  {
    std::ifstream in(std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml");
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (std::size_t at = text.find("segment = \""); at != std::string::npos;
       at = text.find("segment = \"", at)) {
    text.replace(at, text.find('\n', at) - at, "mass = 1e-6");
  }
  const RobotDescription robot = parse_robot(text, "light.toml");
  Simulation sim(make_backend(GetParam()));
  sim.reset(robot, world_for(robot));
  try {
    for (int i = 0; i < 120; ++i) sim.step();
    EXPECT_NE(GetParam(), "ode") << "ODE held together: the check is not tested";
  } catch (const SimulationError& e) {
    const std::string message = e.what();
    EXPECT_TRUE(message.ends_with(" s: the simulation blew up")) << message;
    if (GetParam() == "ode") {
      EXPECT_EQ(message, "backend ode: joint 'neck_base' turns at -31721.16171686485 rad/s, beyond "
                         "explosion_angular_speed (10000 rad/s) at t = 0.004166666666666667 s: the "
                         "simulation blew up");
    }
  }
}

// MuJoCo is given every colliding pair: a file of thousands of bodies would take gigabytes.
TEST(InputLimitsOfAFile, AtMost64Bodies) {
  std::string text = "[robot]\nname = \"many\"\n";
  for (int i = 0; i < 65; ++i) {
    text += "[[body]]\nname = \"b" + std::to_string(i) +
            "\"\nshape = \"circle\"\nradius = 0.1\nposition = [0.0, 1.0]\nmass = 1.0\n";
  }
  EXPECT_EQ(load_error(text), "t.toml:3:1: body: 65 bodies; expected at most 64");
}

INSTANTIATE_TEST_SUITE_P(Backends, InputLimits, ::testing::ValuesIn(backend_names()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
}  // namespace gaitlab
