# Heuristic search for a step cycle (IDA*, weighted A*) with the simulator as the successor
# function, and the imitation of what it finds by a controller's network.
add_library(gaitlab_search
  action_set.cc
  config.cc
  imitation.cc
  run.cc
  step_cycle.cc
)
target_link_libraries(gaitlab_search PUBLIC gaitlab_control gaitlab_physics gaitlab_robots gaitlab_util
                      PRIVATE tomlplusplus::tomlplusplus)
