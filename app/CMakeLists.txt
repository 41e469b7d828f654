add_subdirectory(render)
add_subdirectory(sweep)

# the commands' glue (parameters, outputs, frames, each subcommand), headers under
# sticky/app: a library the program and the tests link alike
add_library(sticky_app cli_common.cpp game_setup.cpp frame_output.cpp learn_command.cpp
  play_command.cpp render_command.cpp demo_command.cpp trajectory_command.cpp sweep_command.cpp
  sweep_charts.cpp)
target_include_directories(sticky_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sticky_app
  PUBLIC sticky_game sticky_learning sticky_io sticky_scenarios sticky_sweep CLI11::CLI11
    nlohmann_json::nlohmann_json
  PRIVATE sticky_scene sticky_render sticky_warnings)
# where the shipped scenarios and robots are (STICKY_ASSETS in the environment overrides it)
target_compile_definitions(sticky_app PRIVATE STICKY_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")

add_subdirectory(gui)

add_executable(sticky-hands main.cpp)
target_link_libraries(sticky-hands PRIVATE sticky_app sticky_gui sticky_warnings)
