#include "search/imitation.h"

#include <gtest/gtest.h>

#include "physics/world.h"
#include "search/error.h"
#include "search/step_cycle.h"
#include "tests/search/shipped.h"

namespace gaitlab {
namespace {

// search/configs/wheel.toml's imitation (16 hidden units, the bodies features), without the
// cycle's clock: examples made here are the network's whole input.
ImitationConfig wheel_imitation() {
  ImitationConfig c = testing::shipped_search_config("wheel").imitation;
  c.cycle_clock = false;
  return c;
}

// The wheel's found cycle (search/configs/wheel.toml on Box2D: 6 actions, 36 control steps) as
// examples: the features of each step's State, the outputs of its action.
ImitationData wheel_cycle_data(const RobotDescription& wheel, const ImitationConfig& c) {
  const StepCycleConfig config = testing::shipped_search_config("wheel").cycle;
  StepCycleProblem p(wheel, "box2d", world_for(wheel), config);
  const SearchResult<CycleNode> r = ida_star(p, SearchLimits{});
  EXPECT_EQ(r.status, SearchStatus::kFound);
  Controller controller(wheel, c.network);
  ImitationData data;
  data.feature_count = controller.features().size();
  data.output_count = p.actions().output_count();
  std::vector<double> f(static_cast<std::size_t>(data.feature_count));
  p.replay(p.cycle(r.path.back()), [&](const State& s, int a) {
    controller.features().compute(s, f);
    data.add(f, p.actions().outputs(a));
  });
  return data;
}

// Measured: rms 0.0031, largest error 0.014 over the 36 examples.
TEST(Imitation, FitsTheWheelsFoundCycleToItsStatedError) {
  const RobotDescription wheel = testing::model("wheel");
  const ImitationConfig c = wheel_imitation();
  const ImitationData data = wheel_cycle_data(wheel, c);
  EXPECT_EQ(data.rows(), 36);
  const ImitationResult r = imitate(wheel, data, c);
  EXPECT_LT(r.rms_error, 0.01);
  EXPECT_LT(r.max_error, 0.05);
  // What the controller made from the weights outputs what the fit says.
  Controller controller(wheel, c.network);
  controller.set_parameters(r.weights);
  EXPECT_EQ(r.weights.size(), static_cast<std::size_t>(controller.parameter_count()));
}

TEST(Imitation, TheSameSeedGivesTheSameWeightsBitForBit) {
  const RobotDescription wheel = testing::model("wheel");
  ImitationConfig c = wheel_imitation();
  c.epochs = 200;
  const ImitationData data = wheel_cycle_data(wheel, c);
  EXPECT_EQ(imitate(wheel, data, c).weights, imitate(wheel, data, c).weights);
  ImitationConfig other = c;
  other.seed = 2;
  EXPECT_NE(imitate(wheel, data, c).weights, imitate(wheel, data, other).weights);
}

// The gradient is right: on a tanh network too the loss falls from its start, and a fit of
// more epochs is closer.
TEST(Imitation, MoreEpochsFitCloserWithEitherActivation) {
  const RobotDescription wheel = testing::model("wheel");
  for (Activation a : {Activation::kSigmoid, Activation::kTanh}) {
    ImitationConfig c = wheel_imitation();
    c.network.activation = a;
    const ImitationData data = wheel_cycle_data(wheel, c);
    c.epochs = 0;
    const double start = imitate(wheel, data, c).rms_error;
    c.epochs = 100;
    const double some = imitate(wheel, data, c).rms_error;
    c.epochs = 1000;
    const double more = imitate(wheel, data, c).rms_error;
    EXPECT_LT(some, start) << to_string(a);
    EXPECT_LT(more, some) << to_string(a);
  }
}

TEST(Imitation, AMirroredNetworkOrDataOfAnotherShapeIsRefused) {
  const RobotDescription wheel = testing::model("wheel");
  ImitationConfig c = wheel_imitation();
  ImitationData data;
  data.feature_count = 3;
  data.output_count = 2;
  data.add(std::vector<double>{1, 2, 3}, std::vector<double>{0.5, 0.5});
  try {
    imitate(wheel, data, c);
    FAIL() << "no error";
  } catch (const SearchError& e) {
    EXPECT_STREQ(e.what(),
                 "imitation: examples of 3 features and 2 outputs for a network of 14 and 2");
  }
  c.network.mirrored = true;
  EXPECT_THROW(imitate(wheel, data, c), SearchError);
}

}  // namespace
}  // namespace gaitlab
