add_subdirectory(render)

# the window's pieces that need no window (the clock, the input bindings, the panels, the
# settings kept in imgui.ini, the demo's stages): a
# library of their own, tested without a display
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 3.3 REQUIRED)
add_library(sticky_gui_core gui/sim_clock.cpp gui/input.cpp gui/panels.cpp gui/param_panels.cpp
  gui/history.cpp gui/recorder.cpp gui/data_panels.cpp
  gui/settings.cpp gui/demo.cpp)
target_include_directories(sticky_gui_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/gui)
# glfw's header only, for the key codes
target_include_directories(sticky_gui_core PRIVATE $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(sticky_gui_core PUBLIC sticky_game sticky_scene sticky_io PkgConfig::IMGUI
  PRIVATE sticky_warnings)

# the sweep's plan, runs and reports (no game, no GL: the command and its charts add those)
add_library(sticky_sweep sweep/plan.cpp sweep/runner.cpp sweep/report.cpp sweep/slurm.cpp)
target_include_directories(sticky_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sticky_sweep PUBLIC nlohmann_json::nlohmann_json PRIVATE sticky_io
  sticky_warnings)

add_executable(sticky-hands main.cpp sweep_command.cpp sweep_charts.cpp cli_common.cpp game_setup.cpp learn_command.cpp demo_command.cpp
  trajectory_command.cpp play_command.cpp frame_output.cpp render_command.cpp
  gui/gui_app.cpp gui/gui_command.cpp gui/frame_recorder.cpp)
target_link_libraries(sticky-hands PRIVATE sticky_sweep sticky_learning sticky_io sticky_scenarios sticky_game
  sticky_scene sticky_render sticky_gui_core glfw CLI11::CLI11 nlohmann_json::nlohmann_json
  sticky_warnings)
# where the shipped scenarios and robots are (STICKY_ASSETS in the environment overrides it)
target_compile_definitions(sticky-hands PRIVATE STICKY_ASSETS_DIR="${CMAKE_SOURCE_DIR}/assets")
