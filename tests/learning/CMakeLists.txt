add_executable(learning_test
  config_test.cc
  model_tree_test.cc
  q_agent_test.cc
  q_learner_test.cc
  q_tree_test.cc
  replay_buffer_test.cc
)
target_link_libraries(learning_test PRIVATE gaitlab_learning gaitlab_physics gaitlab_allocation_counter
                      GTest::gtest_main)
gtest_discover_tests(learning_test)
