# The shared command-line policy, then one thin main() per program.
add_library(gaitlab_cli cli.cc)
target_link_libraries(gaitlab_cli PUBLIC gaitlab_physics CLI11::CLI11)

add_subdirectory(viz)  # gaitlab_trajectory, gaitlab_viz
add_subdirectory(report)  # gaitlab_report_html, gaitlab_evolve_report

add_executable(simulate simulate.cc)
target_link_libraries(simulate PRIVATE gaitlab_cli gaitlab_control gaitlab_trajectory
                      nlohmann_json::nlohmann_json)

add_executable(evolve evolve.cc)
target_link_libraries(evolve PRIVATE gaitlab_cli gaitlab_evolution gaitlab_evolve_report
                      gaitlab_viz)
if(GAITLAB_MPI)
  target_link_libraries(evolve PRIVATE gaitlab_evolution_mpi)
endif()

add_executable(render render.cc)
target_link_libraries(render PRIVATE gaitlab_cli gaitlab_viz)

add_executable(evaluate evaluate.cc)
target_link_libraries(evaluate PRIVATE gaitlab_cli gaitlab_evolution nlohmann_json::nlohmann_json)

add_executable(robustness robustness.cc)
target_link_libraries(robustness PRIVATE gaitlab_cli gaitlab_control gaitlab_evolution gaitlab_util
                      gaitlab_report_html nlohmann_json::nlohmann_json)

add_executable(learn learn.cc)
target_link_libraries(learn PRIVATE gaitlab_cli gaitlab_learning)

add_executable(search search.cc)
target_link_libraries(search PRIVATE gaitlab_cli gaitlab_search)

# play: a live window (SDL2), frames drawn as render draws them.
add_executable(play play.cc)
target_link_libraries(play PRIVATE gaitlab_cli gaitlab_viz PkgConfig::SDL2)
