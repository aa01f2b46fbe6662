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

// log.csv without its last column, wall_s: what must not depend on the thread count or timing.
inline std::string log_without_wall(const std::filesystem::path& p) {
  std::istringstream in(read(p));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

}  // namespace gaitlab::testing
