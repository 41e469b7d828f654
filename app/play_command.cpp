#include "sticky/app/play_command.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "sticky/app/cli_common.h"
#include "sticky/app/frame_output.h"
#include "sticky/app/game_setup.h"
#include "sticky/control/params.h"
#include "sticky/game/session.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"
#include "sticky/render/renderer.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/scenario.h"

namespace sticky::app {
namespace {

std::string ControlHelp() {
  return ControlParamHelp() +
         "The learner's parameters are those of `sticky-hands params`; in the game the learner "
         "runs the improved variant with arbiter = 0 (when the robot leads, the arbiter would "
         "score the learner against its own predictions).\n";
}

// RunPlay's phases, in the order it calls them

GameOptions GameOptionsOf(const PlayOptions& opt) {
  GameOptions game_opt;
  game_opt.scenario = opt.scenario;
  game_opt.seed = opt.seed;
  game_opt.sets = opt.sets;
  game_opt.partner_csv = opt.partner_csv;
  game_opt.urdf = opt.urdf;
  return game_opt;
}

// the outputs, one transaction: checked before the run (distinct, writable; a bad path
// fails at once and creates nothing), written under temporaries, renamed into place only
// once every one is complete, so a failed run leaves what was there before
void CheckPlayOutputs(const PlayOptions& opt, const std::string& log_path,
                      const std::string& summary_path) {
  using Kind = io::OutputPlan::Kind;
  io::OutputPlan plan;
  plan.Add(opt.out, "--out", Kind::kFolder);
  plan.Add(log_path, "--out's log.csv");
  plan.Add(summary_path, "--out's summary.json");
  if (!opt.save_memory.empty()) plan.Add(opt.save_memory, "--save-memory");
  if (opt.frames > 0) plan.Add(opt.out + "/frames", "--frames", Kind::kReplaced);
  if (!opt.video.empty()) plan.Add(opt.video, "--video");
  plan.Check();
}

// the pictures, if asked for, and when to take them
struct PlayFrames {
  std::unique_ptr<FrameOutput> output;
  // frame n (from 1) is taken at the step nearest n / HZ s: HZ frames a second exactly, also
  // where 1 / HZ is not a whole number of steps (30 Hz at 500 Hz: 16.67)
  double steps_per_frame = 0;
};

// the pictures: their settings checked, EGL started, before the run
PlayFrames StartFrames(const PlayOptions& opt, const robot::RobotModel& model,
                       const std::string& scenario_name, const game::Session& session,
                       bool out_existed) {
  namespace fs = std::filesystem;
  auto remove_made_out = [&] {
    std::error_code ec;
    if (!out_existed) fs::remove(opt.out, ec);  // only if empty
  };
  PlayFrames frames;
  if (opt.frames > 0 || !opt.video.empty()) {
    FrameSettings frame_cfg;
    frame_cfg.hz = opt.frames > 0 ? opt.frames : 30.0;
    ParseSize(opt.size, &frame_cfg.width, &frame_cfg.height);
    const auto view = scene::ParseView(opt.view);
    if (!view)
      throw UsageError("--view: \"" + opt.view + "\" is not front, side, top or three-quarter");
    frame_cfg.view = *view;
    if (opt.frames > 0) frame_cfg.frames_dir = opt.out + "/frames";
    frame_cfg.video = opt.video;
    frames.steps_per_frame = std::max(1.0, 1.0 / (frame_cfg.hz * session.World().Params().dt));
    // a folder made for the run goes again with it; the message says why nothing was drawn
    try {
      frames.output = std::make_unique<FrameOutput>(model, frame_cfg, scenario_name);
    } catch (const render::RenderError& e) {
      remove_made_out();
      throw render::RenderError(std::string("cannot render frames: ") + e.what());
    } catch (const core::Error&) {
      remove_made_out();
      throw;
    }
  }
  return frames;
}

// the run's files, under their temporaries until the commit
struct PlayFiles {
  std::unique_ptr<io::AtomicFile> log, summary, memory;
};

PlayFiles OpenPlayFiles(const PlayOptions& opt, const std::string& log_path,
                        const std::string& summary_path) {
  namespace fs = std::filesystem;
  auto open_output = [](const std::string& path) { return std::make_unique<io::AtomicFile>(path); };
  {
    std::error_code ec;
    fs::create_directories(opt.out, ec);
    if (ec) throw UsageError(opt.out + ": cannot create the folder: " + ec.message());
  }
  PlayFiles files;
  files.log = open_output(log_path);
  files.summary = open_output(summary_path);
  if (!opt.save_memory.empty()) files.memory = open_output(opt.save_memory);
  files.log->Write(game::Session::CsvHeader());
  return files;
}

// the run: the log in chunks, the frames at their steps, the pace and the progress line;
// returns the wall-clock seconds it took
double PlaySteps(const PlayOptions& opt, const std::string& scenario_name, double seconds,
                 game::Session& session, const PlayFrames& frame_out, io::AtomicFile& log) {
  const std::unique_ptr<FrameOutput>& frames = frame_out.output;
  const double steps_per_frame = frame_out.steps_per_frame;
  uint64_t next_frame = 1;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_progress = wall0;
  const uint64_t steps = static_cast<uint64_t>(std::llround(seconds / session.World().Params().dt));
  std::string chunk;
  for (uint64_t k = 0; k < steps; ++k) {
    if (session.Step()) {
      chunk += game::Session::CsvRow(session.LastRow());
      if (chunk.size() > (1 << 16)) {
        log.Write(chunk);
        chunk.clear();
      }
    }
    if (frames && k + 1 >= static_cast<uint64_t>(std::llround(next_frame * steps_per_frame))) {
      frames->Capture(session);
      ++next_frame;
    }
    const auto now = std::chrono::steady_clock::now();
    if (opt.realtime) {
      const auto due = wall0 + std::chrono::duration<double>(session.Time());
      if (due > now) std::this_thread::sleep_until(due);
    }
    if (!opt.quiet && (now - last_progress > std::chrono::milliseconds(500) || k + 1 == steps)) {
      last_progress = now;
      const double wall = std::chrono::duration<double>(now - wall0).count();
      std::fprintf(stderr, "\r%s: t = %7.1f s of %.1f (%3.0f%%), %.0fx real time   ",
                   scenario_name.c_str(), session.Time(), seconds, 100.0 * session.Time() / seconds,
                   wall > 0 ? session.Time() / wall : 0.0);
      std::fflush(stderr);
    }
  }
  if (!opt.quiet) std::fprintf(stderr, "\n");
  log.Write(chunk);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
}

// the summary and the saved state written, every output committed; the exit code
int FinishPlay(const game::Session& session, double wall, FrameOutput* frames,
               const PlayFiles& files) {
  const game::Summary s = session.Summarize();
  nlohmann::ordered_json j = SummaryJson(session, wall);
  if (frames) {
    j["frames"] = frames->Frames();
    j["frame_seconds"] = frames->RenderSeconds();
  }
  const std::string text = j.dump(2) + "\n";
  if (files.memory) files.memory->Write(session.Controller().Learner().Serialize());
  files.summary->Write(text);
  io::CommitAll({frames, files.memory.get(), files.log.get(), files.summary.get()});
  std::cout << text;
  if (!s.finite) {
    std::cerr << "sticky-hands: error: the simulation's state became non-finite (NaN or "
                 "infinite); the log and summary are written, see \"finite\"\n";
    return 1;
  }
  return 0;
}

}  // namespace

void AddPlayCommand(CLI::App& app, PlayOptions& opt) {
  auto* cmd = app.add_subcommand(
      "play", "Play a whole game headless: the robot, its controller and a scripted partner");
  cmd->add_option("--scenario", opt.scenario,
                  "a scenario name (" + ScenarioList() + ") or a TOML file")
      ->required();
  // (0 is refused, not taken for "the scenario's": Outputs.ZeroSecondsIsRefusedNotTakenFor...)
  cmd->add_option("--seconds", opt.seconds, "simulated seconds (default: the scenario's)")
      ->check(FiniteRange(0.002, 86400.0));
  cmd->add_option("--out", opt.out, "folder for log.csv and summary.json")->capture_default_str();
  cmd->add_option("--seed", opt.seed, "the partner's tremor seed (default: the scenario's)")
      ->check(CLI::Range(int64_t{0}, int64_t{1} << 62));
  cmd->add_option("--set", opt.sets, "NAME=VALUE, a learner or controller parameter (repeatable)");
  cmd->add_option("--partner-csv", opt.partner_csv,
                  "the recording (t,x,y,z) a csv path with no file of its own leads along");
  cmd->add_flag("--realtime", opt.realtime, "pace the simulation to the wall clock");
  cmd->add_option("--load-memory", opt.load_memory, "start the learner from a saved state")
      ->check(CLI::ExistingFile);
  cmd->add_option("--save-memory", opt.save_memory, "save the learner's state at the end");
  cmd->add_option("--urdf", opt.urdf, "the robot (default: assets/robots/humanoid.urdf)");
  cmd->add_flag("--quiet", opt.quiet, "no progress line");
  cmd->add_option("--frames", opt.frames,
                  "write DIR/frames/00000.png ... at HZ frames per simulated second (EGL, no "
                  "display needed)")
      ->check(FiniteRange(0.01, 500.0));
  cmd->add_option("--size", opt.size, "frame size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--view", opt.view, "camera: front, side, top or three-quarter")
      ->capture_default_str();
  cmd->add_option("--video", opt.video,
                  "also (or, without --frames, only) an mp4 of the frames through ffmpeg "
                  "(30 Hz unless --frames says)");
  cmd->footer(ControlHelp());
}

int RunPlay(const PlayOptions& opt) {
  GameSetup setup = PrepareGame(GameOptionsOf(opt));
  const scenarios::Scenario& scenario = setup.scenario;
  const robot::RobotModel* model = setup.model.get();
  const game::SessionConfig& cfg = setup.config;
  const double seconds = opt.seconds > 0 ? opt.seconds : scenario.seconds;
  const std::unique_ptr<game::Session> session = StartSession(*model, cfg, opt.load_memory);

  const std::string log_path = opt.out + "/log.csv", summary_path = opt.out + "/summary.json";
  CheckPlayOutputs(opt, log_path, summary_path);
  // the folder is made once the pictures' checks below have passed too
  const bool out_existed = std::filesystem::exists(opt.out);
  const PlayFrames frames = StartFrames(opt, *model, scenario.name, *session, out_existed);
  const PlayFiles files = OpenPlayFiles(opt, log_path, summary_path);

  const double wall = PlaySteps(opt, scenario.name, seconds, *session, frames, *files.log);
  return FinishPlay(*session, wall, frames.output.get(), files);
}

}  // namespace sticky::app
