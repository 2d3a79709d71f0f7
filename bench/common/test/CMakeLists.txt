faultbench_add_test(trace_test TIER unit SOURCES trace_test.cpp LIBS faultbench::common)
faultbench_add_test(strict_json_test TIER unit SOURCES strict_json_test.cpp LIBS faultbench::common)
