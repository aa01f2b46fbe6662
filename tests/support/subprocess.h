// Runs a program as a user would, capturing its exit code, stdout and stderr.
#pragma once

#include <string>
#include <vector>

namespace gaitlab::testing {

struct ProgramResult {
  int exit_code = -1;  // the exit status, or 128 + signal number
  std::string out;
  std::string err;
};

// Runs argv[0] with the given arguments (no shell), waits for it and returns what it did.
ProgramResult run_program(const std::vector<std::string>& argv);

}  // namespace gaitlab::testing
