// `sticky-hands gui`: the game in a GLFW window (OpenGL 3.3 core), drawn by the renderer,
// with ImGui panels on top, the simulation kept at real time by a SimClock.
#pragma once

#include <string>

#include "sticky/app/game_setup.h"

namespace sticky::gui {

struct GuiOptions {
  app::GameOptions game;  ///< the scenario ("" : circle), the seed
  std::string load_memory;
  int width = 1280, height = 720;
  /// samples per pixel of the window's multisampling: none, since on llvmpipe under Xvfb it
  /// multiplies the frame's cost; 4 gives smoother edges on a GPU
  int samples = 0;
  /// > 0: draw this many frames (the scenario playing), then quit printing one JSON line
  /// (frames, fps, ...) on stdout
  int smoke_frames = 0;
  std::string screenshot;  ///< with smoke_frames: the last frame as a PNG
  /// > 0: close the window after this many simulated seconds (from the start, across
  /// resets) and print one JSON line: play's summary of the game since the last reset, plus
  /// frames and fps
  double seconds = 0;
  /// the CSV log in play's format from the first step ("": none); a reset goes on in a new
  /// numbered file (log-2.csv)
  std::string log;
  /// the guided tour (gui/demo.h) instead of one scenario; demo_stage: the stage to start
  /// at (1-based)
  bool demo = false;
  int demo_stage = 1;
  /// where imgui.ini (the layout and the app's settings) is kept: "" for the per-user
  /// folder ($XDG_CONFIG_HOME/sticky-hands, else ~/.config/sticky-hands), which a scripted
  /// run (smoke_frames, seconds) leaves alone; no_settings: none read or written
  std::string config_dir;
  bool no_settings = false;
};

/// Opens the window and runs until it is closed (or the smoke frames are done); returns the
/// exit code. Throws a core::Error for bad input and for no display (a message saying how
/// to run headless).
int RunGui(const GuiOptions& opt);

}  // namespace sticky::gui
