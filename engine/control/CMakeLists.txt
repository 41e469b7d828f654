# The motor controller (the paper's section 1.2): the learner's knots, the compliant hand,
# gaze, safety. Uses the robot's model and kinematics (engine/robot) and the learner; it does
# not link the Bullet world (engine/sim).
add_library(sticky_control
  params.cpp
  knots.cpp
  gaze.cpp
  controller.cpp)
target_include_directories(sticky_control PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sticky_control PUBLIC sticky_learning sticky_robot Eigen3::Eigen
  PRIVATE sticky_core $<BUILD_INTERFACE:sticky_warnings>)
