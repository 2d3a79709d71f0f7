# Test plugin: energy_aware_impedance exposed through the C ABI
# (controllers/sdk/include/faultbench/sdk/controller_abi.h). It compiles the
# SAME source files as the built-in controller, so with the same compiler and
# flags its torques are bit-identical to the linked-in one (the plugin test
# checks this with exact equality); the mutation test builds its mutants
# from the same sources. This is how a plugin is built from faultbench's
# built-in controllers; it needs the source tree's controllers/ folder. The
# examples for other repositories (controllers/examples/) need only the
# installed package.
cmake_minimum_required(VERSION 3.25)
project(faultbench_energy_aware_plugin LANGUAGES CXX)

if(NOT TARGET faultbench::model)
  find_package(faultbench REQUIRED)
  add_compile_options(-ffp-contract=off)
endif()

set(FB_CONTROLLERS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../..")
add_library(faultbench_energy_aware_plugin MODULE
  plugin.cpp
  ${FB_CONTROLLERS_DIR}/src/energy_aware_impedance.cpp
  ${FB_CONTROLLERS_DIR}/src/spatial_spring.cpp
  ${FB_CONTROLLERS_DIR}/src/torque_rate_saturation.cpp
  ${FB_CONTROLLERS_DIR}/src/energy_tank.cpp
  ${FB_CONTROLLERS_DIR}/src/controller_fault.cpp
  ${FB_CONTROLLERS_DIR}/src/controller_params.cpp
  ${FB_CONTROLLERS_DIR}/src/param_schema.cpp
)
target_compile_features(faultbench_energy_aware_plugin PRIVATE cxx_std_20)
target_include_directories(faultbench_energy_aware_plugin PRIVATE ${FB_CONTROLLERS_DIR}/include)
target_link_libraries(faultbench_energy_aware_plugin PRIVATE faultbench::model
                                                             faultbench::plugin_sdk)
# Only the fb_controller_* functions are exported.
set_target_properties(faultbench_energy_aware_plugin PROPERTIES
  PREFIX "lib"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
