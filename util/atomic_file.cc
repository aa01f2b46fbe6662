#include "util/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "util/error.h"

namespace gaitlab {

namespace fs = std::filesystem;

namespace {

fs::path folder_of(const fs::path& path) {
  return path.has_parent_path() ? path.parent_path() : fs::path(".");
}

// A new temporary file beside `path`, open (-1 and errno on failure); its name in `temp`.
// mkstemp's pattern: a unique name, created exclusively, so two threads or processes saving
// the same path never share a temporary file.
int open_temporary(const fs::path& path, std::string& temp) {
  std::string temp_name = ".";  // built by appends: GCC 12 warns falsely on "." + string
  temp_name += path.filename().string();
  temp_name += ".tmp.XXXXXX";
  temp = (folder_of(path) / temp_name).string();
  return ::mkstemp(temp.data());
}

int create_temporary(const fs::path& path, std::string& temp) {
  const int fd = open_temporary(path, temp);
  if (fd < 0) {
    throw Error(path.string() + ": cannot create a temporary file in '" + folder_of(path).string() +
                "': " + std::strerror(errno));
  }
  return fd;
}

}  // namespace

void check_writable(const fs::path& path) {
  const fs::path dir = folder_of(path);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw Error(path.string() + ": folder '" + dir.string() + "' " +
                (fs::exists(dir, ec) ? "is not a folder" : "does not exist"));
  }
  if (fs::is_directory(path, ec)) throw Error(path.string() + ": is a folder, not a file");
  // Whether a file can be made there is known only by making one: permissions, a read-only
  // mount and root's exemptions all count.
  std::string temp;
  ::close(create_temporary(path, temp));
  ::unlink(temp.c_str());
}

void check_writable_folder(const fs::path& dir) {
  std::error_code ec;
  fs::path existing = dir;
  while (!fs::exists(existing, ec) && existing.has_parent_path()) {
    existing = existing.parent_path();
  }
  if (!fs::exists(existing, ec)) existing = ".";  // a relative path's first part is missing
  if (!fs::is_directory(existing, ec)) {
    throw Error(dir.string() + ": " +
                (existing == dir ? "exists and is not a folder"
                                 : "'" + existing.string() + "' is not a folder"));
  }
  std::string temp;
  const int fd = open_temporary(existing / "write-check", temp);
  if (fd < 0) {
    throw Error(dir.string() + ": cannot create files in '" + existing.string() +
                "': " + std::strerror(errno));
  }
  ::close(fd);
  ::unlink(temp.c_str());
}

void write_file_atomically(const fs::path& path, std::string_view content) {
  const std::string name = path.string();
  const fs::path dir = folder_of(path);
  std::string temp;
  const int fd = create_temporary(path, temp);
  auto fail = [&](const char* what) {
    const std::string reason = std::strerror(errno);
    ::close(fd);
    ::unlink(temp.c_str());
    throw Error(name + ": " + what + ": " + reason);
  };
  ::fchmod(fd, 0644);
  std::size_t written = 0;
  while (written < content.size()) {
    const ssize_t n = ::write(fd, content.data() + written, content.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) fail("cannot flush to disk");
  if (::close(fd) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp.c_str());
    throw Error(name + ": cannot close the temporary file: " + reason);
  }
  if (::rename(temp.c_str(), name.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    ::unlink(temp.c_str());
    throw Error(name + ": cannot rename the temporary file into place: " + reason);
  }
  // Make the rename itself durable; a failure here loses nothing already written.
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
}

}  // namespace gaitlab
