# faultbench::testing — runs a case x controller through the faultbench
# program and returns the typed result (gate_run.h), plus header-only
# adapters for GoogleTest (gtest.h) and Catch2 v2 (catch2.h), which the
# consumer links itself. Sits beside cli on top of gate; links no simulation.
faultbench_add_library(testing
  SOURCES src/gate_run.cpp
  PUBLIC faultbench::gate)
# The program a test runs by default: the faultbench program of the same
# build or installed package (exported as $<TARGET_FILE:faultbench::cli>).
target_compile_definitions(faultbench_testing INTERFACE
  $<BUILD_INTERFACE:FAULTBENCH_TESTING_CLI="$<TARGET_FILE:faultbench>">
  $<INSTALL_INTERFACE:FAULTBENCH_TESTING_CLI="$<TARGET_FILE:faultbench::cli>">)

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()
