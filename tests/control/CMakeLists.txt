add_executable(control_test
  actuation_test.cc
  controller_file_test.cc
  controller_test.cc
  features_test.cc
  humanoid_test.cc
  network_test.cc
  q_network_test.cc
)
target_link_libraries(control_test PRIVATE gaitlab_control gaitlab_robots gaitlab_allocation_counter
                      GTest::gtest_main)
gtest_discover_tests(control_test)

# Policies taking turns and take-over episodes, on the real engines.
add_executable(takeover_test takeover_test.cc)
target_link_libraries(takeover_test PRIVATE gaitlab_control gaitlab_physics gaitlab_robots
                      gaitlab_engine_bounds GTest::gtest_main)
gtest_discover_tests(takeover_test)

# The episode loop a control step at a time against Episode::run, on the real engines.
add_executable(episode_test episode_test.cc)
target_link_libraries(episode_test PRIVATE gaitlab_control gaitlab_physics gaitlab_robots
                      GTest::gtest_main)
gtest_discover_tests(episode_test)
