#include "python/env.h"

#include <cmath>
#include <stdexcept>

#include "control/actuation.h"
#include "physics/registry.h"
#include "physics/world.h"
#include "robots/loader.h"
#include "util/format.h"

namespace gaitlab {

namespace {

std::unique_ptr<RobotDescription> load(const std::filesystem::path& path) {
  return std::make_unique<RobotDescription>(load_robot(path));
}

}  // namespace

WorldSettings env_world(const EnvOptions& o, const RobotDescription& robot) {
  if (const std::string why = check_terrain_params(o.terrain); !why.empty())
    throw std::invalid_argument(why);
  WorldSettings world = world_for(robot);
  std::vector<Setting> options;
  for (const std::string& text : o.engine_options)
    options.push_back(engine_option_argument(text, "engine_options"));
  apply_world_settings(world, options, "");
  world.anchoring.enabled = o.anchoring;
  world.terrain = generate_terrain(o.terrain);
  return world;
}

namespace {

// Seed26 needs the head and feet roles; a robot without them (the wheel) is read by its bodies.
FeatureSet feature_set(const EnvOptions& o, const RobotDescription& robot) {
  if (o.features.empty()) {
    const bool roles = robot.body_with_role(BodyRole::kHead) >= 0 &&
                       robot.body_with_role(BodyRole::kLeftFoot) >= 0 &&
                       robot.body_with_role(BodyRole::kRightFoot) >= 0;
    return roles ? FeatureSet::kSeed26 : FeatureSet::kBodies;
  }
  if (const auto set = parse_feature_set(o.features)) return *set;
  throw std::invalid_argument("features: '" + o.features + "' is not one of " +
                              std::string(feature_set_names()));
}

void check_episode(const EnvOptions& o) {
  const EpisodeSettings& e = o.episode;
  const std::pair<const char*, double> noises[] = {{"state_noise", e.state_noise},
                                                   {"feature_noise", e.feature_noise},
                                                   {"torque_noise", e.torque_noise},
                                                   {"pose_noise", e.pose_noise}};
  for (const auto& [name, value] : noises) {
    if (!(value >= 0.0 && std::isfinite(value)))
      throw std::invalid_argument(std::string(name) + " must be a finite number >= 0, not " +
                                  format_double(value));
  }
  if (!(o.stiffness >= 0.0 && o.stiffness <= 1.0))
    throw std::invalid_argument("stiffness must be in [0, 1], not " + format_double(o.stiffness));
  if (!std::isfinite(o.reward.fall_penalty))
    throw std::invalid_argument("fall_penalty must be finite, not " +
                                format_double(o.reward.fall_penalty));
}

}  // namespace

StepEnv::StepEnv(const EnvOptions& options)
    : options_(options),
      robot_(load(options.robot)),
      world_(env_world(options, *robot_)),
      features_(*robot_, feature_set(options, *robot_), options.clock_period),
      episode_(*robot_, make_backend(options.backend)),
      rewards_(*robot_, options.reward, world_.control_dt),
      outputs_(2 * robot_->joints.size(), 0.0) {
  check_episode(options);
  if (robot_->joints.empty())
    throw std::invalid_argument("robot '" + robot_->name + "' has no joint to act on");
  // The episode's length is checked once here, not at the first reset.
  episode_control_steps(options.episode.seconds, world_.control_dt);
  features_.set_ground(world_);
}

int StepEnv::action_size() const {
  const int joints = static_cast<int>(robot_->joints.size());
  return options_.action == EnvAction::kOutputs ? 2 * joints : joints;
}

void StepEnv::reset(std::uint64_t seed, std::span<double> observation) {
  EpisodeObserver* const observers[] = {&rewards_, &keeper_};
  started_ = true;
  if (!episode_.begin(&policy_, world_, options_.episode, seed, observers))
    throw std::runtime_error(episode_.outcome().error);  // the start blew up
  observe(observation);
}

void StepEnv::check_action(std::span<const double> action) const {
  if (static_cast<int>(action.size()) != action_size()) {
    throw std::invalid_argument(
        "the action has " + std::to_string(action.size()) + " values; robot '" + robot_->name +
        "' takes " + std::to_string(action_size()) +
        (options_.action == EnvAction::kOutputs ? " (a stiffness and a rest angle per joint)"
                                                : " (a rest angle per joint)"));
  }
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i]))
      throw std::invalid_argument("action[" + std::to_string(i) + "] is " +
                                  format_double(action[i]) + ": actions must be finite");
  }
}

EnvStep StepEnv::step(std::span<const double> action, std::span<double> observation) {
  check_action(action);
  if (!episode_.running()) {
    throw std::logic_error(started_ ? "step() after the episode ended: call reset() first"
                                    : "step() before reset()");
  }
  policy_.action = action;
  const bool going_on = episode_.advance();
  policy_.action = {};
  observe(observation);
  EnvStep out;
  // A step that blew up reached no observer: it has no terms to reward.
  out.reward = episode_.outcome().failed ? 0.0 : rewards_.last_reward();
  out.terminated = rewards_.terminal() || episode_.outcome().failed;
  out.truncated = !going_on && !out.terminated;
  return out;
}

void StepEnv::ActionPolicy::act(const State& /*seen*/, std::span<SpringCommand> springs,
                                std::span<const double> /*feature_noise*/) {
  // What the policy saw was handed to Python as the last observation; here only the action.
  if (env_.options_.action == EnvAction::kOutputs) {
    outputs_to_springs(action, *env_.robot_, springs);
  } else {
    actions_to_springs(action, ActionSpec{env_.options_.stiffness}, env_.robot_->joints,
                       env_.outputs_, springs);
  }
}

void StepEnv::observe(std::span<double> observation) const {
  features_.compute(episode_.seen(), observation);
  const std::span<const double> noise = episode_.seen_feature_noise();
  for (std::size_t i = 0; i < noise.size(); ++i) observation[i] += noise[i];
}

}  // namespace gaitlab
