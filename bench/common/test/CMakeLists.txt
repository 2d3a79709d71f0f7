faultbench_add_test(trace_test TIER unit SOURCES trace_test.cpp LIBS faultbench::common)
