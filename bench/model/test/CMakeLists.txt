faultbench_add_test(robot_description_test TIER unit SOURCES robot_description_test.cpp
  LIBS faultbench::model)
faultbench_add_test(kdl_fused_pass_test TIER unit SOURCES kdl_fused_pass_test.cpp
  LIBS faultbench::model)
