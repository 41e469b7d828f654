# State -> plain draw data (scene.h) and the camera; no GL. The builder reads the game's
# state (robot, partner, controller, learner).
add_library(sticky_scene camera.cpp scene.cpp builder.cpp)
target_include_directories(sticky_scene PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sticky_scene PUBLIC sticky_game Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:sticky_warnings>)
