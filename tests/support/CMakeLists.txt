add_library(gaitlab_test_support subprocess.cc)
