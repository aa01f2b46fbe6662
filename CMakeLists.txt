cmake_minimum_required(VERSION 3.25)
project(gaitlab VERSION 0.1 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

option(GAITLAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(GAITLAB_SANITIZE)
  # GCC 12 warns falsely of maybe-uninitialized values inside libstdc++ (std::regex,
  # std::function) once the sanitizers instrument it; the Release build keeps the warning.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer
                      -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

option(GAITLAB_FUZZ "Build tests/fuzz as libFuzzer targets (clang; see scripts/fuzz)" OFF)
if(GAITLAB_FUZZ)
  # Coverage for libFuzzer in every library; the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(box2d REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
# Bullet: the float64 build (see physics/bullet/bullet_backend.cc for why).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
# MuJoCo: Debian's libmujoco-dev 2.2.2. Its CMake config (mujoco::mujoco) names
# /usr/include/libqhull_r/, which that package does not install, so CMake refuses the target:
# the library and header are found directly.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
add_library(gaitlab_mujoco_engine INTERFACE)
target_link_libraries(gaitlab_mujoco_engine INTERFACE ${MUJOCO_LIBRARY})
target_include_directories(gaitlab_mujoco_engine SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)  # render draws its frames with it
pkg_check_modules(FONTCONFIG REQUIRED IMPORTED_TARGET fontconfig)  # and frees its font caches
pkg_check_modules(SDL2 REQUIRED IMPORTED_TARGET sdl2)  # play's window
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # the programs write JSON with it, the tests read it
# xgboost (libxgboost-dev), for learning/xgboost_fit.cc alone: fitted Q-iteration's trees. Found
# by hand: Debian's xgboost-config.cmake names the xgboost program, which another package ships.
find_library(XGBOOST_LIBRARY xgboost REQUIRED)
find_path(XGBOOST_INCLUDE_DIR xgboost/c_api.h REQUIRED)
add_library(gaitlab_xgboost INTERFACE)
target_link_libraries(gaitlab_xgboost INTERFACE ${XGBOOST_LIBRARY})
target_include_directories(gaitlab_xgboost SYSTEM INTERFACE ${XGBOOST_INCLUDE_DIR})
# MPI: `mpirun -np N evolve` spreads one evolution over N processes (evolution/mpi/). Without
# an MPI the option is off and evolve is the single-process program.
# Only MPI's C interface is used (from C++: the project enables no C), without its deprecated
# C++ bindings.
set(MPI_CXX_SKIP_MPICXX TRUE)
find_package(MPI COMPONENTS CXX QUIET)
option(GAITLAB_MPI "Build evolve for mpirun (evolution/mpi/); needs MPI (libopenmpi-dev)"
       ${MPI_CXX_FOUND})
if(GAITLAB_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "GAITLAB_MPI is ON but no MPI was found (Debian: libopenmpi-dev)")
endif()
find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec)  # the MPI tests and benchmark run it

include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(util)
add_subdirectory(robots)
add_subdirectory(physics)
add_subdirectory(control)
add_subdirectory(evolution)
add_subdirectory(learning)
add_subdirectory(search)

add_subdirectory(apps)
add_subdirectory(benchmarks)
# The Python module (python/CMakeLists.txt says why not in the sanitizer and fuzzing builds).
if(NOT GAITLAB_SANITIZE AND NOT GAITLAB_FUZZ)
  add_subdirectory(python)
endif()

enable_testing()
add_subdirectory(tests)
