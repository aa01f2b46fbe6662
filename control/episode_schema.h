// The keys of EpisodeSettings (control/episode.h) in a config's table: an evolution config's
// [episode] and a learn config's take the same keys, defined once here.
#pragma once

#include "control/episode.h"
#include "util/schema.h"

namespace gaitlab {

// Adds seconds, state_noise, feature_noise, torque_noise, pose_noise and stride to `s`, whose
// `at(t)` gives the EpisodeSettings of a T.
template <class T, class At>
void add_episode_settings_keys(Schema<T>& s, At at) {
  s.real(
      "seconds", [at](T& t) -> double& { return at(t).seconds; }, {0.0, 1e6, true, false},
      "simulated seconds per episode");
  s.real(
      "state_noise", [at](T& t) -> double& { return at(t).state_noise; }, Range::at_least(0.0),
      "std dev of the noise on every body state the controller sees");
  s.real(
      "feature_noise", [at](T& t) -> double& { return at(t).feature_noise; }, Range::at_least(0.0),
      "std dev of the noise on each feature");
  s.real(
      "torque_noise", [at](T& t) -> double& { return at(t).torque_noise; }, Range::at_least(0.0),
      "N m, std dev of a disturbance torque per joint and control step");
  s.real(
      "pose_noise", [at](T& t) -> double& { return at(t).pose_noise; }, Range::between(0.0, 1.0),
      "rad, std dev of the whole robot's initial tilt");
  s.real(
      "stride", [at](T& t) -> double& { return at(t).stride; }, Range::between(-1.0, 1.0),
      "rad, start with the hips at +-stride/2 (0: the description's pose)");
}

}  // namespace gaitlab
