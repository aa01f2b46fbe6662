// Controller: features -> network -> springs, once per control step.
#pragma once

#include <span>
#include <vector>

#include "control/episode.h"
#include "control/features.h"
#include "control/mirror.h"
#include "control/network.h"
#include "physics/simulation.h"
#include "physics/state.h"
#include "robots/description.h"
#include "util/schema.h"

namespace gaitlab {

struct ControllerSpec {
  std::vector<int> hidden = {74};  // hidden layer sizes; input and output follow from the robot
  // With kTanh the outputs, in (-1, 1), are mapped to (0, 1) by (o + 1) / 2 before actuation.
  Activation activation = Activation::kSigmoid;
  FeatureSet features = FeatureSet::kSeed26;
  bool mirrored = false;  // one policy for both sides (see Controller)
  // s; > 0 feeds the network a clock of this period (control/features.h), 0 = none (the paper's)
  double clock_period = 0.0;
  friend bool operator==(const ControllerSpec&, const ControllerSpec&) = default;
};

// The keys of a ControllerSpec as a table (an evolution config's and a controller file's
// [network]): hidden, activation, features, mirrored, with defaults, limits and docs.
const Schema<ControllerSpec>& controller_spec_schema();

// The network's shape for a robot: {features, hidden..., 2 * joints}.
std::vector<int> network_shape(const RobotDescription& robot, const ControllerSpec& spec);

// Plain control: the network maps the features to two outputs per joint (see actuation.h).
//
// Mirrored control (the seed paper's "lost enhancement"): one set of weights drives both sides.
// The network runs twice, on the features (run A) and on the mirrored features (run B, in which
// the network sees the left side as its right). Then, for each joint j:
//   - j on the right of a mirror pair: j's outputs from run A;
//   - j on the left, partner p:        p's outputs from run B (the outputs the network gives
//                                       its "right" joint while the left side plays right);
//   - j without a partner:             j's outputs from run A.
// The outputs of the network's left joints are never used, so each leg (and arm) gets the same
// policy, seen from its own side; a state with left and right swapped gives the paired joints'
// springs swapped. Which member of a pair is "right" is decided by mirror_joints().
class Controller final : public Policy {
 public:
  // Throws ControllerError if the robot lacks what the feature set needs (roles), or if the
  // spec is unusable (a hidden layer of size < 1).
  Controller(const RobotDescription& robot, const ControllerSpec& spec);

  int parameter_count() const { return network_.parameter_count(); }
  void set_parameters(std::span<const double> weights) { network_.set_parameters(weights); }
  std::span<const double> parameters() const { return network_.parameters(); }

  // Computes one spring per joint from the State. No allocation. Throws ControllerError on
  // a State or springs of the wrong size.
  // `feature_noise`, when not empty, holds one value per feature, added to what the network
  // sees (sensor noise; evolution draws it per control step): in a mirrored controller the
  // same values are added slot by slot in both runs. A wrong size throws ControllerError.
  void act(const State& state, std::span<SpringCommand> springs,
           std::span<const double> feature_noise) override;
  void act(const State& state, std::span<SpringCommand> springs) { act(state, springs, {}); }

  // The ground the terrain features read (FeatureExtractor::set_ground); call after a reset.
  void set_ground(const WorldSettings& settings) override { features_.set_ground(settings); }
  int feature_count() const override { return static_cast<int>(features_.size()); }

  const ControllerSpec& spec() const { return spec_; }
  const std::vector<int>& layer_sizes() const { return network_.layer_sizes(); }
  const FeatureExtractor& features() const { return features_; }
  // What act() last fed the network and what it passed to the actuation (in (0, 1)).
  std::span<const double> last_features() const { return features_a_; }
  std::span<const double> last_outputs() const { return outputs_; }

 private:
  ControllerSpec spec_;
  FeatureExtractor features_;
  Network network_;
  std::vector<JointDesc> joints_;
  std::vector<int> slot_;  // per joint: its place among the driven joints, or -1 (passive)
  std::vector<double> features_a_;
  std::vector<double> features_b_;
  std::vector<double> outputs_a_;
  std::vector<double> outputs_b_;
  std::vector<double> outputs_;
};

}  // namespace gaitlab
