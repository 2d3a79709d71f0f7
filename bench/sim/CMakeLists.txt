# faultbench::sim — the Bullet world (robot, static and kinematic bodies,
# contacts with explicit stiffness and damping), the bench world (gravity
# compensation, friction, sensing), the work-cell objects, the 1 kHz run loop
# with the torque reflex, and the demo.
faultbench_add_library(sim
  SOURCES
    src/demo.cpp
    src/physics_world.cpp
    src/run_loop.cpp
    src/work_cell.cpp
    src/world.cpp
  PUBLIC faultbench::model
  PRIVATE PkgConfig::BULLET)

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()
