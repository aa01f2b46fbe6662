add_executable(control_test
  actuation_test.cc
  allocation_counter.cc
  controller_file_test.cc
  controller_test.cc
  features_test.cc
  humanoid_test.cc
  network_test.cc
)
target_link_libraries(control_test PRIVATE gaitlab_control gaitlab_robots GTest::gtest_main)
# Lets allocation_counter.cc count malloc calls made from our own code (Eigen included).
target_link_options(control_test PRIVATE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
gtest_discover_tests(control_test)
