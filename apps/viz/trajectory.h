// Trajectory files: every control step of one simulated episode, enough to draw it again later
// (render --trajectory). Written by `simulate --trajectory`, read by `render`; the format is
// described in apps/TRAJECTORY.md. In short: one comment line naming the robot file (with its
// hash), the backend and the control step, then a CSV with one row per control step: the time,
// six numbers per body, and the contact points and foot anchors of that step.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics/state.h"
#include "physics/terrain.h"
#include "robots/description.h"
#include "util/error.h"

namespace gaitlab {

inline constexpr int kTrajectoryFormatVersion = 1;

class TrajectoryError : public Error {
 public:
  using Error::Error;
};

// What the first line of a trajectory file says about the episode.
struct TrajectoryInfo {
  std::filesystem::path robot;   // the robot file, absolute
  std::uint64_t robot_hash = 0;  // RobotDescription::hash of it when the episode ran
  std::string backend;
  double control_dt = 1.0 / 60.0;  // s between rows
  bool anchoring = false;
  double ground_height = 0.0;  // m
  // The fractal terrain's parameters (generate_terrain makes the same ground from them);
  // amplitude 0 is flat ground.
  TerrainParams terrain;
};

// A trajectory read back: its header, the robot loaded from the file it names (checked against
// the hash), and one State per row (bodies, contacts and anchors; joints are left empty).
struct Trajectory {
  TrajectoryInfo info;
  RobotDescription robot;
  std::vector<State> states;
};

// The comment line and the CSV header. `info.robot` is made absolute if it is not.
void write_trajectory_header(std::ostream& out, const TrajectoryInfo& info,
                             const RobotDescription& robot);
// One row: the State's time, bodies, contacts and anchors. Numbers are written in the shortest
// form that reads back to the same double.
void write_trajectory_row(std::ostream& out, const RobotDescription& robot, const State& state);

// Reads a trajectory file. Throws TrajectoryError, one line starting with the path, if the file
// cannot be read, is not a gaitlab trajectory, has another format version, names a robot file
// that does not exist or whose hash differs from the one recorded, or has a malformed row
// (the message then gives the line number).
Trajectory read_trajectory(const std::filesystem::path& path);
// The same from a stream; `path` names it in messages.
Trajectory read_trajectory(std::istream& in, const std::filesystem::path& path);

}  // namespace gaitlab
