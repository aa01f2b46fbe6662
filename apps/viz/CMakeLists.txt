# Trajectory files (written by simulate, read by render): no drawing, no Cairo.
add_library(gaitlab_trajectory trajectory.cc)
target_link_libraries(gaitlab_trajectory PUBLIC gaitlab_physics_core gaitlab_robots)

# Drawing frames with Cairo, encoding them with ffmpeg, movies of episodes (gaitlab_viz).
add_library(gaitlab_viz encoder.cc frame.cc movie.cc)
target_link_libraries(gaitlab_viz PUBLIC gaitlab_trajectory gaitlab_control PkgConfig::CAIRO
                      PRIVATE gaitlab_physics PkgConfig::FONTCONFIG)
