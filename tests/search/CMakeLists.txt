add_executable(search_test
  action_set_test.cc
  graph_search_test.cc
  imitation_test.cc
  step_cycle_test.cc
)
target_link_libraries(search_test PRIVATE gaitlab_search gaitlab_physics GTest::gtest_main)
gtest_discover_tests(search_test)
