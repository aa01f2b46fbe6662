# Micro-benchmarks (Google Benchmark) and bench-physics.
add_executable(control_bench control_bench.cc)
target_link_libraries(control_bench PRIVATE gaitlab_control gaitlab_robots benchmark::benchmark)
target_compile_definitions(control_bench PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# learning_bench: the tree Q policies' cost per control step, the model tree's per learning step.
add_executable(learning_bench learning_bench.cc)
target_link_libraries(learning_bench PRIVATE gaitlab_learning gaitlab_robots benchmark::benchmark)
target_compile_definitions(learning_bench PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(evolution_bench evolution_bench.cc)
target_link_libraries(evolution_bench PRIVATE gaitlab_evolution gaitlab_physics gaitlab_cli)
target_compile_definitions(evolution_bench PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# optimizer_bench: gaitlab's optimizers against pagmo2's cmaes and xnes (benchmarks/OPTIMIZERS.md);
# the one target that links pagmo.
find_package(pagmo REQUIRED)
add_executable(optimizer_bench optimizer_bench.cc)
target_link_libraries(optimizer_bench PRIVATE gaitlab_evolution gaitlab_cli Pagmo::pagmo)
# pagmo's algorithms hold Eigen matrices that libpagmo (built without sanitizers) allocates with
# plain malloc and this program's inlined destructors free. Under AddressSanitizer Eigen stops
# trusting glibc's malloc alignment and frees with its own aligned allocator, which reads before
# such blocks (heap-buffer-overflow). glibc's malloc is 16-byte aligned on x86-64, all Eigen
# wants without AVX (Debian's pagmo is built so), so say so in every build.
target_compile_definitions(optimizer_bench PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)

# bench-physics: the artefact study. The scenarios are a library shared with tests/bench; the
# bare engine loops of the throughput scenario come from the registry (physics/bare_loop.h).
add_library(gaitlab_scenarios scenarios.cc reference.cc report.cc)
target_link_libraries(gaitlab_scenarios PUBLIC gaitlab_control gaitlab_physics PRIVATE gaitlab_util
                      nlohmann_json::nlohmann_json
                      gaitlab_report_html)
target_compile_definitions(gaitlab_scenarios PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# bench-physics --report: the HTML page, with the apps' report library (benchmarks sit beside
# apps in the dependency order).
add_library(gaitlab_bench_report html_report.cc)
target_link_libraries(gaitlab_bench_report PUBLIC gaitlab_scenarios PRIVATE gaitlab_report_html)

add_executable(bench-physics bench_physics.cc)
target_link_libraries(bench-physics PRIVATE gaitlab_scenarios gaitlab_bench_report gaitlab_cli
                      gaitlab_util)

# bullet_study: the Bullet backend's option studies (foot skating, the anchor's rows, speed),
# printed as tables; the humanoid runs are shared with tests/physics/bullet_test.cc.
add_library(gaitlab_bullet_humanoid bullet_humanoid.cc)
target_link_libraries(gaitlab_bullet_humanoid PUBLIC gaitlab_bullet gaitlab_physics_core gaitlab_robots)
target_compile_definitions(gaitlab_bullet_humanoid PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(bullet_study bullet_study.cc)
target_link_libraries(bullet_study PRIVATE gaitlab_bullet_humanoid gaitlab_cli)

# slip_study: where in a stance a controller's feet slide (evaluate's foot slip by phase, load and
# direction), per engine.
add_executable(slip_study slip_study.cc)
target_link_libraries(slip_study PRIVATE gaitlab_control gaitlab_physics gaitlab_cli)

# mpi_exchange_bench (run under mpirun -np 2): the cost of one exchange of mpirun evolve;
# benchmarks/mpi_scaling times whole generations at several N (evolution/README.md).
if(GAITLAB_MPI)
  add_executable(mpi_exchange_bench mpi_exchange_bench.cc)
  target_link_libraries(mpi_exchange_bench PRIVATE gaitlab_evolution_mpi CLI11::CLI11 MPI::MPI_CXX)
endif()

# switch_study: a controller switched in at seeded moments of another's episode and back (a jump
# taking over from a walk): how often it jumps, how often the walk walks on, per engine.
add_executable(switch_study switch_study.cc)
target_link_libraries(switch_study PRIVATE gaitlab_control gaitlab_physics gaitlab_cli
                      nlohmann_json::nlohmann_json)

# search_study: the step cycle search's replay against restore, per engine: cost per node at
# each depth and restore's drift from the exact world (search/README.md).
add_executable(search_study search_study.cc)
target_link_libraries(search_study PRIVATE gaitlab_search gaitlab_cli)
