cmake_minimum_required(VERSION 3.25)
project(faultbench VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Deterministic physics test bench for robot force controllers")

option(FAULTBENCH_BUILD_TESTS "Build the unit and physics tests" ON)
option(FAULTBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(FAULTBENCH_WERROR "Treat compiler warnings as errors" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/CompilerFlags.cmake)

if(FAULTBENCH_BUILD_TESTS)
  enable_testing()
  include(cmake/FaultbenchTesting.cmake)
endif()

# Source and data locations that tests and the CLI resolve at run time.
set(FAULTBENCH_SOURCE_DIR "${PROJECT_SOURCE_DIR}")

add_subdirectory(bench)
add_subdirectory(controllers)
add_subdirectory(faults)

include(cmake/Install.cmake)
