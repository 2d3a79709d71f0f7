# faultbench::plugin_sdk — what a controller plugin needs and nothing else:
# the C ABI header (faultbench/sdk/controller_abi.h, C99), the header-only
# C++17 layer over it (faultbench/sdk/plugin.h) and the compile options for
# bit-identical results (faultbench::determinism: -ffp-contract=off).
# Installed under include/faultbench-sdk, so that its include path exposes
# no other faultbench header; pkg-config: faultbench-plugin-sdk.
add_library(faultbench_plugin_sdk INTERFACE)
add_library(faultbench::plugin_sdk ALIAS faultbench_plugin_sdk)
set_target_properties(faultbench_plugin_sdk PROPERTIES EXPORT_NAME plugin_sdk)
target_include_directories(faultbench_plugin_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/faultbench-sdk>)
target_link_libraries(faultbench_plugin_sdk INTERFACE faultbench::determinism)

# faultbench::controllers — the three controllers of the paper, the shared
# energy tank, the strict JSON parameter layer, the registry, and the C ABI
# plugin loader. Depends only on faultbench::model (state, robot model, reference,
# Controller interface); never on Bullet.
faultbench_add_library(controllers
  SOURCES
    src/param_schema.cpp
    src/spatial_spring.cpp
    src/torque_rate_saturation.cpp
    src/energy_tank.cpp
    src/controller_fault.cpp
    src/controller_params.cpp
    src/cartesian_impedance.cpp
    src/hybrid_force_impedance.cpp
    src/energy_aware_impedance.cpp
    src/controller_registry.cpp
    src/plugin_loader.cpp
  PUBLIC faultbench::model faultbench::plugin_sdk
  PRIVATE ${CMAKE_DL_LIBS})

if(FAULTBENCH_BUILD_TESTS)
  # The example plugin exposes energy_aware_impedance through the C ABI; the
  # plugin test checks that its torques are bit-identical to the linked one.
  add_subdirectory(test/energy_aware_plugin)
  add_subdirectory(test)
endif()
