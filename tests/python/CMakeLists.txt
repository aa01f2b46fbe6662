# The Python module's tests, run by Debian's python3 with pytest (python3-pytest), the module
# found through PYTHONPATH=BUILD/python. Only where the module is built (not in the sanitizer
# and fuzzing builds: python/CMakeLists.txt says why). One ctest per test file.
add_executable(python_rollout rollout.cc)
target_link_libraries(python_rollout PRIVATE gaitlab_control gaitlab_learning gaitlab_physics)

set(python_env
    PYTHONPATH=${CMAKE_BINARY_DIR}/python
    GAITLAB_ROLLOUT=$<TARGET_FILE:python_rollout>
    GAITLAB_BUILD_DIR=${CMAKE_BINARY_DIR}
    MPLBACKEND=Agg
    PYTHONDONTWRITEBYTECODE=1)
foreach(name env vector_env results examples)
  add_test(NAME python_${name}
           COMMAND ${GAITLAB_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/test_${name}.py
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(python_${name} PROPERTIES ENVIRONMENT "${python_env}" LABELS python)
endforeach()
