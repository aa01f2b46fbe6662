include(GoogleTest)
# Tests find their scene files through this.
add_compile_definitions(GAITLAB_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_subdirectory(support)
add_subdirectory(robots)
add_subdirectory(physics)
add_subdirectory(control)
add_subdirectory(evolution)
add_subdirectory(learning)
add_subdirectory(search)
add_subdirectory(bench)
add_subdirectory(apps)
add_subdirectory(render)
add_subdirectory(report)
add_subdirectory(fuzz)
if(TARGET gaitlab_core)
  add_subdirectory(python)  # the Python module's tests
endif()
