# faultbench::gate — judging a finished run: the ISO/TS 15066 table and the
# safety checks, the verdict, golden files and their comparison, JUnit.
# Reads traces and plain records only; never links Bullet or the simulation.
faultbench_add_library(gate
  SOURCES
    src/golden.cpp
    src/junit.cpp
    src/run_result.cpp
    src/run_metrics.cpp
    src/safety.cpp
    src/task_outcome.cpp
    src/determinism.cpp
  PUBLIC faultbench::common)

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()
