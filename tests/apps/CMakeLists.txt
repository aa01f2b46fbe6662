add_executable(apps_test simulate_test.cc)
target_link_libraries(apps_test PRIVATE gaitlab_physics gaitlab_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(apps_test PRIVATE GAITLAB_SIMULATE="$<TARGET_FILE:simulate>")
add_dependencies(apps_test simulate)
gtest_discover_tests(apps_test DISCOVERY_TIMEOUT 60)

# The robustness program, run as a user runs it.
add_executable(robustness_test robustness_test.cc)
target_link_libraries(robustness_test PRIVATE gaitlab_control gaitlab_physics gaitlab_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(robustness_test PRIVATE GAITLAB_ROBUSTNESS="$<TARGET_FILE:robustness>")
add_dependencies(robustness_test robustness)
gtest_discover_tests(robustness_test DISCOVERY_TIMEOUT 60)

# The evaluate program, run as a user runs it.
add_executable(evaluate_test evaluate_test.cc)
target_link_libraries(evaluate_test PRIVATE gaitlab_evolution gaitlab_physics gaitlab_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(evaluate_test PRIVATE GAITLAB_EVALUATE="$<TARGET_FILE:evaluate>")
add_dependencies(evaluate_test evaluate)
gtest_discover_tests(evaluate_test DISCOVERY_TIMEOUT 60)

# The learn program, run as a user runs it (its policy file run by simulate).
add_executable(learn_test learn_test.cc)
target_link_libraries(learn_test PRIVATE gaitlab_learning gaitlab_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(learn_test PRIVATE GAITLAB_LEARN="$<TARGET_FILE:learn>"
                                              GAITLAB_SIMULATE="$<TARGET_FILE:simulate>")
add_dependencies(learn_test learn simulate)
gtest_discover_tests(learn_test DISCOVERY_TIMEOUT 60)

# The play program in Xvfb, its keys pressed by xdotool.
add_executable(play_test play_test.cc)
target_link_libraries(play_test PRIVATE gaitlab_test_support PkgConfig::CAIRO GTest::gtest_main)
target_compile_definitions(play_test PRIVATE GAITLAB_PLAY="$<TARGET_FILE:play>")
add_dependencies(play_test play)
gtest_discover_tests(play_test DISCOVERY_TIMEOUT 60)

# The search program, run as a user runs it (its imitated controller run by simulate).
add_executable(search_program_test search_test.cc)
target_link_libraries(search_program_test PRIVATE gaitlab_test_support nlohmann_json::nlohmann_json
                      GTest::gtest_main)
target_compile_definitions(search_program_test PRIVATE GAITLAB_SEARCH="$<TARGET_FILE:search>"
                                                       GAITLAB_SIMULATE="$<TARGET_FILE:simulate>")
add_dependencies(search_program_test search simulate)
gtest_discover_tests(search_program_test DISCOVERY_TIMEOUT 60)
