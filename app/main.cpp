// sticky-hands: one program, one subcommand per job.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "sticky/app/cli_common.h"
#include "sticky/app/demo_command.h"
#include "sticky/app/learn_command.h"
#include "sticky/app/play_command.h"
#include "sticky/app/render_command.h"
#include "sticky/app/sweep_command.h"
#include "sticky/app/trajectory_command.h"
#include "sticky/core/error.h"
#include "sticky/gui/gui_command.h"
#include "sticky/io/files.h"
#include "sticky/io/outputs.h"

namespace {

// every message is one printable line, however much of the input it quotes
std::string OneLine(const char* what) {
  return sticky::io::Excerpt(what, 1000);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sticky::app;
  // before any thread: an interrupt removes the run's temporaries and ends it in one line
  sticky::io::HandleInterrupts("sticky-hands");
  CLI::App app{"sticky-hands: a humanoid robot that learns to play Tai Chi sticky hands"};
  // no subcommand: the window
  app.require_subcommand(0, 1);
  app.footer("Each subcommand has --help; `sticky-hands params` lists the learner parameters.");
  LearnOptions learn;
  DemoOptions demo;
  AddLearnCommand(app, learn);
  AddDemoCommand(app, demo);
  PlayOptions play;
  AddPlayCommand(app, play);
  RenderOptions render;
  AddRenderCommand(app, render);
  auto* params = app.add_subcommand(
      "params", "List the learner's and the controller's parameters, ranges and defaults");
  SweepOptions sweep;
  AddSweepCommand(app, sweep);
  TrajectoryOptions traj;
  AddTrajectoryCommand(app, traj);
  sticky::gui::GuiOptions gui_opt;
  auto* gui_cmd = sticky::gui::AddGuiCommand(app, gui_opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "sticky-hands: error: " << OneLine(e.what()) << "\n";
    return 2;
  }
  try {
    if (app.got_subcommand("learn")) return RunLearn(learn);
    if (app.got_subcommand("demo")) return RunDemo(demo);
    if (app.got_subcommand("trajectory")) return RunTrajectory(traj);
    if (app.got_subcommand("play")) return RunPlay(play);
    if (app.got_subcommand("render")) return RunRender(render);
    if (app.got_subcommand("sweep")) return RunSweep(sweep);
    if (params->parsed()) {
      std::cout << ParamHelp() << "\n" << ControlParamHelp();
      return 0;
    }
    if (gui_cmd->parsed() || app.get_subcommands().empty()) return sticky::gui::RunGui(gui_opt);
  } catch (const sticky::core::Error& e) {
    // every error of the engine and the app: what was wrong, in one line
    std::cerr << "sticky-hands: error: " << OneLine(e.what()) << "\n";
    return 2;
  } catch (const std::exception& e) {
    // a fault of the program, not of its input
    std::cerr << "sticky-hands: internal error: " << OneLine(e.what()) << "\n";
    return 1;
  }
  return 0;
}
