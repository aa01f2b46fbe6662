add_executable(robots_test
  anthropometry_test.cc
  loader_test.cc
  mass_properties_test.cc
  message_text_test.cc
)
target_link_libraries(robots_test PRIVATE gaitlab_robots gaitlab_physics GTest::gtest_main)
gtest_discover_tests(robots_test)
