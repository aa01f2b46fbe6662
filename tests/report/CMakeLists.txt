# The report pages: the HTML library, evolve's plots/movie/report.html, bench-physics --report,
# and both pages opened in headless Chromium (which must be installed: scripts/setup does it).
add_executable(report_test report_test.cc)
target_link_libraries(report_test PRIVATE gaitlab_report_html gaitlab_test_support
                      PkgConfig::CAIRO GTest::gtest_main)
target_compile_definitions(report_test PRIVATE GAITLAB_EVOLVE="$<TARGET_FILE:evolve>"
                                               GAITLAB_BENCH_PHYSICS="$<TARGET_FILE:bench-physics>")
add_dependencies(report_test evolve bench-physics)
gtest_discover_tests(report_test DISCOVERY_TIMEOUT 60)
