# Genomes, the evolution algorithms, fitness, parallel evaluation, checkpoints, runs.
add_library(gaitlab_evolution
  checkpoint.cc
  config.cc
  episode.cc
  evaluator.cc
  fitness.cc
  openai_es.cc
  optimizer.cc
  run.cc
  run_folder.cc
  run_inputs.cc
  run_progress.cc
  score.cc
  sep_cmaes.cc
  simple_evolution.cc
  start_genome.cc
)
target_link_libraries(gaitlab_evolution
  PUBLIC gaitlab_control gaitlab_physics gaitlab_util
  PRIVATE tomlplusplus::tomlplusplus)

if(GAITLAB_MPI)
  add_subdirectory(mpi)
endif()
