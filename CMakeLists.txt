cmake_minimum_required(VERSION 3.25)
project(faultbench VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Deterministic physics test bench for robot force controllers")

option(FAULTBENCH_BUILD_TESTS "Build the unit and physics tests" ON)
option(FAULTBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FAULTBENCH_WERROR "Treat compiler warnings as errors" OFF)
# The physics and end-to-end test programs, and what only they use (the
# mutant plugins of the mutation test). The sanitizer job (`asan` preset)
# turns them off and runs the unit tier.
option(FAULTBENCH_BUILD_INTEGRATION_TESTS "Build the physics and end-to-end test programs" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/CompilerFlags.cmake)
include(cmake/FaultbenchLibrary.cmake)

if(FAULTBENCH_BUILD_TESTS)
  enable_testing()
  include(cmake/FaultbenchTesting.cmake)
endif()

# Tests read fixtures from the source tree. Programs in this build tree find
# the data (URDF, cases, ISO table, goldens) through this marker file at the
# root of the build folder (see faultbench/common/data_paths.h); no source
# path is compiled into a library or the installed program.
set(FAULTBENCH_SOURCE_DIR "${PROJECT_SOURCE_DIR}")
file(WRITE "${PROJECT_BINARY_DIR}/faultbench-source-root.txt" "${PROJECT_SOURCE_DIR}\n")

add_subdirectory(bench)
add_subdirectory(controllers)
add_subdirectory(faults)
if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(integration)
  # The layer rule (cmake/CheckLayers.cmake) on the whole tree, and on a
  # fixture with one upward include, which it must reject.
  add_test(NAME layers COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
           -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
  set(fb_layer_fixture "${PROJECT_BINARY_DIR}/layer_fixture")
  file(WRITE "${fb_layer_fixture}/bench/gate/src/upward.cpp"
       "#include \"faultbench/gate/safety.h\"\n#include \"faultbench/sim/world.h\"\n")
  add_test(NAME layers_rejects_an_upward_include
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${fb_layer_fixture} -DMIN_FILES=1
                   -P ${PROJECT_SOURCE_DIR}/cmake/CheckLayers.cmake)
  set_tests_properties(layers PROPERTIES LABELS unit TIMEOUT 60)
  set_tests_properties(layers_rejects_an_upward_include PROPERTIES LABELS unit TIMEOUT 60
    PASS_REGULAR_EXPRESSION "bench/gate/src/upward.cpp: #include \"faultbench/sim/world.h\": layer 'gate' may include only: gate;common")
endif()

include(cmake/Install.cmake)
