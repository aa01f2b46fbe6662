#include "util/read_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace gaitlab {

namespace {

std::string size_text(std::size_t bytes) {
  return std::to_string(bytes >> 20) + " MiB";
}

// Closes the descriptor on every path out of read_file_bounded.
class Descriptor {
 public:
  explicit Descriptor(int fd) : fd_(fd) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd_ >= 0) ::close(fd_);
  }
  int get() const { return fd_; }

 private:
  int fd_;
};

}  // namespace

std::string read_file_bounded(const std::filesystem::path& path, std::size_t limit) {
  const std::string name = path.string();
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer, forever.
  const Descriptor fd(::open(name.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC));
  if (fd.get() < 0) {
    throw FileReadError(name, std::string("cannot open (") + std::strerror(errno) + ")");
  }
  struct stat info {};
  if (::fstat(fd.get(), &info) != 0) {
    throw FileReadError(name, std::string("cannot read (") + std::strerror(errno) + ")");
  }
  if (S_ISDIR(info.st_mode)) throw FileReadError(name, "is a directory");
  if (!S_ISREG(info.st_mode)) {
    throw FileReadError(name, "is not a regular file (a device, a FIFO or a socket)");
  }
  const auto too_large = [&] {
    return FileReadError(
        name, "is larger than " + size_text(limit) + ", the most this kind of file may hold");
  };
  if (static_cast<std::uintmax_t>(info.st_size) > limit) throw too_large();
  // Read to the end rather than st_size bytes (the file may grow meanwhile), but never past
  // the limit.
  std::string bytes(static_cast<std::size_t>(info.st_size), '\0');
  std::size_t size = 0;
  while (true) {
    if (size == bytes.size()) {
      if (size > limit) throw too_large();
      bytes.resize(std::min(limit + 1, std::max<std::size_t>(2 * size, 4096)));
    }
    const ssize_t n = ::read(fd.get(), bytes.data() + size, bytes.size() - size);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw FileReadError(name, std::string("cannot read (") + std::strerror(errno) + ")");
    }
    if (n == 0) break;
    size += static_cast<std::size_t>(n);
  }
  bytes.resize(size);
  return bytes;
}

}  // namespace gaitlab
