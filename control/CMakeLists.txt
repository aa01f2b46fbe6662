# Control: features, the neural network, actuation, controllers and controller files.
add_library(gaitlab_control
  action_ascent.cc
  actuation.cc
  controller.cc
  controller_file.cc
  episode.cc
  features.cc
  mirror.cc
  network.cc
  q_network.cc
  q_policy.cc
  switching_policy.cc
  take_over.cc
  start_pose.cc
  step_terms.cc
  tree_q.cc
)
target_link_libraries(gaitlab_control
  PUBLIC gaitlab_physics_core Eigen3::Eigen
  PRIVATE tomlplusplus::tomlplusplus
)
