# (being written)

# Bullet-only tests (options, conventions against Bullet's own, the foot-skating study, speed).
add_executable(bullet_test bullet_test.cc)
target_link_libraries(bullet_test PRIVATE gaitlab_physics gaitlab_bullet gaitlab_test_support
                      GTest::gtest_main)
gtest_discover_tests(bullet_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
