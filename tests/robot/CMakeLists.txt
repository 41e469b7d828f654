# tests for robot: one executable per source file of engine/robot, none linking Bullet. KDL
# and urdfdom serve as the independent reference (tests/support/kdl_reference.h).
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
sticky_add_test(robot_model_test SOURCES robot_model_test.cpp LIBS sticky_robot LABELS robot)
sticky_add_test(kinematics_test SOURCES kinematics_test.cpp
  LIBS sticky_robot PkgConfig::OROCOS_KDL PkgConfig::URDFDOM LABELS robot)
sticky_add_test(ik_test SOURCES ik_test.cpp LIBS sticky_robot LABELS robot)
