add_executable(evolution_test
  checkpoint_test.cc
  config_test.cc
  curriculum_test.cc
  evaluator_test.cc
  es_optimizers_test.cc
  evolve_test.cc
  fitness_test.cc
  optimizer_test.cc
  score_test.cc
  start_genome_test.cc
  stride_test.cc
)
target_link_libraries(evolution_test PRIVATE gaitlab_evolution gaitlab_physics GTest::gtest_main)
# The program tests run the real `evolve` binary.
target_compile_definitions(evolution_test PRIVATE GAITLAB_EVOLVE="$<TARGET_FILE:evolve>")
add_dependencies(evolution_test evolve)
gtest_discover_tests(evolution_test DISCOVERY_TIMEOUT 60)

# mpirun -np N evolve, end to end (skipped in a build without MPI).
add_executable(mpi_evolve_test mpi_evolve_test.cc)
target_link_libraries(mpi_evolve_test PRIVATE gaitlab_test_support GTest::gtest_main)
target_compile_definitions(mpi_evolve_test PRIVATE GAITLAB_EVOLVE="$<TARGET_FILE:evolve>"
                                                   GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
if(GAITLAB_MPI)
  target_compile_definitions(mpi_evolve_test PRIVATE GAITLAB_MPIRUN="${MPIEXEC_PROGRAM}")
endif()
add_dependencies(mpi_evolve_test evolve)
gtest_discover_tests(mpi_evolve_test DISCOVERY_TIMEOUT 60)

# scripts/campaign, run on this build's programs (the registry gives the engines to expect).
add_executable(campaign_test campaign_test.cc)
target_link_libraries(campaign_test PRIVATE gaitlab_physics gaitlab_test_support
                      nlohmann_json::nlohmann_json GTest::gtest_main)
target_compile_definitions(campaign_test PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                 GAITLAB_BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(campaign_test evolve evaluate simulate bench-physics)
gtest_discover_tests(campaign_test DISCOVERY_TIMEOUT 60)
