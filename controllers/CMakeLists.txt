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
  PUBLIC faultbench::model
  PRIVATE ${CMAKE_DL_LIBS})

if(FAULTBENCH_BUILD_TESTS)
  # The example plugin exposes energy_aware_impedance through the C ABI; the
  # plugin test checks that its torques are bit-identical to the linked one.
  add_subdirectory(examples/energy_aware_plugin)
  add_subdirectory(test)
endif()
