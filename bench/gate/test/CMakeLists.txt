# Unit tests of the gate: they link no simulation and no Bullet.
faultbench_add_test(golden_test TIER unit SOURCES golden_test.cpp LIBS faultbench::gate)
faultbench_add_test(safety_test TIER unit SOURCES safety_test.cpp LIBS faultbench::gate)
faultbench_add_test(junit_test TIER unit SOURCES junit_test.cpp LIBS faultbench::gate)
faultbench_add_test(run_result_test TIER unit SOURCES run_result_test.cpp LIBS faultbench::gate)
faultbench_add_test(task_outcome_test TIER unit SOURCES task_outcome_test.cpp LIBS faultbench::gate)
faultbench_add_test(determinism_test TIER unit SOURCES determinism_test.cpp LIBS faultbench::gate)
