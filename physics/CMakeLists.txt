# Engine-neutral physics: the interface, the stepping loop, the probes (gaitlab_physics_core),
# then one library per engine, then the registry that ties them together (gaitlab_physics).
add_library(gaitlab_physics_core
  backend.cc
  engine_limits.cc
  engine_messages.cc
  engine_rules.cc
  foot_anchoring.cc
  geometry.cc
  probes.cc
  settings.cc
  simulation.cc
  state.cc
  terrain.cc
)
target_link_libraries(gaitlab_physics_core PUBLIC gaitlab_robots gaitlab_util)

add_subdirectory(box2d)
add_subdirectory(ode)
add_subdirectory(bullet)
add_subdirectory(mujoco)

add_library(gaitlab_physics physics_table.cc registry.cc world.cc)
target_link_libraries(gaitlab_physics PUBLIC gaitlab_physics_core PRIVATE gaitlab_box2d gaitlab_ode gaitlab_bullet gaitlab_mujoco)
