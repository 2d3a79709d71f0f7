# Install and export, so that another project (a controller's own repository)
# can find_package(faultbench): the libraries, headers, the `faultbench`
# program (faultbench::cli), its data under share/faultbench (laid out like
# the source tree, which DataRoot() finds), and faultbench_add_gate_tests().
include(CMakePackageConfigHelpers)

get_property(FB_LIBRARIES GLOBAL PROPERTY FAULTBENCH_LIBRARIES)
install(TARGETS ${FB_LIBRARIES} faultbench_core faultbench_determinism faultbench_plugin_sdk faultbench
        EXPORT faultbenchTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# Headers. The rule: a library's include/ holds exactly the headers a
# consumer of the package needs, i.e. those that declare what a consumer
# calls, implements or catches (the Controller interface, the plugin ABI and
# its export macro, models, registries, case loader, runner, gate) and those
# that an installed header includes; all of include/ is installed. A header
# that only its own library's sources (and tests) include lives in that
# library's src/ and is never installed. Decisions made per header:
#   controllers/plugin_loader.h   internal (src/): plugins are reached through
#                                 the registry's ".so" names
#   controllers/controller_params.h internal (src/): the controllers' shared
#                                 parameter tables
#   controllers/abi_convert.h     public: plugin_export.h, which a plugin's own
#                                 source expands, includes it
#   controllers/controller_fault.h public: the controllers' Update() throws
#                                 ControllerFault, which a caller catches
#   faults/fault_params.h, faults/lateral_slip.h public: included by the
#                                 fault headers (bit_slip.h, stripped_head.h, ...)
#   common/golden_tolerance_shape.h public: shared by two libraries (faults
#                                 and gate), so it cannot live in one's src/
# (faults/json_fields.h is gone: its reader is common/strict_json.h.)
install(DIRECTORY bench/common/include/ bench/model/include/ bench/sim/include/
                  bench/task/include/ bench/gate/include/ bench/report/include/
                  bench/run/include/ bench/testing/include/
                  controllers/include/ faults/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# The plugin SDK's headers under their own include root (faultbench::plugin_sdk).
install(DIRECTORY controllers/sdk/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/faultbench-sdk)
# pkg-config for plugins built without CMake; relative to its own folder, so
# the installed prefix can move (ci/relocation-check).
file(RELATIVE_PATH FB_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" FB_PC_TO_PREFIX "${FB_PC_TO_PREFIX}")
configure_file(cmake/faultbench-plugin-sdk.pc.in
  ${CMAKE_CURRENT_BINARY_DIR}/faultbench-plugin-sdk.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/faultbench-plugin-sdk.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
set(FB_SHARE ${CMAKE_INSTALL_DATADIR}/faultbench)
install(FILES urdf/panda_drill.urdf DESTINATION ${FB_SHARE}/urdf)
install(DIRECTORY faults/cases/ DESTINATION ${FB_SHARE}/faults/cases)
install(DIRECTORY faults/sweeps/ DESTINATION ${FB_SHARE}/faults/sweeps)
install(FILES bench/data/iso_ts_15066.json DESTINATION ${FB_SHARE}/bench/data)
install(DIRECTORY golden/ DESTINATION ${FB_SHARE}/golden
        FILES_MATCHING PATTERN "*.golden" PATTERN "*.unapproved.golden" EXCLUDE)

set(FB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/faultbench)
# The default suite's case list, for faultbench_add_gate_tests() without CASES.
set(FB_DEFAULT_SUITE_FILE ${FB_SHARE}/faults/cases/default_suite.txt)
install(EXPORT faultbenchTargets NAMESPACE faultbench:: DESTINATION ${FB_CMAKE_DIR})
configure_package_config_file(cmake/faultbenchConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/faultbenchConfig.cmake INSTALL_DESTINATION ${FB_CMAKE_DIR}
  PATH_VARS FB_DEFAULT_SUITE_FILE)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/faultbenchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/faultbenchConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/faultbenchConfigVersion.cmake
              cmake/FaultbenchGate.cmake
        DESTINATION ${FB_CMAKE_DIR})
