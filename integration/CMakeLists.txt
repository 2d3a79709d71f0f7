# Tests across libraries: the physics tier (everything that needs the Bullet
# world: KDL against Bullet, the bench world, the run loop, controllers in
# closed loop, faults in a real cell, the default suite's physics) and the
# end-to-end tier (the faultbench program, through its command line).
add_subdirectory(physics)
add_subdirectory(e2e)
add_subdirectory(fuzz)
