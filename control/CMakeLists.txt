# Control: features, the neural network, actuation, controllers and controller files.
add_library(gaitlab_control
  actuation.cc
  controller.cc
  controller_file.cc
  features.cc
  mirror.cc
  network.cc
)
target_link_libraries(gaitlab_control
  PUBLIC gaitlab_physics_core Eigen3::Eigen
  PRIVATE tomlplusplus::tomlplusplus
)
