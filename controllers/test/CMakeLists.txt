# Tests of faultbench::controllers. Oracles are computed another way: by hand,
# by finite differences, or by an independent closed form.
set(FB_CTL_TEST_LIBS faultbench::controllers)

faultbench_add_test(param_schema_test TIER unit SOURCES param_schema_test.cpp LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(spatial_spring_test TIER unit SOURCES spatial_spring_test.cpp LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(energy_tank_test TIER unit SOURCES energy_tank_test.cpp LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(energy_aware_impedance_test TIER unit SOURCES energy_aware_impedance_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(cartesian_impedance_test TIER unit SOURCES cartesian_impedance_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(hybrid_force_impedance_test TIER unit SOURCES hybrid_force_impedance_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(controller_registry_test TIER unit SOURCES controller_registry_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(torque_rate_saturation_test TIER unit SOURCES torque_rate_saturation_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})

# Broken plugins for the loader's error paths, hostile ones for the run
# sandbox, misbehaving ones for the suite's process handling, and one with
# bad promise declarations: one C99 source, one build per mode.
set(FB_TEST_PLUGINS missing_symbol 1 wrong_abi 2 create_fails 3 nan_torque 4
    opens_socket 5 writes_outside 6 allocates 7 spin_forever 8 exit_zero 9 loud 10
    bad_promises 11 aborts 12)
set(FB_TEST_PLUGIN_DEFINITIONS "")
set(FB_TEST_PLUGIN_TARGETS "")
while(FB_TEST_PLUGINS)
  list(POP_FRONT FB_TEST_PLUGINS plugin mode)
  add_library(fb_test_plugin_${plugin} MODULE plugins/test_plugin.c)
  target_compile_definitions(fb_test_plugin_${plugin} PRIVATE FB_TEST_PLUGIN_MODE=${mode})
  target_compile_options(fb_test_plugin_${plugin} PRIVATE -Wall -Wextra -Wpedantic
                         $<$<BOOL:${FAULTBENCH_WERROR}>:-Werror>)
  # Only the SDK, as a plugin from another repository builds.
  target_link_libraries(fb_test_plugin_${plugin} PRIVATE faultbench::plugin_sdk m)
  set_target_properties(fb_test_plugin_${plugin} PROPERTIES
    C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF C_VISIBILITY_PRESET hidden)
  list(APPEND FB_TEST_PLUGIN_TARGETS fb_test_plugin_${plugin})
  string(TOUPPER ${plugin} upper)
  list(APPEND FB_TEST_PLUGIN_DEFINITIONS
       FB_TEST_PLUGIN_${upper}="$<TARGET_FILE:fb_test_plugin_${plugin}>")
endwhile()

faultbench_add_test(plugin_loader_test TIER unit SOURCES plugin_loader_test.cpp LIBS ${FB_CTL_TEST_LIBS})
# The loader is internal to faultbench::controllers (its header is in src/).
target_include_directories(plugin_loader_test PRIVATE ${PROJECT_SOURCE_DIR}/controllers/src)
target_compile_definitions(plugin_loader_test PRIVATE
  ${FB_TEST_PLUGIN_DEFINITIONS}
  FB_ENERGY_AWARE_PLUGIN="$<TARGET_FILE:faultbench_energy_aware_plugin>")
add_dependencies(plugin_loader_test faultbench_energy_aware_plugin ${FB_TEST_PLUGIN_TARGETS})

faultbench_add_test(controller_allocation_test TIER unit SOURCES controller_allocation_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})
# The test replaces operator new/delete with malloc/free on purpose.
target_compile_options(controller_allocation_test PRIVATE -Wno-mismatched-new-delete)

if(FAULTBENCH_BUILD_INTEGRATION_TESTS)
  # Mutants of the example plugin for the gate's mutation test
  # (integration/e2e/mutation_test.cpp): one MODULE per FB_MUTANT_* switch.
  set(FB_CONTROLLERS_DIR "${PROJECT_SOURCE_DIR}/controllers")
  set(FB_MUTANTS stiffness_x110 stiffness_x200 damping_flip damping_zero lambda_one tank_bypass
      inert noise force_windup)
  # The unmutated sources once (position-independent, hidden like the plugin).
  add_library(fb_mutant_common OBJECT
    ${FB_CONTROLLERS_DIR}/src/spatial_spring.cpp
    ${FB_CONTROLLERS_DIR}/src/torque_rate_saturation.cpp
    ${FB_CONTROLLERS_DIR}/src/energy_tank.cpp
    ${FB_CONTROLLERS_DIR}/src/controller_fault.cpp
    ${FB_CONTROLLERS_DIR}/src/controller_params.cpp
    ${FB_CONTROLLERS_DIR}/src/param_schema.cpp)
  target_compile_features(fb_mutant_common PRIVATE cxx_std_20)
  target_include_directories(fb_mutant_common PRIVATE ${FB_CONTROLLERS_DIR}/include)
  target_link_libraries(fb_mutant_common PRIVATE faultbench::model faultbench::plugin_sdk)
  set_target_properties(fb_mutant_common PROPERTIES POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  foreach(mutant IN LISTS FB_MUTANTS)
    string(TOUPPER ${mutant} upper)
    add_library(fb_mutant_${mutant} MODULE
      mutants/mutant_plugin.cpp
      ${FB_CONTROLLERS_DIR}/src/energy_aware_impedance.cpp
      $<TARGET_OBJECTS:fb_mutant_common>)
    target_compile_definitions(fb_mutant_${mutant} PRIVATE FB_MUTANT_${upper})
    target_compile_features(fb_mutant_${mutant} PRIVATE cxx_std_20)
    target_include_directories(fb_mutant_${mutant} PRIVATE ${FB_CONTROLLERS_DIR}/include)
    target_link_libraries(fb_mutant_${mutant} PRIVATE faultbench::model faultbench::plugin_sdk)
    set_target_properties(fb_mutant_${mutant} PROPERTIES
      PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  endforeach()
endif()
