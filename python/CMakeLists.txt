# The Python module gaitlab: a package in BUILD/python/gaitlab (the Python files copied there,
# beside the C++ extension gaitlab/_core), importable with PYTHONPATH=BUILD/python.
#
# Built with Debian's python3 and its numpy (GAITLAB_PYTHON_EXECUTABLE, /usr/bin/python3 by
# default), not whichever python3 comes first on the PATH: the module is a binary built for one
# interpreter. Not built in the sanitizer and fuzzing builds: an extension instrumented with
# ASan needs libasan preloaded into python3, and what it would check is the C++ code the
# other tests check there already.
set(GAITLAB_PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The python3 the module is built for")
set(Python_EXECUTABLE ${GAITLAB_PYTHON_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)

# The libraries linked into the extension (a shared object) need position-independent code.
foreach(lib gaitlab_util gaitlab_robots gaitlab_physics_core gaitlab_physics gaitlab_box2d
            gaitlab_ode gaitlab_bullet gaitlab_mujoco gaitlab_control gaitlab_evolution
            gaitlab_learning gaitlab_trajectory gaitlab_viz)
  set_property(TARGET ${lib} PROPERTY POSITION_INDEPENDENT_CODE ON)
endforeach()

# The environment in C++, without Python: the bindings, the binding benchmark's C++ loop and
# the tests use the same code.
add_library(gaitlab_python_env env.cc frame_rgb.cc)
set_property(TARGET gaitlab_python_env PROPERTY POSITION_INDEPENDENT_CODE ON)
target_link_libraries(gaitlab_python_env PUBLIC gaitlab_control gaitlab_learning gaitlab_physics
                      gaitlab_viz)

set(package_dir ${CMAKE_BINARY_DIR}/python/gaitlab)
# NO_EXTRAS: no link-time optimisation of the extension alone; the libraries it links are not
# built for LTO, so it would optimise module.cc only, and its link warned of serial LTRANS jobs.
pybind11_add_module(gaitlab_core NO_EXTRAS module.cc)
set_target_properties(gaitlab_core PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(gaitlab_core PRIVATE gaitlab_python_env gaitlab_evolution gaitlab_learning
                      gaitlab_trajectory)
target_compile_definitions(gaitlab_core PRIVATE GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The package's Python files, copied on every build (a changed file is copied again).
file(GLOB package_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gaitlab/*.py)
set(package_copies)
foreach(src ${package_sources})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${package_dir}/${name} DEPENDS ${src}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${package_dir}/${name})
  list(APPEND package_copies ${package_dir}/${name})
endforeach()
add_custom_target(gaitlab_python_package ALL DEPENDS ${package_copies})
add_dependencies(gaitlab_core gaitlab_python_package)
