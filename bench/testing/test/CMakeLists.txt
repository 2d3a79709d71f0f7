# The adapters against the real program: a failing and a passing run through
# RunGate, the GoogleTest matchers' verdicts and messages on them.
faultbench_add_test(testing_adapter_test TIER e2e SOURCES testing_adapter_test.cpp
  LIBS faultbench::testing GTest::gmock TIMEOUT 300)
add_dependencies(testing_adapter_test faultbench)
