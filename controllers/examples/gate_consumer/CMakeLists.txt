# A controller repository's view of faultbench: find_package(faultbench),
# build a controller plugin, and gate it with faultbench_add_gate_tests().
# ci/consumer-check builds this against an installed faultbench to prove the
# package works; a real repository would commit its blessed goldens.
cmake_minimum_required(VERSION 3.25)
project(faultbench_gate_consumer LANGUAGES CXX)
find_package(faultbench 0.1 REQUIRED)
enable_testing()

add_subdirectory(../energy_aware_plugin plugin)

set(FB_CONSUMER_GOLDEN "${CMAKE_BINARY_DIR}/golden" CACHE PATH "golden folder")
faultbench_add_gate_tests(CONTROLLER faultbench_energy_aware_plugin
                          GOLDEN ${FB_CONSUMER_GOLDEN}
                          CASES nominal broken_shaft)
