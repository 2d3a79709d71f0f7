# Tests of faultbench::controllers. Oracles are computed another way: by hand,
# by finite differences, or by an independent closed form.
set(FB_CTL_TEST_LIBS faultbench::controllers)

faultbench_add_test(param_schema_test SOURCES param_schema_test.cpp LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(spatial_spring_test SOURCES spatial_spring_test.cpp LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(energy_tank_test SOURCES energy_tank_test.cpp LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(energy_aware_impedance_test SOURCES energy_aware_impedance_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(cartesian_impedance_test SOURCES cartesian_impedance_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})
faultbench_add_test(hybrid_force_impedance_test SOURCES hybrid_force_impedance_test.cpp
                    LIBS ${FB_CTL_TEST_LIBS})
