# faultbench_add_gate_tests(CONTROLLER <plugin target or .so path> GOLDEN <dir>
#                           [CASES <name or file>...] [PREFIX <test name prefix>]
#                           [TIMEOUT <seconds>] [LABELS <label>...])
# Adds one CTest test per case that runs `faultbench run` for the controller
# against the goldens in GOLDEN and fails on any verdict but pass. CASES
# defaults to the shipped default suite (faults/cases/default_suite.txt, the
# list faultbench's DefaultCaseFiles() reads). Bless the goldens once with
# `faultbench bless --case <case> --controller <plugin .so> --golden <dir>`
# and commit them.
# Each test:
#   - has a CTest TIMEOUT (default 900 s; the bench's own per-run limit,
#     --run-timeout, is 300 s);
#   - carries the LABELS "faultbench" and "gate" plus those given (select
#     them with `ctest -L gate`);
#   - runs with GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA (faultbench sets it
#     itself too; the same libm code path on every machine);
#   - writes into its own folder <build>/faultbench/<PREFIX><case>/ (so
#     `ctest -j` never shares one): summary.json, the run's folder, the
#     report and the JUnit file junit.xml, whose path is also the test's
#     FAULTBENCH_JUNIT property (e.g. for a CI's test-report upload).
function(faultbench_add_gate_tests)
  cmake_parse_arguments(ARG "" "CONTROLLER;GOLDEN;PREFIX;TIMEOUT" "CASES;LABELS" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "faultbench_add_gate_tests: unknown arguments: ${ARG_UNPARSED_ARGUMENTS} "
                        "(allowed: CONTROLLER, GOLDEN, CASES, PREFIX, TIMEOUT, LABELS)")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 900)
  endif()
  if(NOT ARG_TIMEOUT MATCHES "^[1-9][0-9]*$")
    message(FATAL_ERROR "faultbench_add_gate_tests: TIMEOUT '${ARG_TIMEOUT}' must be a whole "
                        "number of seconds > 0")
  endif()
  if(NOT ARG_CONTROLLER OR NOT ARG_GOLDEN)
    message(FATAL_ERROR "faultbench_add_gate_tests: CONTROLLER and GOLDEN are required")
  endif()
  if(NOT ARG_CASES)
    if(NOT FAULTBENCH_DEFAULT_SUITE_FILE OR NOT EXISTS "${FAULTBENCH_DEFAULT_SUITE_FILE}")
      message(FATAL_ERROR "faultbench_add_gate_tests: the default suite's case list "
                          "FAULTBENCH_DEFAULT_SUITE_FILE = '${FAULTBENCH_DEFAULT_SUITE_FILE}' "
                          "does not exist; pass CASES")
    endif()
    file(STRINGS "${FAULTBENCH_DEFAULT_SUITE_FILE}" lines)
    foreach(line IN LISTS lines)
      if(line STREQUAL "" OR line MATCHES "^#")
        continue()
      endif()
      if(NOT line MATCHES "^[a-z0-9_]+$")
        message(FATAL_ERROR "${FAULTBENCH_DEFAULT_SUITE_FILE}: \"${line}\": a case name is "
                            "[a-z0-9_]+ (one per line; # starts a comment line)")
      endif()
      list(APPEND ARG_CASES "${line}")
    endforeach()
  endif()
  if(NOT ARG_PREFIX)
    set(ARG_PREFIX "faultbench.")
  endif()
  if(TARGET ${ARG_CONTROLLER})
    set(controller "$<TARGET_FILE:${ARG_CONTROLLER}>")
  else()
    set(controller "${ARG_CONTROLLER}")
  endif()
  set(labels faultbench gate ${ARG_LABELS})
  foreach(case IN LISTS ARG_CASES)
    get_filename_component(name "${case}" NAME_WE)
    set(out "${CMAKE_CURRENT_BINARY_DIR}/faultbench/${ARG_PREFIX}${name}")
    add_test(NAME ${ARG_PREFIX}${name}
             COMMAND faultbench::cli run --case ${case} --controller ${controller}
                     --golden ${ARG_GOLDEN} --out ${out})
    set_tests_properties(${ARG_PREFIX}${name} PROPERTIES
      TIMEOUT ${ARG_TIMEOUT}
      LABELS "${labels}"
      ENVIRONMENT "GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA"
      FAULTBENCH_JUNIT "${out}/junit.xml")
  endforeach()
endfunction()
