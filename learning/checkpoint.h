// A learn run's checkpoint: everything needed to continue it exactly where it stopped, written
// atomically after every batch of episodes, in util/framed_bytes.h's frame (magic "GAITQLRN",
// version 1; any mismatch, truncation or corruption is a CheckpointError naming the file).
// Payload: the config hash, robot name and hash, backend, seed, the episodes and batches done,
// the failed episodes, the wall time over every session, and the learner's state (QLearner::save:
// both networks, the optimizer's moments, the replay buffer, as raw IEEE-754 bits).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace gaitlab {

struct LearnCheckpoint {
  std::uint64_t config_hash = 0;
  std::string robot_name;
  std::uint64_t robot_hash = 0;
  std::string backend;
  std::uint64_t seed = 0;
  int episodes = 0;  // episodes done: the next one is episode `episodes`
  int batches = 0;   // batches done: rows of log.csv
  std::uint64_t failures = 0;
  double wall_s = 0.0;
  std::string learner;  // QLearner::save bytes
};

std::string encode_learn_checkpoint(const LearnCheckpoint& checkpoint);
// `source` names the data in messages (the file path).
LearnCheckpoint decode_learn_checkpoint(std::string_view bytes, std::string_view source);

void write_learn_checkpoint(const std::filesystem::path& path, const LearnCheckpoint& checkpoint);
LearnCheckpoint read_learn_checkpoint(const std::filesystem::path& path);

}  // namespace gaitlab
