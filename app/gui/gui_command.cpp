#include "sticky/gui/gui_command.h"

#include <cstdint>

#include "sticky/app/cli_common.h"
#include "sticky/app/game_setup.h"
#include "sticky/gui/demo.h"
#include "sticky/gui/input.h"

namespace sticky::gui {

CLI::App* AddGuiCommand(CLI::App& app, GuiOptions& opt) {
  auto* cmd = app.add_subcommand(
      "gui",
      "Play in a window: the robot, its partner, the camera and live panels (the "
      "default with no subcommand; needs a display)");
  cmd->footer("In the window (the Help panel lists every binding):\n" + BindingsHelp());
  auto* scenario = cmd->add_option(
      "--scenario", opt.game.scenario,
      "a scenario name (" + app::ScenarioList() + ") or a TOML file (default: circle)");
  cmd->add_option("--seed", opt.game.seed, "the partner's tremor seed (default: the scenario's)")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 62));
  cmd->add_option("--set", opt.game.sets,
                  "NAME=VALUE, a learner or controller parameter (repeatable)");
  auto* memory =
      cmd->add_option("--load-memory", opt.load_memory, "start the learner from a saved state")
          ->check(CLI::ExistingFile);
  cmd->add_option("--urdf", opt.game.urdf, "the robot (default: assets/robots/humanoid.urdf)");
  cmd->add_option("--samples", opt.samples,
                  "multisampling of the window: 0, 2, 4 or 8 (smoother edges; costly on a "
                  "software rasteriser)")
      ->check(CLI::IsMember({0, 2, 4, 8}))
      ->capture_default_str();
  auto* seconds =
      cmd->add_option("--seconds", opt.seconds,
                      "close the window after this many simulated seconds and print one "
                      "JSON line: play's summary fields, plus frames and fps (for tests and "
                      "demos)")
          ->check(app::FiniteRange(1e-3, 1e6));
  cmd->add_option("--smoke-frames", opt.smoke_frames,
                  "draw N frames with the scenario playing, print one JSON line (frames, fps) "
                  "and quit (a check that the window works)")
      ->check(CLI::Range(1, 1000000))
      ->excludes(seconds);
  cmd->add_option("--log", opt.log,
                  "write the CSV log (play's log.csv format) from the start, replacing the "
                  "file when the window closes; after a reset it goes on in a numbered file "
                  "(log-2.csv)");
  cmd->add_option("--screenshot", opt.screenshot,
                  "with --smoke-frames or --seconds: the last frame, panels and all, as a PNG");
  auto* demo = cmd->add_flag("--demo", opt.demo,
                             "a guided tour for teaching: the taught circle, a new loop "
                             "learnt, the robot leading, a shove and the safety freeze, the "
                             "paper's session, with captions saying what to look at");
  demo->excludes(scenario)->excludes(memory);
  cmd->add_option("--demo-stage", opt.demo_stage, "with --demo: the stage to start at")
      ->check(CLI::Range(1, static_cast<int>(DemoTour::DefaultStages().size())))
      ->needs(demo);
  auto* config = cmd->add_option("--config-dir", opt.config_dir,
                                 "keep the window layout and settings (imgui.ini) here instead "
                                 "of $XDG_CONFIG_HOME/sticky-hands or ~/.config/sticky-hands "
                                 "(which a --smoke-frames run leaves alone)");
  cmd->add_flag("--no-settings", opt.no_settings,
                "neither read nor write the window layout and settings")
      ->excludes(config);
  return cmd;
}

}  // namespace sticky::gui
