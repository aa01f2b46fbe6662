# Self-contained HTML reports and gnuplot plots (gaitlab_report_html: used by evolve and by
# bench-physics), and what evolve shows of its work (gaitlab_evolve_report: the fitness plot,
# the movie of the best controller and the run's report.html).
add_library(gaitlab_report_html html.cc gnuplot.cc)
target_link_libraries(gaitlab_report_html PRIVATE gaitlab_util)

add_library(gaitlab_evolve_report evolve_report.cc)
target_link_libraries(gaitlab_evolve_report PUBLIC gaitlab_evolution gaitlab_report_html
                      PRIVATE gaitlab_viz gaitlab_util Threads::Threads)
