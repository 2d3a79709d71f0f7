# faultbench::model — the robot description (URDF), the robot model that
# controllers query (KDL: FK, Jacobian, M, C·q̇, g), the robot state, the
# reference and the Controller interface. No Bullet.
faultbench_add_library(model
  SOURCES
    src/kdl_model.cpp
    src/reference.cpp
    src/robot_description.cpp
  PUBLIC faultbench::common
  PRIVATE ${urdfdom_LIBRARIES} ${orocos_kdl_LIBRARIES})
target_include_directories(faultbench_model SYSTEM PRIVATE
  ${urdfdom_INCLUDE_DIRS} ${orocos_kdl_INCLUDE_DIRS})

if(FAULTBENCH_BUILD_TESTS)
  add_subdirectory(test)
endif()
