# Tests of the fault library: case-file validation, schema agreement, the
# registry, the injectors against a real cell, and the timeline.
faultbench_add_test(case_file_test SOURCES case_file_test.cpp LIBS faultbench::faults)
faultbench_add_test(schema_test SOURCES schema_test.cpp LIBS faultbench::faults)
faultbench_add_test(registry_test SOURCES registry_test.cpp LIBS faultbench::faults)
faultbench_add_test(fault_injector_test SOURCES fault_injector_test.cpp LIBS faultbench::faults)
faultbench_add_test(timeline_test SOURCES timeline_test.cpp LIBS faultbench::faults)
