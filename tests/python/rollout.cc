// The C++ side of the Python tests' bit-for-bit check: one episode run by Episode::run (the
// closed loop the programs use, not the Python module's stepwise one) with a policy that plays
// back a file of actions, writing what the policy saw at each control step (its features plus
// the feature noise) and each step's reward (learning/q_agent.h's RewardTracker), as raw
// doubles.
//
//   python_rollout ROBOT BACKEND FEATURES SEED ACTIONS.bin OUT.bin STATE_NOISE FEATURE_NOISE
//                  TORQUE_NOISE POSE_NOISE ANCHORING(0|1) TERRAIN_AMPLITUDE
//
// ACTIONS.bin holds steps x (2 x joints) doubles: a Controller's outputs per step.
#include <cstdint>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "control/actuation.h"
#include "control/episode.h"
#include "control/features.h"
#include "learning/q_agent.h"
#include "physics/registry.h"
#include "physics/terrain.h"
#include "physics/world.h"
#include "robots/loader.h"

namespace gaitlab {
namespace {

class Playback final : public Policy {
 public:
  Playback(const RobotDescription& robot, const FeatureExtractor& features,
           std::vector<double> actions)
      : robot_(robot), features_(features), actions_(std::move(actions)) {}
  int feature_count() const override { return features_.size(); }
  void set_ground(const WorldSettings& settings) override { features_.set_ground(settings); }
  void act(const State& seen, std::span<SpringCommand> springs,
           std::span<const double> noise) override {
    std::vector<double> f(static_cast<std::size_t>(features_.size()));
    features_.compute(seen, f);
    for (std::size_t i = 0; i < noise.size(); ++i) f[i] += noise[i];
    seen_.insert(seen_.end(), f.begin(), f.end());
    const std::size_t a = 2 * robot_.joints.size();
    outputs_to_springs(std::span<const double>(actions_).subspan(step_++ * a, a), robot_, springs);
  }
  std::size_t steps() const { return actions_.size() / (2 * robot_.joints.size()); }
  std::vector<double> seen_;

 private:
  const RobotDescription& robot_;
  FeatureExtractor features_;
  std::vector<double> actions_;
  std::size_t step_ = 0;
};

class Rewards final : public EpisodeObserver {
 public:
  explicit Rewards(RewardTracker& tracker) : tracker_(tracker) {}
  void begin(const State& s, const StepTerms& t) override { tracker_.begin(s, t); }
  bool observe(const EpisodeStep& step) override {
    tracker_.observe(step);  // the Python env ends at a fall; here the file's steps all run
    rewards.push_back(tracker_.last_reward());
    return true;
  }
  std::vector<double> rewards;

 private:
  RewardTracker& tracker_;
};

std::vector<double> read_doubles(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<double> out(bytes.size() / sizeof(double));
  std::copy(bytes.begin(), bytes.begin() + out.size() * sizeof(double),
            reinterpret_cast<char*>(out.data()));
  return out;
}

int run(char** argv) {
  const RobotDescription robot = load_robot(argv[1]);
  WorldSettings world = world_for(robot);
  world.anchoring.enabled = std::stoi(argv[11]) != 0;
  TerrainParams terrain;
  terrain.amplitude = std::stod(argv[12]);
  world.terrain = generate_terrain(terrain);
  const FeatureExtractor features(robot, *parse_feature_set(argv[3]));
  Playback policy(robot, features, read_doubles(argv[5]));
  EpisodeSettings settings;
  settings.seconds = static_cast<double>(policy.steps()) * world.control_dt;
  settings.state_noise = std::stod(argv[7]);
  settings.feature_noise = std::stod(argv[8]);
  settings.torque_noise = std::stod(argv[9]);
  settings.pose_noise = std::stod(argv[10]);
  RewardTracker tracker(robot, RewardSpec{}, world.control_dt);
  Rewards rewards(tracker);
  Episode episode(robot, make_backend(argv[2]));
  const EpisodeOutcome outcome =
      episode.run(&policy, world, settings, std::stoull(argv[4]), {&rewards});
  if (outcome.failed) std::cerr << "python_rollout: " << outcome.error << "\n";
  std::ofstream out(argv[6], std::ios::binary);
  for (const std::vector<double>* v : {&policy.seen_, &rewards.rewards})
    out.write(reinterpret_cast<const char*>(v->data()),
              static_cast<std::streamsize>(v->size() * sizeof(double)));
  return outcome.failed ? 1 : 0;
}

}  // namespace
}  // namespace gaitlab

int main(int argc, char** argv) {
  if (argc != 13) {
    std::cerr << "usage: python_rollout ROBOT BACKEND FEATURES SEED ACTIONS.bin OUT.bin "
                 "STATE_NOISE FEATURE_NOISE TORQUE_NOISE POSE_NOISE ANCHORING TERRAIN_AMPLITUDE\n";
    return 2;
  }
  return gaitlab::run(argv);
}
