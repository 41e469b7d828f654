// `sticky-hands play`: a whole game, headless, faster than real time.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sticky::app {

struct PlayOptions {
  std::string scenario;
  double seconds = 0;  ///< 0: the scenario's
  std::string out = "play-out";
  int64_t seed = -1;  ///< -1: the scenario's
  std::vector<std::string> sets;
  std::string partner_csv;
  bool realtime = false;
  std::string load_memory, save_memory;
  std::string urdf;  ///< "": assets/robots/humanoid.urdf
  bool quiet = false;
  // pictures (EGL, no display): PNG frames at `frames` Hz of simulated time into DIR/frames,
  // and/or an mp4 through ffmpeg
  double frames = 0;  ///< 0: none (with --video alone, the video's default rate)
  std::string size = "1280x720";
  std::string view = "three-quarter";
  std::string video;
};

void AddPlayCommand(CLI::App& app, PlayOptions& opt);
/// Runs the game; returns the exit code. Writes DIR/log.csv and DIR/summary.json, prints the
/// summary on stdout.
int RunPlay(const PlayOptions& opt);

}  // namespace sticky::app
