// Runs a program as a user would, capturing its exit code, stdout and stderr.
#pragma once

#include <filesystem>
#include <functional>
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

// A program started in the background, its stdout and stderr going to files in a folder, so a
// test can signal it (or one of its children) while it runs.
class StartedProgram {
 public:
  // Starts argv[0] (no shell); its output goes to `io`/stdout and `io`/stderr.
  StartedProgram(const std::vector<std::string>& argv, const std::filesystem::path& io);
  ~StartedProgram();  // kills and reaps it if finish() was not called
  StartedProgram(const StartedProgram&) = delete;
  StartedProgram& operator=(const StartedProgram&) = delete;

  int pid() const { return pid_; }
  // Whether it has ended (without reaping it: finish() does).
  bool has_ended() const;
  // Waits for it to end and returns what it did.
  ProgramResult finish();
  // Asks it to end (SIGTERM) and reaps it, unless finish() was called: a server then cleans up
  // after itself, which the destructor's SIGKILL does not let it do.
  void terminate();

 private:
  int pid_ = -1;
  std::filesystem::path io_;
  bool finished_ = false;
};

// Runs `f` in a forked copy of this process and returns the bytes it returned there (what a
// determinism test compares with the same computation here). Throws std::runtime_error when
// the child does not hand them over and exit cleanly.
std::string run_in_child(const std::function<std::string()>& f);

}  // namespace gaitlab::testing
