// The run folder's files (evolution/run.h lists them): where they are, how a session sets the
// folder up, and the rows each generation adds to log.csv and report.csv. Part of run_evolve.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "evolution/fitness.h"

namespace gaitlab {

// The pool's fitness, NaN counted as -infinity; mean over the finite ones.
struct PoolStats {
  double best, median, mean, worst;
};
PoolStats pool_stats(std::span<const double> fitness);

// The bytes of a run folder's file (util/read_file.h, kDataFileLimit); EvolveError naming it if
// it cannot be read.
std::string read_file(const std::filesystem::path& path);

// What one generation adds to the log.
struct GenerationRecord {
  int generation = 0;
  Stage stage = Stage::kStand;
  PoolStats stats{};
  double median_genome_fitness = 0.0;
  int failed = 0;                 // episodes of the generation that blew up the physics
  std::uint64_t evaluations = 0;  // episodes so far, every session
  double wall_s = 0.0;            // seconds since the run began, every session
};

class RunFolder {
 public:
  explicit RunFolder(std::filesystem::path dir) : dir_(std::move(dir)) {}

  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path checkpoint() const { return dir_ / "checkpoint.bin"; }
  std::filesystem::path config() const { return dir_ / "config.toml"; }
  std::filesystem::path robot_copy() const { return dir_ / "robot.toml"; }
  std::filesystem::path log() const { return dir_ / "log.csv"; }
  std::filesystem::path report() const { return dir_ / "report.csv"; }
  // The run's copy of [episode] start_from's controller file (take-over episodes).
  std::filesystem::path start_from_copy() const { return dir_ / "start_from.controller.toml"; }

  // Makes the folder ready for generation `first`: creates it, removes the temporaries of a
  // killed session, cuts log.csv and report.csv back to the generations before `first` when
  // resuming (or starts them with their headers), and writes config.toml, robot.toml if
  // robot_text (the robot file's bytes) is given, and start_from.controller.toml if
  // start_from_text is not empty. Throws EvolveError if the CSVs do not fit the checkpoint.
  void set_up(int first, bool resuming, std::string_view config_toml,
              const std::optional<std::string>& robot_text,
              std::string_view start_from_text = {}) const;

  // Appends the generation's rows to log.csv and report.csv.
  void append(const GenerationRecord& record) const;

 private:
  void remove_temporaries() const;

  std::filesystem::path dir_;
};

}  // namespace gaitlab
