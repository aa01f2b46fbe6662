// [algorithm] clock_basis: the start genome as a bank of oscillators (evolution/start_genome.h).
#include "evolution/start_genome.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "control/controller.h"
#include "robots/loader.h"
#include "tests/support/expect_error.h"

namespace gaitlab {
namespace {

const std::string kHumanoid = std::string(GAITLAB_SOURCE_DIR) + "/robots/models/humanoid.toml";

AlgorithmConfig with_basis(double gain) {
  AlgorithmConfig a;
  a.clock_basis = gain;
  return a;
}

TEST(OscillatorBank, HiddenUnitsTakeTheClockInEvenlyShiftedPhasesAndNothingElse) {
  const RobotDescription robot = load_robot(kHumanoid);
  const ControllerSpec spec{.hidden = {8}, .mirrored = true, .clock_period = 1.0};
  const Genome g = read_start_genome(with_basis(4.0), spec, {}, robot);
  // 28 inputs (26 + the clock), 8 hidden, 26 outputs.
  ASSERT_EQ(g.size(), std::size_t{28 * 8 + 8 + 8 * 26 + 26});
  for (std::size_t k = 0; k < g.size(); ++k) {
    const std::size_t row = k / 28, col = k % 28;
    if (k < 28 * 8 && col >= 26) {
      const double shift = 2.0 * std::numbers::pi * static_cast<double>(row) / 8.0;
      EXPECT_EQ(g[k], col == 26 ? 4.0 * std::cos(shift) : 4.0 * std::sin(shift)) << k;
    } else {
      EXPECT_EQ(g[k], 0.0) << k;
    }
  }
  // It stands: every output is 0.5 whatever the clock (the stiffness half the joint's most, the
  // rest angle the neutral one), at any time.
  Controller c(robot, spec);
  c.set_parameters(g);
  State s;
  for (const BodyDesc& b : robot.bodies) s.bodies.push_back({b.position.x, b.position.y});
  s.joints.resize(robot.joints.size());
  std::vector<SpringCommand> springs(robot.joints.size());
  for (double t : {0.0, 0.3, 0.71}) {
    s.time = t;
    c.act(s, springs);
    for (double o : c.last_outputs()) EXPECT_EQ(o, 0.5) << t;
  }
}

TEST(OscillatorBank, NeedsAClockAHiddenLayerAndNoStartFile) {
  const RobotDescription robot = load_robot(kHumanoid);
  EXPECT_THROW_MESSAGE(read_start_genome(with_basis(4.0), ControllerSpec{}, {}, robot), ConfigError,
                       "algorithm: clock_basis: needs a network with a clock ([network] "
                       "clock_period > 0)");
  EXPECT_THROW_MESSAGE(
      read_start_genome(with_basis(4.0), ControllerSpec{.hidden = {}, .clock_period = 1.0}, {},
                        robot),
      ConfigError, "algorithm: clock_basis: needs a hidden layer");
  AlgorithmConfig both = with_basis(4.0);
  both.start_from = "a.controller.toml";
  EXPECT_THROW_MESSAGE(
      read_start_genome(both, ControllerSpec{.clock_period = 1.0}, {}, robot), ConfigError,
      "algorithm: clock_basis: starts the genome itself; it cannot take start_from too");
}

}  // namespace
}  // namespace gaitlab
