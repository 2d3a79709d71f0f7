# A controller repository that gates its controller from GoogleTest: the
# plugin of ../cpp_plugin, a parameterised test over the shipped default
# suite with faultbench::testing's GoogleTest matchers. Builds from a copy of
# controllers/examples/ anywhere, with CMAKE_PREFIX_PATH pointing at an
# installed faultbench. The ten lines a repository needs are marked.
cmake_minimum_required(VERSION 3.25)
project(gtest_gate LANGUAGES CXX)
find_package(faultbench 0.1 REQUIRED)                                    # 1
find_package(GTest REQUIRED)                                             # 2
enable_testing()                                                         # 3
# One golden folder for the repository (the plugin's own gate tests use it too).
set(GOLDEN_DIR "${CMAKE_CURRENT_SOURCE_DIR}/golden" CACHE PATH "golden folder")
add_subdirectory(../cpp_plugin cpp_plugin)  # the repository's controller
add_executable(gate_test gate_test.cpp)                                  # 4
target_link_libraries(gate_test PRIVATE faultbench::testing GTest::gmock GTest::gtest_main)  # 5
target_compile_definitions(gate_test PRIVATE                             # 6
  MY_PLUGIN="$<TARGET_FILE:cpp_impedance>" MY_GOLDEN="${GOLDEN_DIR}")  # 7
add_dependencies(gate_test cpp_impedance)
include(GoogleTest)                                                      # 8
gtest_discover_tests(gate_test DISCOVERY_TIMEOUT 60                      # 9
  PROPERTIES LABELS "faultbench;gtest" TIMEOUT 900)                      # 10
