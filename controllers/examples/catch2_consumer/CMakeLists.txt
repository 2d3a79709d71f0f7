# A controller repository that gates its controller from Catch2 (v2, as
# Debian ships it): the plugin of ../cpp_plugin, one test case generating the
# shipped default suite, faultbench::testing's Catch2 matchers. Builds from a
# copy of controllers/examples/ anywhere, with CMAKE_PREFIX_PATH pointing at
# an installed faultbench. The ten lines a repository needs are marked.
cmake_minimum_required(VERSION 3.25)
project(catch2_gate LANGUAGES CXX)
find_package(faultbench 0.1 REQUIRED)                                    # 1
find_package(Catch2 2 REQUIRED)                                          # 2
enable_testing()                                                         # 3
# One golden folder for the repository (the plugin's own gate tests use it too).
set(GOLDEN_DIR "${CMAKE_CURRENT_SOURCE_DIR}/golden" CACHE PATH "golden folder")
add_subdirectory(../cpp_plugin cpp_plugin)  # the repository's controller
add_executable(gate_test gate_test.cpp)                                  # 4
target_link_libraries(gate_test PRIVATE faultbench::testing Catch2::Catch2)  # 5
target_compile_definitions(gate_test PRIVATE                             # 6
  MY_PLUGIN="$<TARGET_FILE:cpp_impedance>" MY_GOLDEN="${GOLDEN_DIR}")  # 7
add_dependencies(gate_test cpp_impedance)
add_test(NAME catch2_gate COMMAND gate_test)                             # 8
set_tests_properties(catch2_gate PROPERTIES                              # 9
  LABELS "faultbench;catch2" TIMEOUT 900)                                # 10
