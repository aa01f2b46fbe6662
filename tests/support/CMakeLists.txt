add_library(gaitlab_test_support subprocess.cc)

# Counts heap allocations (replaces operator new for the whole test program, and wraps malloc,
# calloc and realloc for our own code, Eigen's aligned_malloc included): link it only into
# tests that check "no allocation" promises.
add_library(gaitlab_allocation_counter OBJECT allocation_counter.cc)
target_link_options(gaitlab_allocation_counter INTERFACE
  -Wl,--wrap=malloc -Wl,--wrap=calloc -Wl,--wrap=realloc)
