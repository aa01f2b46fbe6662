add_executable(bench_test bench_physics_test.cc reference_test.cc scenarios_test.cc)
target_link_libraries(bench_test PRIVATE gaitlab_scenarios gaitlab_control gaitlab_physics gaitlab_test_support
                      gaitlab_engine_bounds nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(bench_test PRIVATE GAITLAB_BENCH_PHYSICS="$<TARGET_FILE:bench-physics>")
add_dependencies(bench_test bench-physics)
gtest_discover_tests(bench_test DISCOVERY_TIMEOUT 60)

# optimizer_bench, run as a program (it links pagmo; the test does not).
add_executable(optimizer_bench_test optimizer_bench_test.cc)
target_link_libraries(optimizer_bench_test PRIVATE gaitlab_evolution gaitlab_test_support
                      GTest::gtest_main)
target_compile_definitions(optimizer_bench_test
                           PRIVATE GAITLAB_OPTIMIZER_BENCH="$<TARGET_FILE:optimizer_bench>")
add_dependencies(optimizer_bench_test optimizer_bench)
gtest_discover_tests(optimizer_bench_test DISCOVERY_TIMEOUT 60)
