#include "control/q_policy.h"

#include <limits>
#include <string>

#include "control/actuation.h"
#include "control/error.h"

namespace gaitlab {

namespace {

Schema<QPolicySpec> make_q_policy_spec_schema() {
  using Q = QPolicySpec;
  Schema<Q> s("qnet");
  FieldSpec hidden = spec("hidden", FieldKind::kIntegerArray,
                          "hidden layer sizes (the seed paper's controller: one of 74)");
  hidden.min_integer = 1;
  hidden.max_integer = 100000;
  hidden.min_size = 1;
  hidden.max_size = 16;
  s.field(
      hidden,
      [](const Q& q) {
        ValueList l;
        for (int h : q.hidden) l.push_back({static_cast<std::int64_t>(h)});
        return Value{l};
      },
      [](Q& q, const Value& v) {
        q.hidden.clear();
        for (const Value& h : std::get<ValueList>(v.v)) {
          q.hidden.push_back(static_cast<int>(std::get<std::int64_t>(h.v)));
        }
      });
  s.choice("activation", &Q::activation,
           std::vector<std::pair<std::string, Activation>>{{"tanh", Activation::kTanh},
                                                           {"sigmoid", Activation::kSigmoid}},
           "the hidden neurons' activation (the output, Q, is linear)");
  add_q_policy_common_keys(
      s, [](Q& q) -> FeatureSet& { return q.features; },
      [](Q& q) -> ActionSpec& { return q.action; });
  s.integer(
      "ascent_restarts", [](Q& q) -> int& { return q.ascent.restarts; }, 1, 1000,
      "starting points of the gradient ascent on the action (the first: every action 0.5)");
  s.integer(
      "ascent_steps", [](Q& q) -> int& { return q.ascent.steps; }, 0, 10'000,
      "gradient steps from each starting point");
  s.real(
      "ascent_rate", [](Q& q) -> double& { return q.ascent.rate; }, Range::between(0.0, 1.0),
      "the first ascent step, in units of an action's range (the steps shrink to 0)");
  s.integer("ascent_seed", &Q::ascent_seed, 0, std::numeric_limits<std::int64_t>::max(),
            "seeds the greedy policy's restarts at each episode's start");
  return s;
}

}  // namespace

const Schema<QPolicySpec>& q_policy_spec_schema() {
  static const Schema<QPolicySpec> s = make_q_policy_spec_schema();
  return s;
}

std::vector<int> q_network_shape(const RobotDescription& robot, const QPolicySpec& spec) {
  if (robot.joints.empty()) {
    throw ControllerError("robot '" + robot.name + "': a Q-network policy needs a joint");
  }
  const FeatureExtractor features(robot, spec.features);
  std::vector<int> shape = {features.size() + static_cast<int>(robot.driven_joints().size())};
  shape.insert(shape.end(), spec.hidden.begin(), spec.hidden.end());
  shape.push_back(1);
  return shape;
}

void actions_to_springs(std::span<const double> action, const ActionSpec& spec,
                        std::span<const JointDesc> joints, std::span<double> outputs,
                        std::span<SpringCommand> springs) {
  for (std::size_t j = 0; j < action.size(); ++j) {
    outputs[2 * j] = spec.stiffness;
    outputs[2 * j + 1] = action[j];
  }
  outputs_to_springs(outputs, joints, springs);
}

QPolicy::QPolicy(const RobotDescription& robot, const QPolicySpec& spec,
                 std::span<const double> weights)
    : spec_(spec),
      features_(robot, spec.features),
      network_(q_network_shape(robot, spec), spec.activation),
      ascent_(spec.ascent, features_.size(), static_cast<int>(robot.driven_joints().size())),
      rng_(spec.ascent_seed),
      joints_(robot.joints),
      state_(static_cast<std::size_t>(features_.size()), 0.0),
      actions_(robot.driven_joints().size(), 0.0),
      outputs_(2 * robot.driven_joints().size(), 0.0) {
  network_.set_parameters(weights);
}

void QPolicy::set_ground(const WorldSettings& settings) {
  features_.set_ground(settings);
  rng_.seed(spec_.ascent_seed);
}

void QPolicy::act(const State& seen, std::span<SpringCommand> springs,
                  std::span<const double> feature_noise) {
  features_.compute(seen, state_);
  for (std::size_t i = 0; i < feature_noise.size(); ++i) state_[i] += feature_noise[i];
  ascent_.maximize(network_, state_, actions_, rng_);
  actions_to_springs(actions_, spec_.action, joints_, outputs_, springs);
}

}  // namespace gaitlab
