# The bench, one library per layer (see "Architecture" in bench/README.md).
# Each layer links only the layers below it; the CMake targets enforce that
# (a layer sees only the headers of the libraries it links), and
# cmake/CheckLayers.cmake checks every #include against the same table.
add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(sim)
add_subdirectory(task)
add_subdirectory(gate)
add_subdirectory(report)
add_subdirectory(run)

# faultbench::core: every bench layer, for programs that use the whole bench.
add_library(faultbench_core INTERFACE)
add_library(faultbench::core ALIAS faultbench_core)
set_target_properties(faultbench_core PROPERTIES EXPORT_NAME core)
target_link_libraries(faultbench_core INTERFACE faultbench::run)

add_subdirectory(cli)
add_subdirectory(testing)

if(FAULTBENCH_BUILD_BENCHMARKS)
  add_executable(control_tick_benchmark benchmark/control_tick_benchmark.cpp)
  target_link_libraries(control_tick_benchmark PRIVATE faultbench::sim faultbench::controllers
                        benchmark::benchmark
                        faultbench_warnings)
endif()
