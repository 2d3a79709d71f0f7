# Unit tests of the suite's process bookkeeping (no simulation is run).
faultbench_add_test(run_end_test TIER unit SOURCES run_end_test.cpp LIBS faultbench::run)
