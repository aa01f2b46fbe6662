// The search config: every parameter of a step cycle search and of the imitation after it, in
// one TOML file, read through util/schema.h as the evolve and learn configs are (unknown keys
// and wrong values are SearchErrors "FILE:LINE:COL: TABLE: KEY: why"; `search --help-config`
// prints every key). The resolved config (every value, the world after the robot's [world]) is
// what the run folder keeps.
//
//   algorithm, weight, successor, imitate
//   [actions]     what an action is and how long it is held (search/action_set.h), mirrored;
//                 [[actions.pose]] name = "...", rest_deg = { JOINT = DEGREES, ... } (mode pose)
//   [goal]        the step cycle (search/step_cycle.h)
//   [heuristic]   the bounds that make the heuristic admissible
//   [duplicates]  the quanta of duplicate detection
//   [limits]      nodes, depth, seconds
//   [episode]     the start pose (stride); seconds: the imitated controller's own check episode
//   [imitation]   epochs, learning_rate, seed; [imitation.network] the controller taught
//   [physics]     the world: a robot file's [world] keys, and [physics.ENGINE]
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "search/graph_search.h"
#include "search/imitation.h"
#include "search/step_cycle.h"
#include "util/value.h"

namespace gaitlab {

enum class SearchAlgorithm { kIdaStar, kWeightedAStar };
std::string_view to_string(SearchAlgorithm a);  // "ida", "wastar"

struct SearchConfig {
  SearchAlgorithm algorithm = SearchAlgorithm::kIdaStar;
  double weight = 2.0;  // weighted A*'s weight on h
  bool imitate = true;  // teach a controller the found cycle
  StepCycleConfig cycle;
  SearchLimits limits;
  ImitationConfig imitation;
  std::vector<Setting> physics;
};

SearchConfig parse_search_config(std::string_view text, std::string_view source);
SearchConfig load_search_config(const std::filesystem::path& path);
void resolve_physics(SearchConfig& config, const RobotDescription& robot);
WorldSettings world_settings(const SearchConfig& config, const RobotDescription& robot);
std::string to_toml(const SearchConfig& config);
std::string describe_search_config();

}  // namespace gaitlab
