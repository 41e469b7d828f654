// `sticky-hands gui`'s command line (also what `sticky-hands` with no subcommand runs).
#pragma once

#include <CLI/CLI.hpp>

#include "sticky/gui/gui_app.h"

namespace sticky::gui {

CLI::App* AddGuiCommand(CLI::App& app, GuiOptions& opt);

}  // namespace sticky::gui
