#include "control/controller.h"

#include <string>

#include "control/actuation.h"
#include "control/error.h"

namespace gaitlab {

namespace {

std::vector<int> shape_of(const FeatureExtractor& features, const RobotDescription& robot,
                          const ControllerSpec& spec) {
  if (robot.joints.empty()) {
    throw ControllerError("robot '" + robot.name + "': a controller needs at least one joint");
  }
  const std::vector<int> driven = robot.driven_joints();
  if (driven.empty()) {
    throw ControllerError("robot '" + robot.name +
                          "': a controller needs a joint to drive (its joints are all passive)");
  }
  std::vector<int> shape;
  shape.push_back(features.size());
  shape.insert(shape.end(), spec.hidden.begin(), spec.hidden.end());
  shape.push_back(2 * static_cast<int>(driven.size()));
  return shape;
}

Schema<ControllerSpec> make_controller_spec_schema() {
  using N = ControllerSpec;
  Schema<N> s("network");
  FieldSpec hidden = spec("hidden", FieldKind::kIntegerArray, "hidden layer sizes (26-74-26)");
  hidden.min_integer = 1;
  hidden.max_integer = 100000;
  hidden.max_size = 16;
  s.field(
      hidden,
      [](const N& n) {
        ValueList l;
        for (int h : n.hidden) l.push_back({static_cast<std::int64_t>(h)});
        return Value{l};
      },
      [](N& n, const Value& v) {
        n.hidden.clear();
        for (const Value& h : std::get<ValueList>(v.v)) {
          n.hidden.push_back(static_cast<int>(std::get<std::int64_t>(h.v)));
        }
      });
  s.choice("activation", &N::activation,
           std::vector<std::pair<std::string, Activation>>{{"sigmoid", Activation::kSigmoid},
                                                           {"tanh", Activation::kTanh}},
           "the network's activation");
  s.choice("features", &N::features,
           std::vector<std::pair<std::string, FeatureSet>>{
               {"seed26", FeatureSet::kSeed26},
               {"seed26_terrain", FeatureSet::kSeed26Terrain},
               {"bodies", FeatureSet::kBodies}},
           "the feature set (control/features.h)");
  s.flag("mirrored", &N::mirrored, "one policy for both legs (the paper's lost enhancement)");
  s.real("clock_period", &N::clock_period, Range::between(0.0, 1000.0),
         "s, the period of a clock fed to the network (sin and cos of its phase; mirrored: the "
         "left side's half a period on); 0 = none, the paper's network");
  return s;
}

}  // namespace

const Schema<ControllerSpec>& controller_spec_schema() {
  static const Schema<ControllerSpec> schema = make_controller_spec_schema();
  return schema;
}

std::vector<int> network_shape(const RobotDescription& robot, const ControllerSpec& spec) {
  return shape_of(FeatureExtractor(robot, spec.features, spec.clock_period), robot, spec);
}

Controller::Controller(const RobotDescription& robot, const ControllerSpec& spec)
    : spec_(spec),
      features_(robot, spec.features, spec.clock_period),
      network_(shape_of(features_, robot, spec), spec.activation),
      joints_(robot.joints) {
  if (spec.mirrored && spec.features == FeatureSet::kBodies) {
    throw ControllerError(robot_label(robot) +
                          ": mirrored control needs feature set seed26 or seed26_terrain, not "
                          "bodies");
  }
  features_a_.assign(features_.size(), 0.0);
  features_b_.assign(features_.size(), 0.0);
  outputs_a_.assign(network_.output_size(), 0.0);
  outputs_b_.assign(network_.output_size(), 0.0);
  outputs_.assign(network_.output_size(), 0.0);
  // Each driven joint's outputs are at its place among the driven joints (its slot); a mirror
  // partner is driven exactly when the joint is (robots/loader.cc).
  int next = 0;
  for (const JointDesc& j : robot.joints) slot_.push_back(j.driven() ? next++ : -1);
}

void Controller::act(const State& state, std::span<SpringCommand> springs,
                     std::span<const double> feature_noise) {
  if (!feature_noise.empty() && feature_noise.size() != features_a_.size()) {
    throw ControllerError("controller: feature noise has " + std::to_string(feature_noise.size()) +
                          " values, the features " + std::to_string(features_a_.size()));
  }
  features_.compute(state, features_a_);
  for (std::size_t i = 0; i < feature_noise.size(); ++i) features_a_[i] += feature_noise[i];
  network_.forward(features_a_, outputs_a_);
  if (spec_.mirrored) {
    features_.compute_mirrored(state, features_b_);
    for (std::size_t i = 0; i < feature_noise.size(); ++i) features_b_[i] += feature_noise[i];
    network_.forward(features_b_, outputs_b_);
    const std::vector<JointMirror>& mirror = features_.mirror();
    for (std::size_t j = 0; j < mirror.size(); ++j) {
      if (slot_[j] < 0) continue;
      const bool from_b = mirror[j].side == Side::kLeft;
      const std::size_t source = from_b ? static_cast<std::size_t>(mirror[j].partner) : j;
      const std::vector<double>& run = from_b ? outputs_b_ : outputs_a_;
      const auto to = static_cast<std::size_t>(2 * slot_[j]);
      const auto from = static_cast<std::size_t>(2 * slot_[source]);
      outputs_[to] = run[from];
      outputs_[to + 1] = run[from + 1];
    }
  } else {
    outputs_ = outputs_a_;  // same size: no allocation
  }
  if (spec_.activation == Activation::kTanh) {
    for (double& o : outputs_) o = 0.5 * (o + 1.0);
  }
  outputs_to_springs(outputs_, joints_, springs);
}

}  // namespace gaitlab
