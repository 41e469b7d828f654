# State -> plain draw data (scene.h) and the camera; no GL. The builder reads the game's
# state (robot, partner, controller, learner).
add_library(sticky_scene camera.cpp scene.cpp builder.cpp)
target_include_directories(sticky_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sticky_scene PUBLIC sticky_game Eigen3::Eigen PRIVATE sticky_warnings)
