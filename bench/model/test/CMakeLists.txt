faultbench_add_test(robot_description_test TIER unit SOURCES robot_description_test.cpp
  LIBS faultbench::model)
