add_library(gaitlab_robots
  anthropometry.cc
  description.cc
  limits.cc
  loader.cc
  mass_properties.cc
)
target_link_libraries(gaitlab_robots PUBLIC gaitlab_util tomlplusplus::tomlplusplus)
