# faultbench::faults — the fault injectors, their registry, the case-file
# loader and the timeline printer. Depends on the core only.
add_library(faultbench_faults
  src/bit_slip.cpp
  src/broken_shaft.cpp
  src/builtin_faults.cpp
  src/case_file.cpp
  src/fault_params.cpp
  src/human_push.cpp
  src/json_fields.cpp
  src/lateral_slip.cpp
  src/stripped_head.cpp
  src/timeline.cpp
)
add_library(faultbench::faults ALIAS faultbench_faults)
set_target_properties(faultbench_faults PROPERTIES EXPORT_NAME faults)
target_compile_features(faultbench_faults PUBLIC cxx_std_20)
target_include_directories(faultbench_faults PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(faultbench_faults
  PUBLIC faultbench::core nlohmann_json::nlohmann_json
  PRIVATE faultbench_warnings)
# DefaultCaseFiles() resolves the shipped cases in the source tree.
target_compile_definitions(faultbench_faults PRIVATE)

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()
