// A learn run: what the `learn` program does, as a library function so that tests can drive it.
// A run folder holds
//   config.toml                 the resolved config (every value)
//   robot.toml                  the robot file the run was started with, its exact bytes
//   log.csv                     one row per batch of episodes ([batch] of the config):
//                               batch,episodes,return,distance,distance_max,upright_s,
//                               td_error,updates,failed,greedy_distance,greedy_upright_s,wall_s
//                               (return, distance (m, the least x's advance), upright_s (s before
//                               the first fall) and td_error (mean |TD error| of the updates):
//                               means over the batch's episodes, which learn and explore;
//                               distance_max the batch's best; episodes, updates: so far;
//                               failed: the batch's episodes the physics blew up;
//                               greedy_*: the greedy policy's episode after the batch (config
//                               evaluate; nan without), no exploration, no learning, its noise
//                               from derive_seed(seed, kEpisode, last episode, 1); wall_s: wall
//                               seconds since the run began, over every session)
//   policy.controller.toml      the greedy policy after the last batch (control/controller_file.h
//                               kind "qnet" or "qtree": simulate, evaluate, render and
//                               bench-physics take it)
//   checkpoint.bin              learning/checkpoint.h, after every batch; it also records the
//                               backend, and the robot's name and hash
// Every file is deterministic except the wall_s column of log.csv: two runs with the same config,
// robot, backend and seed (any --threads, killed and resumed or not) give byte-identical files
// once that column is dropped. The learner is one Q function learning from one episode after
// another: there is nothing to spread over threads, so --threads is accepted (the command line
// of evolve) and changes nothing (fitted Q-iteration's xgboost runs on one thread:
// learning/q_tree.h says why).
//
// Every random draw derives from the run seed: the network's initial weights from
// derive_seed(seed, kInitial, 0, 0) (the trees start empty); episode e's noise
// (control/episode.h) from derive_seed(seed, kEpisode, e, 0) and the learner's draws in it
// (restarts or sampled actions, exploration, replay batches, the targets of a refit or a fit at
// its end) from derive_seed(seed, kLearner, e, 0).
//
// Order of writes: at the start of a new run config.toml and robot.toml; after a batch the
// policy, the log row, then the checkpoint (each atomic). A run killed between them repeats that
// batch on --resume, which first cuts log.csv back to the rows before the checkpoint's batch.
// The folder alone is enough to resume (robot.toml, config.toml, the checkpoint's backend); a
// robot, backend or config given as well must be the run's.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include "util/error.h"

namespace gaitlab {

struct LearnOptions {
  std::optional<std::filesystem::path> robot;   // a new run needs it; a resume takes the run's
  std::optional<std::string> backend;           // likewise
  std::optional<std::filesystem::path> config;  // default: the built-in values
  std::filesystem::path out;
  std::optional<std::string> method;  // "qnet" or "qtree"; overrides the config's
  std::optional<int> episodes;        // overrides the config's
  std::optional<int> threads;
  std::optional<std::uint64_t> seed;
  bool resume = false;
  bool live = false;  // a terminal: one progress line updated in place with '\r'
};

// Runs (or resumes) the learning, printing progress on `out`. Returns 0 when every episode is
// done, 130 when interrupted (util/interrupt.h: the batch going on is dropped, the folder keeps
// the one before). Throws LearnError (or the loaders' errors) before writing anything if the
// inputs are bad.
int run_learn(const LearnOptions& options, std::ostream& out);

}  // namespace gaitlab
