// The shipped robots and search configs the search tests run on.
#pragma once

#include <string>

#include "robots/loader.h"
#include "search/config.h"

namespace gaitlab::testing {

inline RobotDescription model(const std::string& name) {
  return load_robot(std::string(GAITLAB_SOURCE_DIR) + "/robots/models/" + name + ".toml");
}

// search/configs/NAME.toml.
inline SearchConfig shipped_search_config(const std::string& name) {
  return load_search_config(std::string(GAITLAB_SOURCE_DIR) + "/search/configs/" + name + ".toml");
}

}  // namespace gaitlab::testing
