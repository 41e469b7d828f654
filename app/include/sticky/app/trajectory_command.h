// `sticky-hands trajectory`: write a built-in synthetic hand path as CSV (t,x,y,z).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace sticky::app {

struct TrajectoryOptions {
  std::string name = "torsion-loop";
  double seconds = 90.0;
  double rate = 10.0;
  double noise = 0.002;
  unsigned seed = 1;
  std::string out;
};

void AddTrajectoryCommand(CLI::App& app, TrajectoryOptions& opt);
int RunTrajectory(const TrajectoryOptions& opt);

}  // namespace sticky::app
