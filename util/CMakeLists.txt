# Small utilities every layer may use (below robots/ in the dependency order): errors, atomic
# writes, bounded reads, interrupts, number formatting, hashing, TOML reading, settings and their schemas,
# the gradient step (SGD, Adam) of every network trained by gradient (Q-learners, imitation).
add_library(gaitlab_util atomic_file.cc bytes.cc csv_log.cc format.cc framed_bytes.cc gradient_step.cc
                        interrupt.cc random.cc read_file.cc schema.cc thread_pool.cc toml_table.cc
                        value.cc)
target_link_libraries(gaitlab_util PUBLIC tomlplusplus::tomlplusplus Threads::Threads)
