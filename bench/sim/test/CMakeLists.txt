faultbench_add_test(physics_world_test TIER physics SOURCES physics_world_test.cpp
  LIBS faultbench::sim)
