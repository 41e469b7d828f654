pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
find_package(glfw3 3.3 REQUIRED)

# the window's pieces that need no window (the clock, the input bindings, the panels, the
# settings kept in imgui.ini, the demo's stages): tested without a display
add_library(sticky_gui_core sim_clock.cpp input.cpp panels.cpp param_panels.cpp history.cpp
  recorder.cpp data_panels.cpp settings.cpp demo.cpp)
target_include_directories(sticky_gui_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# glfw's header only, for the key codes
target_include_directories(sticky_gui_core PRIVATE $<TARGET_PROPERTY:glfw,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(sticky_gui_core PUBLIC sticky_game sticky_scene sticky_io PkgConfig::IMGUI
  PRIVATE sticky_warnings)

# the window: GLFW, the renderer, ImGui's backends, the commands' glue it starts games with
add_library(sticky_gui gui_app.cpp gui_command.cpp frame_recorder.cpp)
target_link_libraries(sticky_gui PUBLIC sticky_gui_core sticky_app CLI11::CLI11
  PRIVATE sticky_render glfw sticky_warnings)
