# The physics simulation: the Bullet world built from the robot's model, the partner's hand,
# the palm's contact. No GL; neither the learner nor the controller links it.
add_library(sticky_sim
  world.cpp
  partner.cpp
  contact.cpp)
target_include_directories(sticky_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# Bullet is public so that whoever includes its headers through World gets
# BT_USE_DOUBLE_PRECISION (without it the headers describe the float layout)
target_link_libraries(sticky_sim
  PUBLIC sticky_robot Eigen3::Eigen PkgConfig::BULLET
  PRIVATE $<BUILD_INTERFACE:sticky_warnings>)
