// A config's [physics] table (an evolution config's, a learn config's): the keys of a robot
// file's [world] (physics/settings.h) and [physics.ENGINE] tables of an engine's options, read,
// checked, resolved against a robot, written back and hashed the same way by every config.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "physics/settings.h"
#include "robots/description.h"
#include "util/hash.h"
#include "util/toml_table.h"
#include "util/value.h"

namespace gaitlab {

// The settings of `root`'s [physics] and its [physics.ENGINE] tables (engine options as
// "ENGINE.KEY"), checked against a default world; none without a [physics]. Throws TomlError or
// SettingError at the offending key.
std::vector<Setting> read_physics_table(const TomlTable& root);

// The world of `physics` alone, on WorldSettings' defaults.
WorldSettings physics_world(std::span<const Setting> physics);
// The world of an episode: the robot's [world], then `physics`. Throws SettingError.
WorldSettings physics_world(const RobotDescription& robot, std::span<const Setting> physics);
// Every value of that world as settings (what a resolved config keeps).
std::vector<Setting> resolved_physics(const RobotDescription& robot,
                                      std::span<const Setting> physics);

// The engine-neutral "key = value" lines of `physics` (a resolved config sets every key).
std::string physics_keys_toml(std::span<const Setting> physics);
// The "[physics.ENGINE]" tables of the engine options `physics` sets, each after a blank line.
std::string physics_engine_tables_toml(std::span<const Setting> physics);
// Feeds the world's values (those that differ from the defaults) and the engine options set
// into `hash`.
void hash_physics(Fnv1a& hash, std::span<const Setting> physics);

}  // namespace gaitlab
