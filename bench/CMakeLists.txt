# faultbench::core — the library: robot description, KDL model, Bullet world,
# sensing, trace, run loop; later task, runner, metrics, safety, golden
# comparison and report. The CLI in cli/ is a thin main over it.
add_library(faultbench_core
  src/demo.cpp
  src/error.cpp
  src/fault.cpp
  src/format.cpp
  src/golden.cpp
  src/junit.cpp
  src/kdl_model.cpp
  src/physics_world.cpp
  src/reference.cpp
  src/robot_description.cpp
  src/run_loop.cpp
  src/runner.cpp
  src/safety.cpp
  src/scenario.cpp
  src/sha256.cpp
  src/suite.cpp
  src/trace.cpp
  src/unscrew_task.cpp
  src/unscrewing_cell.cpp
  src/work_cell.cpp
  src/world.cpp
)
add_library(faultbench::core ALIAS faultbench_core)
set_target_properties(faultbench_core PROPERTIES EXPORT_NAME core)
target_compile_features(faultbench_core PUBLIC cxx_std_20)
target_include_directories(faultbench_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(faultbench_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::BULLET faultbench_urdfdom faultbench_kdl faultbench_warnings)
target_compile_definitions(faultbench_core PRIVATE
  FAULTBENCH_DATA_DIR="${PROJECT_SOURCE_DIR}")

# The command-line tool: a thin main over the library.
add_executable(faultbench cli/main.cpp)
set_target_properties(faultbench PROPERTIES EXPORT_NAME cli)
target_link_libraries(faultbench PRIVATE faultbench::core faultbench::controllers faultbench::faults
                      CLI11::CLI11 faultbench_warnings)
# Provenance written into golden files and summaries.
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                OUTPUT_VARIABLE FAULTBENCH_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT FAULTBENCH_GIT_COMMIT)
  set(FAULTBENCH_GIT_COMMIT "unknown")
endif()
target_compile_definitions(faultbench PRIVATE
  FAULTBENCH_VERSION="${PROJECT_VERSION}"
  FAULTBENCH_GIT_COMMIT="${FAULTBENCH_GIT_COMMIT}"
  FAULTBENCH_BULLET_VERSION="${BULLET_VERSION}"
  FAULTBENCH_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()

if(FAULTBENCH_BUILD_BENCHMARKS)
  add_executable(control_tick_benchmark benchmark/control_tick_benchmark.cpp)
  target_link_libraries(control_tick_benchmark PRIVATE faultbench::core benchmark::benchmark
                        faultbench_warnings)
endif()
