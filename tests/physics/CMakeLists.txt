# physics_test: the conformance suite (one set of physical checks run on every registered
# backend; ctest shows Backends/Conformance.NAME/BACKEND) and the physics unit tests.
add_executable(physics_test
  conformance_test.cc
  engine_rules_test.cc
  explosion_test.cc
  foot_anchoring_test.cc
  input_limits_test.cc
  probes_test.cc
  terrain_test.cc
  world_test.cc
)
target_link_libraries(physics_test PRIVATE gaitlab_physics gaitlab_robots gaitlab_allocation_counter
                      gaitlab_engine_bounds gaitlab_test_support GTest::gtest_main)
# The humanoid stability-limit test runs many 10 s episodes; discovery itself is quick.
gtest_discover_tests(physics_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# ODE-only tests (the Plane2D correction, hinge signs, the quickstep seed guard, threads).
add_executable(ode_test ode_test.cc)
target_link_libraries(ode_test PRIVATE gaitlab_physics gaitlab_ode GTest::gtest_main)
gtest_discover_tests(ode_test)

# Bullet-only tests (options, conventions against Bullet's own, the causes of the foot skating);
# the humanoid runs are shared with benchmarks/bullet_study.
add_executable(bullet_test bullet_test.cc)
target_link_libraries(bullet_test PRIVATE gaitlab_physics gaitlab_bullet gaitlab_bullet_humanoid
                      gaitlab_test_support GTest::gtest_main)
gtest_discover_tests(bullet_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Box2D-only tests (what Box2D would assert on, the polygon skin).
add_executable(box2d_test box2d_test.cc)
target_link_libraries(box2d_test PRIVATE gaitlab_physics gaitlab_robots GTest::gtest_main)
gtest_discover_tests(box2d_test)

# MuJoCo-only tests (its kinematic tree, the restitution mapping, warnings as errors, anchors).
add_executable(mujoco_test mujoco_test.cc)
target_link_libraries(mujoco_test PRIVATE gaitlab_physics gaitlab_mujoco gaitlab_mujoco_engine
                      gaitlab_test_support GTest::gtest_main)
gtest_discover_tests(mujoco_test)
