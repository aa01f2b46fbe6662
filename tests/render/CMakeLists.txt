add_executable(render_test render_test.cc)
target_link_libraries(render_test PRIVATE gaitlab_viz gaitlab_physics gaitlab_test_support
                      GTest::gtest_main)
target_compile_definitions(render_test PRIVATE GAITLAB_RENDER="$<TARGET_FILE:render>"
                                               GAITLAB_SIMULATE="$<TARGET_FILE:simulate>")
add_dependencies(render_test render simulate)
gtest_discover_tests(render_test DISCOVERY_TIMEOUT 60)
