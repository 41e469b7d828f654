// `sticky-hands demo`: the learner on a built-in trajectory, both variants side by side.
#pragma once

#include <CLI/CLI.hpp>

namespace sticky::app {

struct DemoOptions {
  double seconds = 90.0;
  double noise = 0.002;
  unsigned seed = 1;
  double generate = 60.0;
};

void AddDemoCommand(CLI::App& app, DemoOptions& opt);
int RunDemo(const DemoOptions& opt);

}  // namespace sticky::app
