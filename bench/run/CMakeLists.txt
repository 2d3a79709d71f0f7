# faultbench::run — one run of a case with a controller (runner) and the
# suite of runs, each in its own child process, judged by the gate; each run
# also writes its plot file (faultbench::report) beside its trace; shard
# selection and the merge of shards' output folders (shard.h).
faultbench_add_library(run
  SOURCES
    src/runner.cpp
    src/suite.cpp
    src/sandbox.cpp
    src/shard.cpp
    src/merge.cpp
  PUBLIC faultbench::task faultbench::gate
  PRIVATE faultbench::report PkgConfig::SECCOMP)

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()
