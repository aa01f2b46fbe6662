#include "util/csv_log.h"

#include <charconv>

#include "util/atomic_file.h"
#include "util/error.h"
#include "util/read_file.h"

namespace gaitlab {

namespace fs = std::filesystem;

void append_to_file(const fs::path& path, std::string_view text) {
  write_file_atomically(path, read_file_bounded(path, kDataFileLimit) + std::string(text));
}

void cut_csv_rows(const fs::path& path, std::string_view header, int next, std::string_view row,
                  std::string_view rows) {
  const std::string text = read_file_bounded(path, kDataFileLimit);
  if (text.rfind(header, 0) != 0) {
    throw Error(path.string() + ": not the header this run writes; cannot resume");
  }
  std::string kept(header);
  std::size_t pos = header.size();
  int expected = 0;  // rows number 0, 1, ... in order
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a half-written last line
    const std::string line = text.substr(pos, end + 1 - pos);
    pos = end + 1;
    int n = -1;
    std::from_chars(line.data(), line.data() + line.size(), n);
    if (n >= next) break;
    if (n != expected) {
      throw Error(path.string() + ": expected the row of " + std::string(row) + " " +
                  std::to_string(expected) + "; cannot resume");
    }
    ++expected;
    kept += line;
  }
  if (expected != next) {
    throw Error(path.string() + ": holds " + std::to_string(expected) + " " + std::string(rows) +
                ", the checkpoint expects " + std::to_string(next) + "; cannot resume");
  }
  write_file_atomically(path, kept);
}

void remove_atomic_temporaries(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().find(".tmp.") != std::string::npos) {
      fs::remove(entry.path());
    }
  }
}

}  // namespace gaitlab
