# Tests of the core. Tests that cross-check Bullet itself link it directly.
faultbench_add_test(robot_description_test SOURCES robot_description_test.cpp
  LIBS faultbench::core)
faultbench_add_test(kdl_model_test SOURCES kdl_model_test.cpp
  LIBS faultbench::core PkgConfig::BULLET)
faultbench_add_test(physics_world_test SOURCES physics_world_test.cpp
  LIBS faultbench::core)
faultbench_add_test(world_test SOURCES world_test.cpp LIBS faultbench::core)
faultbench_add_test(trace_test SOURCES trace_test.cpp LIBS faultbench::core)
faultbench_add_test(run_loop_test SOURCES run_loop_test.cpp LIBS faultbench::core)
faultbench_add_test(cli_test SOURCES cli_test.cpp LIBS)
target_compile_definitions(cli_test PRIVATE FAULTBENCH_CLI="$<TARGET_FILE:faultbench>")
add_dependencies(cli_test faultbench)
faultbench_add_test(suite_acceptance_test SOURCES suite_acceptance_test.cpp
  LIBS faultbench::core faultbench::controllers faultbench::faults TIMEOUT 900)
faultbench_add_test(golden_test SOURCES golden_test.cpp LIBS faultbench::core)
faultbench_add_test(safety_test SOURCES safety_test.cpp LIBS faultbench::core)
faultbench_add_test(junit_test SOURCES junit_test.cpp LIBS faultbench::core)
faultbench_add_test(gate_test SOURCES gate_test.cpp LIBS nlohmann_json::nlohmann_json TIMEOUT 900)
target_compile_definitions(gate_test PRIVATE FAULTBENCH_CLI="$<TARGET_FILE:faultbench>"
  FAULTBENCH_NAN_PLUGIN="$<TARGET_FILE:fb_test_plugin_nan_torque>"
  FAULTBENCH_WRONG_ABI_PLUGIN="$<TARGET_FILE:fb_test_plugin_wrong_abi>")
add_dependencies(gate_test faultbench fb_test_plugin_nan_torque fb_test_plugin_wrong_abi)
