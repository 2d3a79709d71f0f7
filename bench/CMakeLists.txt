# faultbench::core — the library: world, model, sensing, trace and (later)
# task, runner, metrics, safety, golden comparison and report.
add_library(faultbench_core
  src/error.cpp
  src/reference.cpp
)
add_library(faultbench::core ALIAS faultbench_core)
target_compile_features(faultbench_core PUBLIC cxx_std_20)
target_include_directories(faultbench_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(faultbench_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE faultbench_warnings)
