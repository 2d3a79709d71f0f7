# One helper registers every GoogleTest program with CTest.
include(GoogleTest)

# faultbench_add_test(<name> SOURCES <files...> LIBS <targets...>)
# Builds <name> from the sources, links GoogleTest's main and the given
# libraries, and registers each TEST with CTest through gtest_discover_tests.
function(faultbench_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main faultbench_warnings)
  target_compile_definitions(${name} PRIVATE
    FAULTBENCH_SOURCE_DIR="${FAULTBENCH_SOURCE_DIR}")
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT ${ARG_TIMEOUT})
endfunction()
