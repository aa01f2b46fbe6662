# Fuzz targets: one LLVMFuzzerTestOneInput per reader (tests/fuzz/fuzz_target.h). With
# -DGAITLAB_FUZZ=ON (clang; scripts/fuzz builds build-fuzz/) each is a libFuzzer program; in the
# normal build each gets fuzz_replay.cc's main and a ctest run over its seed corpus and a fixed
# number of deterministic mutations, so that scripts/test stays self-contained.
# name | libraries | runs in ctest | seed corpus folders (relative to the source folder)
set(fuzz_corpus ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus)
function(gaitlab_fuzz_target name libraries runs)
  add_executable(fuzz_${name} ${name}_fuzz.cc)
  target_link_libraries(fuzz_${name} PRIVATE ${libraries})
  set(corpus ${ARGN})
  list(TRANSFORM corpus PREPEND ${CMAKE_SOURCE_DIR}/)
  if(GAITLAB_FUZZ)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  else()
    target_sources(fuzz_${name} PRIVATE fuzz_replay.cc)
    # From the source folder: the trajectory seeds name their robot file relative to it.
    add_test(NAME fuzz_${name} COMMAND fuzz_${name} -runs=${runs} ${corpus}
             WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  endif()
  # What scripts/fuzz starts from.
  string(REPLACE ";" " " corpus_text "${corpus}")
  file(APPEND ${CMAKE_BINARY_DIR}/fuzz_targets.txt "fuzz_${name} ${corpus_text}\n")
endfunction()

file(WRITE ${CMAKE_BINARY_DIR}/fuzz_targets.txt "")
gaitlab_fuzz_target(robot_loader "gaitlab_physics;gaitlab_robots" 20000
                    robots/models tests/data tests/data/bad tests/fuzz/corpus/robot)
gaitlab_fuzz_target(engine_step "gaitlab_physics;gaitlab_robots" 300
                    robots/models tests/data tests/fuzz/corpus/robot)
gaitlab_fuzz_target(controller_file gaitlab_control 500
                    evolution/pilots/seed1-stepper.controller.toml tests/fuzz/corpus/controller)
gaitlab_fuzz_target(evolution_config gaitlab_evolution 20000 evolution/configs)
gaitlab_fuzz_target(checkpoint gaitlab_evolution 20000 tests/fuzz/corpus/checkpoint)
gaitlab_fuzz_target(trajectory gaitlab_trajectory 20000 tests/fuzz/corpus/trajectory)
