// Small file helpers the program tests share.
#pragma once

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace gaitlab::testing {

// The whole file, bytes as they are ("" when it cannot be read).
inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A controller file's text without its checksum line: how a file edited on purpose is made
// acceptable (control/README.md).
inline std::string without_checksum(std::string text) {
  const std::size_t line = text.find("\nchecksum = ");
  if (line != std::string::npos) text.erase(line + 1, text.find('\n', line + 1) - line);
  return text;
}

// log.csv without its last column, wall_s: what must not depend on the thread count or timing.
inline std::string log_without_wall(const std::filesystem::path& p) {
  std::istringstream in(read(p));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

}  // namespace gaitlab::testing
