// A search run (the `search` program): the step cycle search, the found cycle replayed, the
// imitation, and the run folder:
//   config.toml              the resolved config
//   robot.toml               the robot file searched
//   result.toml              what the search did (status, nodes, time, simulation work) and what
//                            it found (the cycle's advance, foot changes) and, with imitate, how
//                            the imitated controller fits and walks
//   cycle.csv                the found cycle: one row per action (index, its name, the centre of
//                            mass's advance and the foot changes after it)
//   imitation.controller.toml  the imitated controller (imitate, and a cycle found)
// Each written atomically; a search that finds nothing still writes config, robot and result. A
// folder searched before is searched again: its result, cycle and imitation are removed first,
// so that none of them stays from another search.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

namespace gaitlab {

struct SearchOptions {
  std::filesystem::path robot;
  std::string backend;
  std::optional<std::filesystem::path> config;  // none: the built-in defaults
  std::filesystem::path out;
  std::optional<std::int64_t> nodes;  // overrides [limits] nodes
  std::optional<double> seconds;      // overrides [limits] seconds
  bool live = false;                  // a progress line rewritten in place (a terminal)
};

// Returns the exit code: 0 when a cycle was found, 3 when the search ended without one (the
// folder says why). Throws on bad input (SearchError, LoadError, ...): nothing is written then.
int run_search(const SearchOptions& options, std::ostream& out);

}  // namespace gaitlab
