add_subdirectory(render)

add_executable(sticky-hands main.cpp cli_common.cpp game_setup.cpp learn_command.cpp demo_command.cpp
  trajectory_command.cpp play_command.cpp frame_output.cpp render_command.cpp)
target_link_libraries(sticky-hands PRIVATE sticky_learning sticky_io sticky_scenarios sticky_game
  sticky_scene sticky_render CLI11::CLI11 nlohmann_json::nlohmann_json sticky_warnings)
# where the shipped scenarios and robots are (STICKY_ASSETS in the environment overrides it)
target_compile_definitions(sticky-hands PRIVATE STICKY_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")
