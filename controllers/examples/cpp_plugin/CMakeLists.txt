# A controller repository whose controller is a C++ class on the plugin SDK
# (faultbench/sdk/plugin.h). It links faultbench::plugin_sdk and its own
# choices (Eigen, nlohmann-json) and gates the plugin with
# faultbench_add_gate_tests(). Builds from a copy of this folder anywhere,
# with CMAKE_PREFIX_PATH pointing at an installed faultbench.
cmake_minimum_required(VERSION 3.25)
project(cpp_impedance_plugin LANGUAGES CXX)
if(NOT TARGET faultbench::plugin_sdk)
  find_package(faultbench 0.1 REQUIRED)
endif()
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
enable_testing()

add_library(cpp_impedance MODULE plugin.cpp)
target_compile_features(cpp_impedance PRIVATE cxx_std_17)
target_link_libraries(cpp_impedance PRIVATE faultbench::plugin_sdk Eigen3::Eigen
                                            nlohmann_json::nlohmann_json)
set_target_properties(cpp_impedance PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(cpp_impedance PRIVATE -Wall -Wextra -Wpedantic -Werror)

set(GOLDEN_DIR "${CMAKE_CURRENT_SOURCE_DIR}/golden" CACHE PATH "golden folder")
faultbench_add_gate_tests(CONTROLLER cpp_impedance GOLDEN ${GOLDEN_DIR}
                          CASES nominal broken_shaft LABELS cpp_plugin)
