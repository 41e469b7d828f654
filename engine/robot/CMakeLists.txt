# The robot as a model: the URDF (through urdfdom and TinyXML), its kinematics and IK. Eigen
# in the interface, no Bullet: the controller links this and never the world (engine/sim).
add_library(sticky_robot
  robot_model.cpp
  kinematics.cpp
  ik.cpp)
target_include_directories(sticky_robot PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sticky_robot
  PUBLIC sticky_core Eigen3::Eigen
  PRIVATE sticky_io PkgConfig::URDFDOM PkgConfig::TINYXML $<BUILD_INTERFACE:sticky_warnings>)
