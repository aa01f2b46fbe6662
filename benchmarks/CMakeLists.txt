# Micro-benchmarks (Google Benchmark) and bench-physics.
add_executable(control_bench control_bench.cc)
target_link_libraries(control_bench PRIVATE gaitlab_control gaitlab_robots benchmark::benchmark)
target_compile_definitions(control_bench PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(evolution_bench evolution_bench.cc)
target_link_libraries(evolution_bench PRIVATE gaitlab_evolution gaitlab_physics CLI11::CLI11)
target_compile_definitions(evolution_bench PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
