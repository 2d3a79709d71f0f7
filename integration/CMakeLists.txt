# Tests across libraries: the physics tier (everything that needs the Bullet
# world: KDL against Bullet, the bench world, the run loop, controllers in
# closed loop, faults in a real cell, the default suite's physics) and the
# end-to-end tier (the faultbench program, through its command line).
# The sanitizer job (ci/sanitize, `asan` preset) runs the unit tier only and
# turns the physics and end-to-end programs off, which halves its build.
# (FAULTBENCH_BUILD_INTEGRATION_TESTS is declared in the top-level CMakeLists.txt.)
if(FAULTBENCH_BUILD_INTEGRATION_TESTS)
  add_subdirectory(physics)
  add_subdirectory(e2e)
endif()
add_subdirectory(fuzz)
add_subdirectory(unit)
