add_executable(apps_test simulate_test.cc)
target_link_libraries(apps_test PRIVATE gaitlab_physics gaitlab_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(apps_test PRIVATE GAITLAB_SIMULATE="$<TARGET_FILE:simulate>")
add_dependencies(apps_test simulate)
gtest_discover_tests(apps_test DISCOVERY_TIMEOUT 60)
