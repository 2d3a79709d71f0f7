# Tests of the core. Tests that cross-check Bullet itself link it directly.
faultbench_add_test(robot_description_test SOURCES robot_description_test.cpp
  LIBS faultbench::core)
faultbench_add_test(kdl_model_test SOURCES kdl_model_test.cpp
  LIBS faultbench::core PkgConfig::BULLET)
faultbench_add_test(physics_world_test SOURCES physics_world_test.cpp
  LIBS faultbench::core)
faultbench_add_test(world_test SOURCES world_test.cpp LIBS faultbench::core)
faultbench_add_test(trace_test SOURCES trace_test.cpp LIBS faultbench::core)
