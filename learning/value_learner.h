// What the agent on the episode loop (learning/q_agent.h) and the run (learning/run.h) need of a
// Q-learner, whatever represents its Q: the network (learning/q_learner.h), the seed paper's
// model tree or fitted Q-iteration's tree ensembles (both learning/q_tree.h). Every random draw
// comes from the generator the caller passes; save/load keep the rest bit-exactly.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <span>

#include "control/controller_file.h"
#include "learning/replay_buffer.h"
#include "robots/description.h"
#include "util/bytes.h"
#include "util/random.h"

namespace gaitlab {

class ValueLearner {
 public:
  virtual ~ValueLearner() = default;

  virtual int state_size() const = 0;
  virtual int action_size() const = 0;
  // The greedy action for `state`, with exploration noise if `explore`. Returns its Q (before
  // the noise). No allocation.
  virtual double act(std::span<const double> state, std::span<double> action, bool explore,
                     std::mt19937_64& rng) = 0;
  // Takes one transition; returns whether it updated Q.
  virtual bool learn(const Transition& transition, std::mt19937_64& rng) = 0;
  // The episode that fed the last transitions has ended; returns whether Q was updated then
  // (fitted Q-iteration refits every so many episodes; the others do nothing).
  virtual bool end_episode(std::mt19937_64& /*rng*/) { return false; }
  // Mean |TD error| of the last update (0 before the first).
  virtual double last_td_error() const = 0;
  virtual std::uint64_t updates() const = 0;

  // The greedy policy as a controller file for `robot` (control/controller_file.h), which
  // make_policy runs.
  virtual ControllerFile policy_file(const RobotDescription& robot) const = 0;

  virtual void save(ByteWriter& out) const = 0;
  // Throws CheckpointError if the state does not fit the learner's parameters and sizes.
  virtual void load(ByteReader& in) = 0;
};

// Exploration: with probability `epsilon` a uniformly random action (every value in [0, 1]:
// Mnih et al. 2015's epsilon-greedy, which tries actions far from the greedy one, such as a
// wheel's rest angle anywhere round the turn), else N(0, sigma) on each greedy action value,
// clamped to [0, 1]; `noise` is scratch of the action's size. Draws nothing for epsilon = 0, so
// the noise alone is what it was without it. No allocation.
inline void add_exploration(std::span<double> action, double sigma, double epsilon,
                            std::span<double> noise, std::mt19937_64& rng) {
  if (epsilon > 0.0 && uniform01(rng) < epsilon) {
    for (double& a : action) a = uniform01(rng);
    return;
  }
  if (sigma <= 0.0) return;
  fill_gaussian(rng, sigma, noise);
  for (std::size_t i = 0; i < action.size(); ++i) {
    action[i] = std::clamp(action[i] + noise[i], 0.0, 1.0);
  }
}

}  // namespace gaitlab
