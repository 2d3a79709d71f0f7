# faultbench::controllers — the three controllers of the paper, the shared
# energy tank, the strict JSON parameter layer, the registry, and the C ABI
# plugin loader. Depends only on faultbench::core's public headers; never on
# Bullet.
add_library(faultbench_controllers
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
)
add_library(faultbench::controllers ALIAS faultbench_controllers)
set_target_properties(faultbench_controllers PROPERTIES EXPORT_NAME controllers)
target_compile_features(faultbench_controllers PUBLIC cxx_std_20)
target_include_directories(faultbench_controllers PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(faultbench_controllers
  PUBLIC faultbench::core
  PRIVATE faultbench_warnings ${CMAKE_DL_LIBS})

if(FAULTBENCH_BUILD_TESTS)
  # The example plugin exposes energy_aware_impedance through the C ABI; the
  # plugin test checks that its torques are bit-identical to the linked one.
  add_subdirectory(examples/energy_aware_plugin)
  add_subdirectory(test)
endif()
