# Unit tests of the report layer: synthetic output folders, no simulation.
faultbench_add_test(report_test TIER unit SOURCES report_test.cpp LIBS faultbench::report)
