// Reading an input file whole, with a bound: a robot, config or controller file, a checkpoint,
// a trajectory. Only regular files are read (a device such as /dev/zero never ends, a FIFO may
// never be written to), and never more than the limit for the kind of file, so that a wrong
// path fails at once with one line instead of hanging or exhausting memory.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "util/error.h"

namespace gaitlab {

// Text a person writes or a program saves for a person: robot files, evolution configs,
// controller files (the largest shipped controller is under 200 KiB).
inline constexpr std::size_t kTextFileLimit = std::size_t{64} << 20;  // 64 MiB
// Files a program writes for itself and reads back: checkpoints (a pool of 1000 genomes of
// 10000 weights is 80 MB), trajectories, a run's log.csv.
inline constexpr std::size_t kDataFileLimit = std::size_t{1} << 30;  // 1 GiB

// A file that cannot be read; what() is "PATH: reason", reason() the part after the path (for
// readers that put the path in a message of their own form).
class FileReadError : public Error {
 public:
  FileReadError(const std::string& path, const std::string& reason)
      : Error(path + ": " + reason), reason_(reason) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

// The file's bytes. Throws FileReadError when it cannot be opened, is a directory or not a
// regular file, is larger than `limit` bytes, or cannot be read.
std::string read_file_bounded(const std::filesystem::path& path, std::size_t limit);

}  // namespace gaitlab
