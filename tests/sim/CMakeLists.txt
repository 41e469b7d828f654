# tests for sim: one executable per source file of engine/sim. KDL and urdfdom serve as the
# independent reference (tests/support/kdl_reference.h builds KDL chains from urdfdom's model).
pkg_check_modules(OROCOS_KDL REQUIRED IMPORTED_TARGET orocos-kdl)
sticky_add_test(world_test SOURCES world_test.cpp
  LIBS sticky_sim PkgConfig::OROCOS_KDL PkgConfig::URDFDOM LABELS sim)
sticky_add_test(partner_test SOURCES partner_test.cpp LIBS sticky_sim LABELS sim)
