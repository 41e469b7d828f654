# One game of sticky hands: world, controller, partner script. No GL.
add_library(sticky_game session.cpp)
target_include_directories(sticky_game PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sticky_game PUBLIC sticky_control sticky_scenarios sticky_sim
  PRIVATE sticky_core $<BUILD_INTERFACE:sticky_warnings>)
