// `sticky-hands render`: the learner's memory as the paper's Fig. 6 draws it, every stored
// prototype seen from the front and from the side with millimetre axes from the sacrum.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace sticky::app {

struct RenderOptions {
  std::string load_memory;
  std::string out = "memory.png";
  std::string view = "both";  ///< front, side or both
  std::string size;           ///< WIDTHxHEIGHT; "": the command's default for the views shown
};

void AddRenderCommand(CLI::App& app, RenderOptions& opt);
int RunRender(const RenderOptions& opt);

}  // namespace sticky::app
