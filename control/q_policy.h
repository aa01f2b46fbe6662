// The greedy policy of a learned Q-network (learning/q_learner.h learns one): each control step,
// the action that maximises Q(features, action), found by control/action_ascent.h, drives the
// springs. A controller file of kind "qnet" (control/controller_file.h) holds one.
//
// What an action drives (ActionSpec): one value per joint, a in [0, 1], is the spring's rest
// angle through control/actuation.h's map (0 the lower limit, 0.5 the start pose's angle, 1 the
// upper limit), at a fixed stiffness, the fraction `stiffness` of the joint's max_stiffness
// (0.5 by default: the stiffness at which the humanoid holds its start pose, actuation.h). So
// the humanoid's Q-network has the seed paper's 26 + 13 = 39 inputs.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <vector>

#include "control/action_ascent.h"
#include "control/episode.h"
#include "control/features.h"
#include "control/q_network.h"
#include "robots/description.h"
#include "util/schema.h"

namespace gaitlab {

struct ActionSpec {
  double stiffness = 0.5;  // fraction of each joint's max_stiffness
  friend bool operator==(const ActionSpec&, const ActionSpec&) = default;
};

// Everything a Q-network policy is but its weights: the network's hidden layers and activation,
// the features it reads, what its actions drive, and the greedy ascent (its restarts seeded by
// ascent_seed). A controller file of kind "qnet" stores it as its [qnet] table; the learner
// (learning/q_learner.h) learns such a network.
struct QPolicySpec {
  std::vector<int> hidden = {74};  // the seed paper's controller had one layer of 74
  Activation activation = Activation::kTanh;
  FeatureSet features = FeatureSet::kSeed26;
  ActionSpec action;
  AscentParams ascent;
  std::uint64_t ascent_seed = 1;
  friend bool operator==(const QPolicySpec&, const QPolicySpec&) = default;
};

// The features and stiffness keys of every Q policy's table (a network's [qnet], a tree's
// [qtree]): `features(t)` and `action(t)` reach the fields in T.
template <class T, class Features, class Action>
void add_q_policy_common_keys(Schema<T>& s, Features features, Action action) {
  s.choice("features", features,
           std::vector<std::pair<std::string, FeatureSet>>{
               {"seed26", FeatureSet::kSeed26},
               {"seed26_terrain", FeatureSet::kSeed26Terrain},
               {"bodies", FeatureSet::kBodies}},
           "the state features, the Q function's first inputs; one action per joint follows");
  s.real(
      "stiffness", [action](T& t) -> double& { return action(t).stiffness; },
      Range::between(0.0, 1.0),
      "each joint's spring stiffness, a fraction of its max_stiffness; the joint's action value "
      "in [0, 1] drives its rest angle (0 the lower limit, 0.5 the start pose's angle, 1 the "
      "upper limit; control/actuation.h)");
}

// The keys of a QPolicySpec (a controller file's [qnet], and a learn config's): hidden,
// activation, features, stiffness, ascent_restarts, ascent_steps, ascent_rate, ascent_seed.
const Schema<QPolicySpec>& q_policy_spec_schema();

// The Q-network's shape for a robot: {features + joints, hidden..., 1}. Throws ControllerError
// if the robot lacks what the features need or has no joint.
std::vector<int> q_network_shape(const RobotDescription& robot, const QPolicySpec& spec);

// Springs from actions (one per joint): joint j gets stiffness * max_stiffness and the rest
// angle of action[j]. `outputs` is scratch of 2 * joints values. No allocation.
void actions_to_springs(std::span<const double> action, const ActionSpec& spec,
                        std::span<const JointDesc> joints, std::span<double> outputs,
                        std::span<SpringCommand> springs);

// The greedy policy. The ascent's random restarts draw from a generator seeded with
// spec.ascent_seed at each episode's reset (set_ground), so every episode of the same policy
// acts alike. No allocation in act().
class QPolicy final : public Policy {
 public:
  // `weights` in control/q_network.h's layout for q_network_shape(robot, spec) (else
  // ControllerError).
  QPolicy(const RobotDescription& robot, const QPolicySpec& spec, std::span<const double> weights);

  int feature_count() const override { return features_.size(); }
  void set_ground(const WorldSettings& settings) override;
  void act(const State& seen, std::span<SpringCommand> springs,
           std::span<const double> feature_noise) override;

  const QPolicySpec& spec() const { return spec_; }
  const QNetwork& network() const { return network_; }

 private:
  QPolicySpec spec_;
  FeatureExtractor features_;
  QNetwork network_;
  ActionAscent ascent_;
  std::mt19937_64 rng_;
  std::vector<JointDesc> joints_;
  std::vector<double> state_, actions_, outputs_;
};

}  // namespace gaitlab
