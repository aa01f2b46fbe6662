// The Python module's environment, in C++ (no Python here): one robot in one engine's world,
// stepped one control step at a time with actions handed in from outside, on the one episode
// loop (control/episode.h's Episode::begin / advance). python/module.cc binds it; the binding
// benchmark and the tests run it from C++ as well, so that what Python adds can be measured.
//
// Observations are the features of control/features.h (what a Controller's network reads) of
// the State the policy sees at the next control step (with the episode's state and feature
// noise). Actions are a Controller's outputs, two per joint in [0, 1] (stiffness, rest angle:
// control/actuation.h), or (kRestAngles) the Q-learners' one rest angle per joint at a fixed
// stiffness (control/q_policy.h's ActionSpec). The reward is the Q-learners' (learning/
// q_agent.h's RewardTracker, an observer of the same loop): the change in the least x of any
// body, minus fall_penalty at each step with the head low; a fall ends the episode
// (terminated) when end_on_fall; the episode's time running out truncates it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "control/episode.h"
#include "control/features.h"
#include "control/q_policy.h"
#include "learning/q_agent.h"
#include "physics/settings.h"
#include "physics/terrain.h"
#include "robots/description.h"

namespace gaitlab {

enum class EnvAction { kOutputs, kRestAngles };

struct EnvOptions {
  std::filesystem::path robot;
  std::string backend = "mujoco";
  bool anchoring = false;
  TerrainParams terrain;                    // amplitude 0: flat ground
  std::vector<std::string> engine_options;  // "ENGINE.KEY=VALUE", as --engine-option
  EpisodeSettings episode{.seconds = 20.0};
  std::string features;  // "" : seed26 for a robot with head and feet, bodies otherwise
  double clock_period = 0.0;
  EnvAction action = EnvAction::kOutputs;
  double stiffness = 0.5;  // kRestAngles: each joint's fraction of its max_stiffness
  RewardSpec reward;
};

// What one step gives back besides the observation.
struct EnvStep {
  double reward = 0.0;
  bool terminated = false;  // a fall (end_on_fall) or a blown-up simulation (reward 0)
  bool truncated = false;   // the episode's time ran out
};

// The world simulate makes for the same options: the robot's [world], then the engine
// options, anchoring and terrain. Throws as StepEnv's constructor does.
WorldSettings env_world(const EnvOptions& options, const RobotDescription& robot);

class StepEnv {
 public:
  // Loads the robot and checks everything; throws std::invalid_argument or gaitlab::Error
  // (the project's message: a bad robot file names the file and line) on a bad option.
  explicit StepEnv(const EnvOptions& options);

  int observation_size() const { return features_.size(); }
  int action_size() const;
  const std::vector<std::string>& feature_names() const { return features_.names(); }
  const RobotDescription& robot() const { return *robot_; }
  const WorldSettings& world() const { return world_; }
  const EnvOptions& options() const { return options_; }

  // A fresh episode with `seed` feeding its noise; writes the first observation.
  void reset(std::uint64_t seed, std::span<double> observation);
  // One control step with `action` (action_size() finite values; finite values outside [0, 1]
  // are clamped, as a network's outputs are). Throws std::invalid_argument, before anything
  // reaches the engine, for a wrong size or a non-finite value, and std::logic_error when no
  // episode is running (before reset, or after the episode ended).
  EnvStep step(std::span<const double> action, std::span<double> observation);

  // step()'s checks of an action alone (std::invalid_argument).
  void check_action(std::span<const double> action) const;

  bool running() const { return episode_.running(); }
  bool started() const { return started_; }
  const State& state() const { return episode_.simulation().state(); }
  const StepTerms& terms() const { return terms_; }
  const EpisodeOutcome& outcome() const { return episode_.outcome(); }
  int steps() const { return episode_.outcome().steps; }
  double episode_reward() const { return rewards_.result().reward; }

 private:
  // The Policy of the loop: the action handed to step().
  class ActionPolicy final : public Policy {
   public:
    explicit ActionPolicy(StepEnv& env) : env_(env) {}
    int feature_count() const override { return env_.features_.size(); }
    void set_ground(const WorldSettings&) override {}
    void act(const State& seen, std::span<SpringCommand> springs,
             std::span<const double> feature_noise) override;
    std::span<const double> action;

   private:
    StepEnv& env_;
  };
  // Keeps each step's terms for info.
  class TermsKeeper final : public EpisodeObserver {
   public:
    explicit TermsKeeper(StepTerms& terms) : terms_(terms) {}
    void begin(const State&, const StepTerms& terms) override { terms_ = terms; }
    bool observe(const EpisodeStep& step) override {
      terms_ = step.terms;
      return true;
    }

   private:
    StepTerms& terms_;
  };

  void observe(std::span<double> observation) const;

  EnvOptions options_;
  std::unique_ptr<RobotDescription> robot_;  // its address is held by the episode
  WorldSettings world_;
  FeatureExtractor features_;
  Episode episode_;
  RewardTracker rewards_;
  StepTerms terms_;
  TermsKeeper keeper_{terms_};
  ActionPolicy policy_{*this};
  std::vector<double> outputs_;  // kRestAngles' scratch of 2 per joint
  bool started_ = false;
};

}  // namespace gaitlab
