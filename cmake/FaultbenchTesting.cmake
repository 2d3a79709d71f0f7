# One helper registers every GoogleTest program with CTest.
include(GoogleTest)

# Test tiers (CTest labels). Every test has exactly one:
#   unit     no physics world; the whole tier runs in well under a minute
#            (`ctest --preset fast`)
#   physics  runs the Bullet world (closed loops, faults in a cell, suite
#            acceptance)
#   e2e      runs the faultbench program end to end
set(FAULTBENCH_TEST_TIERS unit physics e2e)

# faultbench_add_test(<name> TIER <unit|physics|e2e> SOURCES <files...>
#                     LIBS <targets...> [TIMEOUT <s>])
# Builds <name> from the sources, links GoogleTest's main and the given
# libraries, and registers each TEST with CTest through gtest_discover_tests,
# labelled with its tier. FAULTBENCH_SOURCE_DIR is the source tree (tests
# read the shipped data and fixtures from it). Every test sees test_support/
# on its include path ("scratch_dir.h": the one way a test gets a temporary
# folder).
function(faultbench_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;TIER" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_TIER IN_LIST FAULTBENCH_TEST_TIERS)
    message(FATAL_ERROR "faultbench_add_test(${name}): TIER must be one of "
                        "${FAULTBENCH_TEST_TIERS}, got '${ARG_TIER}'")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main faultbench_warnings)
  target_include_directories(${name} PRIVATE "${PROJECT_SOURCE_DIR}/test_support")
  target_compile_definitions(${name} PRIVATE
    FAULTBENCH_SOURCE_DIR="${FAULTBENCH_SOURCE_DIR}")
  if(NOT ARG_TIMEOUT)
    if(ARG_TIER STREQUAL "unit")
      set(ARG_TIMEOUT 60)
    else()
      set(ARG_TIMEOUT 600)
    endif()
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${ARG_TIMEOUT} LABELS ${ARG_TIER})
endfunction()
