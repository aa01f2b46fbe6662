// Running gnuplot on a generated script: the plots are drawn by gnuplot itself (axes, ticks,
// keys), never by hand.
#pragma once

#include <filesystem>
#include <optional>
#include <span>
#include <string>

namespace gaitlab::report {

// The full path of a program found on PATH, or nullopt.
std::optional<std::filesystem::path> find_on_path(const std::string& program);

// gnuplot's own string syntax: single-quoted, with ' doubled.
std::string gnuplot_string(const std::string& text);

// Runs `gnuplot SCRIPT` and waits for it, its output and messages into `log`. Throws
// Error (one line, naming the script and the log) if gnuplot is not on PATH, cannot
// start, or fails.
void run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& log);

// Writes `script` to `script_path` and runs gnuplot on it so that the plots it draws,
// `outputs` (each named in the script as gnuplot_string(path)), appear whole or not at all:
// gnuplot writes each to a temporary name beside it, and all are renamed into place only once
// it has succeeded; on a failure (or an interrupt) the temporaries go and the old plots stay.
// The script left at script_path names the real files, for a user who runs it again.
void draw_plots(const std::string& script, const std::filesystem::path& script_path,
                const std::filesystem::path& log, std::span<const std::filesystem::path> outputs);

}  // namespace gaitlab::report
