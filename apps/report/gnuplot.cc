#include "apps/report/gnuplot.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "util/atomic_file.h"
#include "util/error.h"

extern char** environ;

namespace gaitlab::report {

std::optional<std::filesystem::path> find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::stringstream dirs(path);
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path p = std::filesystem::path(dir.empty() ? "." : dir) / program;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return std::nullopt;
}

std::string gnuplot_string(const std::string& text) {
  std::string out = "'";
  for (char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

void run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& log) {
  const auto gnuplot = find_on_path("gnuplot");
  if (!gnuplot) {
    throw Error("gnuplot is not on PATH (Debian package gnuplot-nox; scripts/setup installs it)");
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const std::string program = gnuplot->string(), arg = script.string();
  char* argv[] = {const_cast<char*>(program.c_str()), const_cast<char*>(arg.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error("could not start gnuplot (" + program + ")");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error("lost the gnuplot process");
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("gnuplot failed on " + script.string() + " (see " + log.string() + ")");
  }
}

void draw_plots(const std::string& script, const std::filesystem::path& script_path,
                const std::filesystem::path& log, std::span<const std::filesystem::path> outputs) {
  std::string drawn = script;
  std::vector<std::filesystem::path> temporaries;
  for (const std::filesystem::path& out : outputs) {
    temporaries.push_back(out.string() + ".tmp." + std::to_string(::getpid()));
    const std::string from = gnuplot_string(out.string());
    const std::string to = gnuplot_string(temporaries.back().string());
    for (std::size_t at = drawn.find(from); at != std::string::npos;
         at = drawn.find(from, at + to.size())) {
      drawn.replace(at, from.size(), to);
    }
  }
  try {
    write_file_atomically(script_path, drawn);
    run_gnuplot(script_path, log);
    for (const std::filesystem::path& t : temporaries) {
      if (!std::filesystem::exists(t)) {
        throw Error("gnuplot wrote no " + t.string() + " (see " + log.string() + ")");
      }
    }
    for (std::size_t i = 0; i < outputs.size(); ++i) {
      std::filesystem::rename(temporaries[i], outputs[i]);
    }
  } catch (...) {
    std::error_code ec;
    for (const std::filesystem::path& t : temporaries) std::filesystem::remove(t, ec);
    throw;
  }
  write_file_atomically(script_path, script);
}

}  // namespace gaitlab::report
