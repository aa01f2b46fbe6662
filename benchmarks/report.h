// bench-physics' outputs from a list of RunResults: the readable table, the JSON array of the
// contract, the CSV file (one row per run), the transfer table of a replayed controller, and
// SVG plots drawn by gnuplot from generated data files and a generated script.
#pragma once

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "benchmarks/scenarios.h"

namespace gaitlab::bench {

void print_table(std::ostream& out, const std::vector<RunResult>& rows);

// Replaying one controller on every backend: distance, time upright, falls (gait rows only).
void print_transfer_table(std::ostream& out, const std::vector<RunResult>& rows,
                          const std::string& controller);

// The JSON array: one object per row with backend, scenario, anchoring (bool), skipped (the
// reason, or null), timestep, substeps, seconds, steps, wall_s, steps_per_s, metrics (the
// standard keys always, null where they do not apply, then the scenario's own), and for
// throughput rows raw_steps_per_s and overhead at the top level too.
std::string to_json(const std::vector<RunResult>& rows);

// One header line and one line per row; the metric columns are the union of all rows' keys.
std::string to_csv(const std::vector<RunResult>& rows);

// benchmarks/RESULTS.md: the method (machine, step, repeats, what is timed) and the results as
// Markdown tables with ratios; `command` is the command line that regenerates it.
std::string to_markdown(const std::vector<RunResult>& rows, const std::string& command,
                        int repeats);

// Throws std::runtime_error if gnuplot is not on PATH.
void require_gnuplot();
// Writes DIR/data/*.dat, DIR/plots.gp and runs gnuplot on it: DIR/<scenario>_foot_height.svg
// and DIR/<scenario>_foot_x.svg for stand, push and gait; pendulum_angle.svg; drop_head.svg.
// Returns the SVG files written.
std::vector<std::filesystem::path> write_plots(const std::filesystem::path& dir,
                                               const std::vector<RunResult>& rows);

}  // namespace gaitlab::bench
