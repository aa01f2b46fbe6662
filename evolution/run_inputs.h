// What a run is made of, read and checked before anything is written (the first part of
// run_evolve): the options checked, and on a resume the run folder's robot, backend and config
// reconciled with its checkpoint and with whatever the options give as well.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <utility>

#include "evolution/checkpoint.h"
#include "evolution/config.h"
#include "evolution/run.h"
#include "evolution/run_folder.h"
#include "robots/description.h"

namespace gaitlab {

struct RunInputs {
  explicit RunInputs(std::filesystem::path dir) : folder(std::move(dir)) {}

  RunFolder folder;
  std::filesystem::path robot_file;  // where the robot was read from
  RobotDescription robot;
  // The robot file's bytes, for robot.toml: a new run, or an old folder that has none yet.
  std::optional<std::string> robot_copy;
  std::string backend;
  EvolutionConfig config;                            // resolved, the options applied
  std::optional<std::filesystem::path> config_file;  // a new run's, where start_from is relative to
  std::optional<Checkpoint> checkpoint;              // when resuming
};

// Throws EvolveError (or the loaders' and the checkpoint's errors) naming what is wrong.
RunInputs read_run_inputs(const RunOptions& options);

}  // namespace gaitlab
