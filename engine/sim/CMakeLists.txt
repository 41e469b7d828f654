# The physics simulation: URDF robot model, Bullet world, kinematics, IK. No GL; the learner
# does not link it.
add_library(sticky_sim
  robot_model.cpp
  kinematics.cpp
  world.cpp
  ik.cpp
  partner.cpp
  contact.cpp)
target_include_directories(sticky_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Bullet is public so that whoever includes its headers through World gets
# BT_USE_DOUBLE_PRECISION (without it the headers describe the float layout)
target_link_libraries(sticky_sim
  PUBLIC Eigen3::Eigen PkgConfig::BULLET
  PRIVATE sticky_io PkgConfig::URDFDOM PkgConfig::TINYXML $<BUILD_INTERFACE:sticky_warnings>)
