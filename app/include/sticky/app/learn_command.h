// `sticky-hands learn`: stream a recorded hand trajectory through the learner.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sticky::app {

struct LearnOptions {
  std::string input;
  int horizon = 10;
  std::string predictions;
  std::vector<std::string> sets;
  std::string params_file;
  double rate = 10.0;
  std::string load_memory, save_memory;
  double generate = 0.0;
  std::string generated;
  std::vector<double> recenter;  ///< x, y, z: move the input's mean position here
  double time_scale = 1.0;       ///< multiply the input's times (3 = three times slower)
};

void AddLearnCommand(CLI::App& app, LearnOptions& opt);
/// Runs the command; returns the exit code (0, or 2 for bad input). Prints the JSON summary.
int RunLearn(const LearnOptions& opt);

}  // namespace sticky::app
