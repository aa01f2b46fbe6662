# Small utilities every layer may use (below robots/ in the dependency order).
add_library(gaitlab_util atomic_file.cc)
