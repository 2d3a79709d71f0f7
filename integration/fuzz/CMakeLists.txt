# Fuzz targets of the two parsers that read files a pull request can change:
# case files (ParseScenario) and goldens (ParseGolden). Each target source
# defines LLVMFuzzerTestOneInput and is built twice:
#   fuzz_<target>            with mutation_driver.cpp, any compiler: CTest
#                            runs the committed corpus and FAULTBENCH_FUZZ_MUTANTS
#                            seeded mutants (tier unit; under the sanitizers in
#                            ci/sanitize);
#   libfuzzer_<target>       with clang's libFuzzer (-DFAULTBENCH_FUZZ=ON and
#                            CMAKE_CXX_COMPILER=clang++), CTest runs
#                            -runs=FAULTBENCH_FUZZ_RUNS from the corpus.
# regression/<target>/ holds every input that broke a parser (issue 10); each
# is its own CTest test, fuzz_regression_<target>_<file>, so a finding shows by
# name.
set(FAULTBENCH_FUZZ_MUTANTS 2000 CACHE STRING "seeded mutants per fuzz target in ctest")
# 2,000 libFuzzer runs of the golden target took 54 s here (ASan + UBSan, 2 cores
# at load 10): 20,000 would not fit a CI job.
set(FAULTBENCH_FUZZ_RUNS 2000 CACHE STRING "libFuzzer -runs per target in ctest")
option(FAULTBENCH_FUZZ "build libFuzzer targets (needs clang)" OFF)

set(FB_FUZZ_TARGETS case_parser golden_parser)
set(FB_FUZZ_LIBS_case_parser faultbench::faults)
set(FB_FUZZ_LIBS_golden_parser faultbench::gate)
set(FB_FUZZ_DIR_case_parser case)
set(FB_FUZZ_DIR_golden_parser golden)

foreach(target IN LISTS FB_FUZZ_TARGETS)
  set(dir ${FB_FUZZ_DIR_${target}})
  add_executable(fuzz_${target} ${target}_fuzz.cpp mutation_driver.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ${FB_FUZZ_LIBS_${target}} faultbench_warnings)
  add_test(NAME fuzz_${target}_mutants
    COMMAND fuzz_${target} --mutants ${FAULTBENCH_FUZZ_MUTANTS} --seed 10
            ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${dir})
  set_tests_properties(fuzz_${target}_mutants PROPERTIES LABELS unit TIMEOUT 300)
  file(GLOB regressions CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regression/${dir}/*)
  foreach(input IN LISTS regressions)
    get_filename_component(name ${input} NAME_WE)
    add_test(NAME fuzz_regression_${target}_${name} COMMAND fuzz_${target} ${input})
    set_tests_properties(fuzz_regression_${target}_${name} PROPERTIES LABELS unit TIMEOUT 60)
  endforeach()
  if(FAULTBENCH_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      message(FATAL_ERROR "FAULTBENCH_FUZZ needs clang (CMAKE_CXX_COMPILER=clang++)")
    endif()
    add_executable(libfuzzer_${target} ${target}_fuzz.cpp)
    target_compile_options(libfuzzer_${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(libfuzzer_${target} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(libfuzzer_${target} PRIVATE ${FB_FUZZ_LIBS_${target}})
    # libFuzzer adds what it finds to its first corpus folder: a build-tree
    # one, so the committed corpus changes only by review.
    set(work ${CMAKE_CURRENT_BINARY_DIR}/libfuzzer_corpus_${target})
    file(MAKE_DIRECTORY ${work})
    add_test(NAME libfuzzer_${target}
      COMMAND libfuzzer_${target} -runs=${FAULTBENCH_FUZZ_RUNS} -seed=10 -max_len=16384
              -rss_limit_mb=4096 ${work} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${dir}
              ${CMAKE_CURRENT_SOURCE_DIR}/regression/${dir})
    set_tests_properties(libfuzzer_${target} PROPERTIES LABELS unit TIMEOUT 600)
  endif()
endforeach()
