# A controller repository whose controller is written in plain C99: it links
# only faultbench::plugin_sdk (the ABI header and -ffp-contract=off) and gates
# the plugin with faultbench_add_gate_tests(). Builds from a copy of this
# folder anywhere, with CMAKE_PREFIX_PATH pointing at an installed faultbench
# (ci/consumer-check does exactly that).
cmake_minimum_required(VERSION 3.25)
project(c_impedance_plugin LANGUAGES C CXX)
find_package(faultbench 0.1 REQUIRED)
enable_testing()

add_library(c_impedance MODULE plugin.c)
target_link_libraries(c_impedance PRIVATE faultbench::plugin_sdk)
set_target_properties(c_impedance PROPERTIES
  C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF
  C_VISIBILITY_PRESET hidden)
target_compile_options(c_impedance PRIVATE -Wall -Wextra -pedantic -Werror)

# Goldens: bless once with
#   faultbench bless --case nominal --case broken_shaft --controller <libc_impedance.so> --golden golden
# and commit golden/ (ci/consumer-check blesses into the build folder).
set(GOLDEN_DIR "${CMAKE_CURRENT_SOURCE_DIR}/golden" CACHE PATH "golden folder")
faultbench_add_gate_tests(CONTROLLER c_impedance GOLDEN ${GOLDEN_DIR}
                          CASES nominal broken_shaft LABELS c_plugin)
