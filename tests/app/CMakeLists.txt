# tests for app: end-to-end runs of the sticky-hands program (STICKY_BIN_DIR/sticky-hands)
# the program end to end, one file per part of it (cli_support.h: what they share); the tests
# run the program, so it is built first
foreach(t cli_test cli_learn_test cli_memory_test cli_input_test)
  sticky_add_test(${t} SOURCES ${t}.cpp
    LIBS sticky_learning sticky_control nlohmann_json::nlohmann_json LABELS app)
  add_dependencies(${t} sticky-hands)
endforeach()
sticky_add_test(play_test SOURCES play_test.cpp LIBS nlohmann_json::nlohmann_json LABELS app)
add_dependencies(play_test sticky-hands)
# the pictures of headless runs, through EGL (label gl: they need a context)
sticky_add_test(frames_test SOURCES frames_test.cpp
  LIBS sticky_render nlohmann_json::nlohmann_json LABELS gl)
add_dependencies(frames_test sticky-hands)
# the window's pieces that need none: the clock, the bindings, the panels (ImGui, no backend)
sticky_add_test(sim_clock_test SOURCES sim_clock_test.cpp LIBS sticky_gui_core LABELS app)
sticky_add_test(input_test SOURCES input_test.cpp LIBS sticky_gui_core glfw LABELS app)
# the window itself: no display, smoke runs under an Xvfb each test starts, and the window
# driven through the X server in real time (label gui; run alone, so a loaded machine does
# not put the game behind the wall clock the drags keep)
sticky_add_test(gui_test SERIAL SOURCES gui_test.cpp
  LIBS sticky_render sticky_game sticky_scene sticky_scenarios nlohmann_json::nlohmann_json
  LABELS gui)
add_dependencies(gui_test sticky-hands)
sticky_add_test(panels_test SOURCES panels_test.cpp
  LIBS sticky_gui_core sticky_scenarios LABELS app)
# the data panels (Plots, Memory, Record): the history, the memory's file, the CSV log and
# the frames' schedule (ImGui, no backend), and where the frames go (no GL)
sticky_add_test(history_test SOURCES history_test.cpp
  LIBS sticky_gui_core sticky_scenarios LABELS app)
sticky_add_test(data_panels_test SOURCES data_panels_test.cpp
  LIBS sticky_gui_core sticky_scenarios LABELS app)
sticky_add_test(frame_sink_test SOURCES frame_sink_test.cpp
  LIBS sticky_app sticky_render sticky_game sticky_scene LABELS app)
# the settings kept in imgui.ini (an ImGui context with no backend) and the demo's tour
sticky_add_test(settings_test SOURCES settings_test.cpp LIBS sticky_gui_core LABELS app)
sticky_add_test(demo_test SOURCES demo_test.cpp LIBS sticky_gui_core sticky_scenarios LABELS app)
# a run's outputs as one transaction: distinct, renamed together, interrupts and killed runs
# (label gl: its interrupted runs write frames)
sticky_add_test(outputs_test SOURCES outputs_test.cpp LABELS gl)
add_dependencies(outputs_test sticky-hands)
# the sweep's plan, results, summary, charts' data and batch scripts (nothing run)
sticky_add_test(sweep_plan_test SOURCES sweep_plan_test.cpp LIBS sticky_sweep LABELS app)
# the sweep end to end: its rows against play's and learn's, resuming, shards, crashes,
# interrupts, bad input and the charts (label gl: the charts need a context)
sticky_add_test(sweep_test SOURCES sweep_test.cpp
  LIBS sticky_render nlohmann_json::nlohmann_json LABELS gl)
add_dependencies(sweep_test sticky-hands)
# the sweep as a Slurm job array on a one-node cluster the test starts (label slurm; it
# skips, saying why, where the daemons cannot start)
sticky_add_test(sweep_slurm_test SOURCES sweep_slurm_test.cpp LABELS slurm)
add_dependencies(sweep_slurm_test sticky-hands)
