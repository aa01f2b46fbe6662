// bench-physics --report FILE: one self-contained HTML page (apps/report/html.h) with the
// results report (the same method and tables as --markdown), every run's row, and the SVG
// plots of --plots inlined.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "benchmarks/scenarios.h"

namespace gaitlab::bench {

// `svgs`: plot files (write_plots) to inline, in order.
std::string to_html(const std::vector<RunResult>& rows, const std::string& command, int repeats,
                    const std::vector<std::filesystem::path>& svgs);

}  // namespace gaitlab::bench
