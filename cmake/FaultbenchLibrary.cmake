# faultbench_add_library(<name> SOURCES <files...> [PUBLIC <targets...>] [PRIVATE <targets...>])
#
# One library of faultbench: target faultbench_<name>, alias and export name
# faultbench::<name>, public headers in the calling folder's include/ (as
# faultbench/<name>/*.h), C++20, the determinism flags that every consumer
# needs (faultbench::determinism, exported), and the project's warnings
# (build tree only). Dependencies between faultbench libraries go in PUBLIC
# when a public header includes the other's headers, else PRIVATE.
function(faultbench_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target faultbench_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(faultbench::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  target_compile_features(${target} PUBLIC cxx_std_20)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target}
    PUBLIC faultbench::determinism ${ARG_PUBLIC}
    PRIVATE ${ARG_PRIVATE} $<BUILD_INTERFACE:faultbench_warnings>)
  set_property(GLOBAL APPEND PROPERTY FAULTBENCH_LIBRARIES ${target})
endfunction()
