#include "gui_app.h"

// epoxy before any other GL header; GLFW includes none
#include <epoxy/gl.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>
#include <imgui_internal.h>  // MarkIniSettingsDirty

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "../cli_common.h"
#include "../frame_output.h"
#include "data_panels.h"
#include "demo.h"
#include "frame_recorder.h"
#include "input.h"
#include "panels.h"
#include "param_panels.h"
#include "settings.h"
#include "sim_clock.h"
#include "sticky/render/offscreen.h"
#include "sticky/render/renderer.h"
#include "sticky/scene/builder.h"

namespace sticky::gui {
namespace {

using app::UsageError;

// GLFW's last error, for the message when the window cannot be had
std::string glfw_error;
void OnGlfwError(int code, const char* text) {
  glfw_error = std::string(text ? text : "") + " (GLFW error " + std::to_string(code) + ")";
  // one line: GLFW's texts have no newline, but make sure
  for (char& c : glfw_error)
    if (c == '\n') c = ' ';
}

[[noreturn]] void NoDisplay(const std::string& why) {
  throw UsageError("no display to open a window on (" + why +
                   "); to run headless: sticky-hands play --scenario NAME --frames 30");
}

// GLFW initialised for the scope of the run
struct GlfwScope {
  GlfwScope() {
    glfwSetErrorCallback(OnGlfwError);
    if (!glfwInit()) NoDisplay(glfw_error.empty() ? "glfwInit failed" : glfw_error);
  }
  // No glfwTerminate: the window is destroyed before this, and terminating unloads Mesa's GL
  // driver, which leaves allocations of its own behind (LeakSanitizer: 112 bytes in 2 blocks
  // from glfwTerminate under CI's ASan build, as eglTerminate did for the offscreen context);
  // the process ends next, and the X connection with it.
  ~GlfwScope() = default;
  GlfwScope(const GlfwScope&) = delete;
  GlfwScope& operator=(const GlfwScope&) = delete;
};

struct WindowDeleter {
  void operator()(GLFWwindow* w) const { glfwDestroyWindow(w); }
};

// ImGui with its two backends for the window, shut down in reverse order
struct ImGuiScope {
  explicit ImGuiScope(GLFWwindow* w) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    // no imgui.ini written by ImGui itself (not atomic): the app reads and writes it
    // (OpenSettings, SaveSettings)
    ImGui::GetIO().IniFilename = nullptr;
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(w, true);
    ImGui_ImplOpenGL3_Init("#version 330 core");
  }
  ~ImGuiScope() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiScope(const ImGuiScope&) = delete;
  ImGuiScope& operator=(const ImGuiScope&) = delete;
};

// the default framebuffer's back buffer as an image (top row first)
render::Image ReadBackBuffer(int width, int height) {
  render::Image im;
  im.width = width;
  im.height = height;
  im.rgba.resize(static_cast<size_t>(width) * height * 4);
  std::vector<uint8_t> rows(im.rgba.size());
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
  const size_t stride = static_cast<size_t>(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy_n(rows.data() + static_cast<size_t>(height - 1 - y) * stride, stride,
                im.rgba.data() + static_cast<size_t>(y) * stride);
  return im;
}

// what the mouse does to the partner, drawn: a line from the hand to where the user pulls
// it, and while the hand is held a square of the plane it moves on around that point
void AddUserMarks(const game::Session& session, const HandGrab& grab, scene::SceneFrame* frame) {
  if (!session.UserLeading()) return;
  const Eigen::Vector3f hand = session.Hand().Position().cast<float>();
  const Eigen::Vector3f point = session.UserPoint().cast<float>();
  scene::Polyline pull;
  pull.points = {hand, point};
  pull.colour = {0.35f, 0.8f, 1.0f, 1.0f};
  pull.width_px = 2.0f;
  pull.on_top = true;
  frame->lines.push_back(pull);
  if (!grab.Active()) return;
  // the plane faces the eye: a 6 cm square on it
  const Eigen::Vector3f n = grab.Normal().cast<float>().normalized();
  Eigen::Vector3f u = n.cross(Eigen::Vector3f::UnitY());
  if (u.norm() < 1e-3f) u = n.cross(Eigen::Vector3f::UnitX());
  u.normalize();
  const Eigen::Vector3f v = n.cross(u);
  const float h = 0.03f;
  scene::Polyline square;
  for (const auto& [a, b] : {std::pair{-h, -h}, {h, -h}, {h, h}, {-h, h}, {-h, -h}})
    square.points.push_back(point + a * u + b * v);
  square.colour = {0.35f, 0.8f, 1.0f, 1.0f};
  square.width_px = 1.5f;
  square.on_top = true;
  frame->lines.push_back(square);
}

// the ini the options ask for (its folder created), read into ImGui and *s; none, for no
// persistence (one line on stderr when the folder cannot be had). s outlives the context.
std::optional<IniFile> OpenSettings(const GuiOptions& opt, AppSettings* s) {
  RegisterSettingsHandler(s);
  if (opt.no_settings) return std::nullopt;
  std::string dir = opt.config_dir;
  if (dir.empty()) {
    // a smoke run is a check: it leaves the user's config alone
    if (opt.smoke_frames > 0) return std::nullopt;
    dir = ConfigDirFor(std::getenv("XDG_CONFIG_HOME"), std::getenv("HOME"));
  }
  std::string why = "no HOME";
  IniFile ini((std::filesystem::path(dir) / "imgui.ini").string());
  if (dir.empty() || !ini.PrepareFolder(&why)) {
    std::cerr << "sticky-hands: " << why << ": the window's layout and settings are not kept\n";
    return std::nullopt;
  }
  if (const auto text = ini.Read()) ImGui::LoadIniSettingsFromMemory(text->data(), text->size());
  return ini;
}

// ImGui's ini (windows and AppSettings) written atomically; a failure said once, and then
// no more tries
void SaveSettings(std::optional<IniFile>& ini) {
  if (!ini) return;
  size_t size = 0;
  const char* text = ImGui::SaveIniSettingsToMemory(&size);
  std::string why;
  if (!ini->Write(std::string_view(text, size), &why)) {
    std::cerr << "sticky-hands: " << why << ": the window's layout and settings are not kept\n";
    ini.reset();
  }
}

// the demo's current stage: a session of its scenario (the options' seed and --set, no
// memory loaded: each stage learns from nothing) for the robot the window already draws
std::unique_ptr<game::Session> StageSession(const DemoTour& demo, app::GameOptions opt,
                                            const sim::RobotModel& model) {
  opt.scenario = demo.Current().scenario;
  const app::GameSetup next = app::PrepareGame(opt);
  return app::StartSession(model, next.config, "");
}

// a running mean over about `n` frames
double Smooth(double mean, double x, double n) {
  return mean == 0 ? x : mean + (x - mean) / n;
}

}  // namespace

int RunGui(const GuiOptions& opt) {
  // the game first: bad input fails before any window
  app::GameOptions game_opt = opt.game;
  if (game_opt.scenario.empty()) game_opt.scenario = "circle";
  // the demo: its stages' scenarios (each checked here), starting at the stage asked for
  std::unique_ptr<DemoTour> demo;
  if (opt.demo) {
    demo = std::make_unique<DemoTour>();
    for (const DemoStage& stage : demo->Stages()) {
      app::GameOptions o = game_opt;
      o.scenario = stage.scenario;
      app::PrepareGame(o);
    }
    demo->GoTo(static_cast<size_t>(std::max(opt.demo_stage, 1) - 1));
    game_opt.scenario = demo->Current().scenario;
  }
  app::GameSetup setup = app::PrepareGame(game_opt);
  std::unique_ptr<game::Session> session =
      app::StartSession(*setup.model, setup.config, opt.load_memory);
  if (!opt.screenshot.empty()) {
    if (opt.smoke_frames <= 0) throw UsageError("--screenshot: needs --smoke-frames N");
    app::CheckOutputFile(opt.screenshot);
  }

  // the window: GL 3.3 core, multisampled as asked
  GlfwScope glfw;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, opt.samples);
  const std::string title = "sticky-hands: " + setup.scenario.name;
  std::unique_ptr<GLFWwindow, WindowDeleter> window(
      glfwCreateWindow(opt.width, opt.height, title.c_str(), nullptr, nullptr));
  if (!window) NoDisplay(glfw_error.empty() ? "no window could be created" : glfw_error);
  glfwMakeContextCurrent(window.get());
  glfwSwapInterval(opt.smoke_frames > 0 ? 0 : 1);

  AppSettings settings;  // before the context: its ini handler writes from it
  ImGuiScope imgui(window.get());
  std::optional<IniFile> ini = OpenSettings(opt, &settings);
  auto renderer = std::make_unique<render::Renderer>();
  scene::SceneBuilder builder(*setup.model);
  scene::SceneFrame frame;

  SimClock clock(session->World().Params().dt);
  CameraControl camera(scene::ViewPreset::kThreeQuarter);
  PanelState panels;
  panels.seed = static_cast<int64_t>(setup.config.seed);
  FrameStats stats;
  HandGrab grab;
  ParamPanelState params;
  params.learner = setup.config.learner;
  params.control = setup.config.control;
  // the data panels: the plots' last 30 s, the memory's file, the log and the frames
  History history;  // 30 s of log rows
  MemoryPanelState memory;
  RecordPanelState record;
  record.ffmpeg_available = !app::FindFfmpeg().empty();
  CsvRecorder csv_log;
  FrameRecorder frame_rec;
  double sim_at_start = session->Time();
  // a new game in the window (a Reset, a demo stage): the Partner panel's settings, no grab,
  // the clock from 0, no pending learner note, new plots; a CSV log ends here (its time
  // would start again)
  const auto adopt = [&](std::unique_ptr<game::Session> next) {
    session = std::move(next);
    ApplyPartnerSettings(panels, *session);
    grab.End();
    clock.Reset();
    sim_at_start = session->Time();
    params.learner_needs_reset = false;
    params.learner_message.clear();
    history.Clear();
    if (csv_log.Recording()) record.status = StopLog(csv_log);
  };
  // the settings the ini had (the defaults without one)
  panels.view = settings.view;
  panels.show_help = settings.show_help;
  camera.SetView(settings.camera);
  clock.SetSpeed(settings.speed);

  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  int frames = 0;
  double sim_seconds_spent = 0, draw_seconds_spent = 0;  // wall time in steps, in drawing
  while (!glfwWindowShouldClose(window.get())) {
    glfwPollEvents();
    const auto now = std::chrono::steady_clock::now();
    // the first frame's time is the start-up's (shaders, fonts): not owed to the simulation
    const double wall_dt = frames == 0 ? 0.0 : std::chrono::duration<double>(now - last).count();
    last = now;

    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    PanelRequests req;
    SimulationPanel(*session, clock, stats, panels, req);
    ViewPanel(camera, panels, req);
    LearnerPanel(*session, params, req);
    ControllerPanel(*session, params, req);
    PartnerPanel(*session, grab, panels);
    HelpPanel(panels);
    // a tour's caption takes the bottom of the window: the plots start folded there
    if (demo) ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
    PlotsPanel(history);
    MemoryPanel(*session, memory);
    RecordPanel(csv_log, frame_rec.Info(), record, req);
    if (demo) CaptionPanel(*demo, session->Time(), req);

    // keys and mouse over the scene (none while ImGui wants them)
    ImGuiIO& io = ImGui::GetIO();
    std::vector<int> pressed;
    for (int k : BoundKeys())
      if (ImGui::IsKeyPressed(k, false)) pressed.push_back(k);
    const bool over_scene = ImGui::IsMousePosValid() && !io.WantCaptureMouse;
    for (Action a : KeyActions(pressed, io.WantCaptureKeyboard, over_scene)) {
      switch (a) {
        case Action::kTogglePause:
          clock.TogglePause();
          break;
        case Action::kStep:
          clock.SetPaused(true);
          clock.RequestStep(io.KeyShift ? 1 : LearnerPeriodSteps(*session, clock));
          break;
        case Action::kReset:
          req.reset = true;
          break;
        case Action::kFaster:
          clock.SetSpeed(clock.Speed() * 2);
          break;
        case Action::kSlower:
          clock.SetSpeed(clock.Speed() / 2);
          break;
        case Action::kResetCamera:
          req.reset_camera = true;
          break;
        case Action::kViewFront:
        case Action::kViewSide:
        case Action::kViewTop:
        case Action::kViewThreeQuarter:
          req.view_changed = true;
          req.view = *ViewOf(a);
          break;
        case Action::kTogglePartnerLead:
          if (session->UserLeading())
            session->UserFollow();
          else
            session->UserLead(session->Hand().Position());  // held where it is
          break;
        case Action::kPartnerToScript:
          grab.End();
          session->ReturnToScript();
          break;
        case Action::kNone:
          break;
      }
    }
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window.get(), &fb_w, &fb_h);
    PointerInput pointer;
    pointer.imgui_wants_mouse = io.WantCaptureMouse;
    pointer.left = io.MouseDown[0];
    pointer.right = io.MouseDown[1];
    pointer.middle = io.MouseDown[2];
    pointer.shift = io.KeyShift;
    pointer.dx = io.MouseDelta.x;
    pointer.dy = io.MouseDelta.y;
    // MouseDelta is -FLT_MAX-ish when the pointer was outside: no motion then
    if (!ImGui::IsMousePosValid()) pointer.dx = pointer.dy = 0;
    pointer.wheel = io.MouseWheel;
    pointer.height_px = fb_h;
    // the partner's hand under the pointer: a press takes it, a drag leads it, Ctrl + wheel
    // moves its plane, the release lets the partner follow
    {
      const double sx = io.DisplaySize.x > 0 ? fb_w / io.DisplaySize.x : 1.0,
                   sy = io.DisplaySize.y > 0 ? fb_h / io.DisplaySize.y : 1.0;
      Eigen::Vector3d o, d;
      const bool ray =
          ImGui::IsMousePosValid() &&
          camera.Camera().Ray(io.MousePos.x * sx, io.MousePos.y * sy, fb_w, fb_h, &o, &d);
      const bool over_hand =
          ray && !io.WantCaptureMouse &&
          HandGrab::Hit(o, d, session->Hand().Position(), session->Hand().Params().radius) >= 0;
      if (over_hand && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !io.KeyShift &&
          grab.Begin(o, d, session->Hand().Position(),
                     camera.Camera().Eye() - session->Hand().Position()))
        session->UserLead(session->Hand().Position());
      if (grab.Active()) {
        if (!io.MouseDown[0]) {
          grab.End();
          session->UserFollow();
        } else {
          if (io.KeyCtrl && io.MouseWheel != 0) {
            grab.Nudge(io.MouseWheel);
            pointer.wheel = 0;  // not the camera's zoom
          }
          Eigen::Vector3d centre;
          if (ray && grab.Target(o, d, &centre)) session->UserLead(centre);
          pointer.left_taken = true;
        }
      }
      if (over_hand || grab.Active()) ImGui::SetMouseCursor(ImGuiMouseCursor_Hand);
    }
    camera.Apply(pointer);

    // the panels' requests
    if (req.view_changed) camera.SetView(req.view);
    if (req.reset_camera) camera.Reset();
    if (req.resume) session->Controller().Resume();
    if (req.reset) {
      game::SessionConfig cfg = session->Config();
      cfg.seed = static_cast<uint64_t>(panels.seed);
      cfg.learner = params.learner;
      cfg.control = params.control;
      // the old session stays when the new one cannot be built (a memory file gone)
      try {
        adopt(app::StartSession(*setup.model, cfg, opt.load_memory));
      } catch (const UsageError& e) {
        std::cerr << "sticky-hands: reset failed: " << e.what() << "\n";
      }
    }

    // the simulation's steps for this frame, then its picture; a demo stage that starts into
    // its scenario plays up to there as fast as it can, a frame at least every 150 ms (the
    // caption says it skips ahead)
    const bool skipping = demo && session->Time() < demo->Current().start;
    const int steps = skipping ? 0 : clock.Advance(wall_dt);
    if (req.frames_stop) record.status = frame_rec.Stop();
    if (req.frames_start) record.status = frame_rec.Start(record, fb_w, fb_h, clock.Dt());
    const auto sim0 = std::chrono::steady_clock::now();
    for (int i = 0; i < steps; ++i) {
      if (session->Step()) {
        history.Push(*session);
        csv_log.Add(session->LastRow());
      }
      frame_rec.AfterStep();  // counts the frames due by simulated time
    }
    for (int i = 1; skipping && session->Time() < demo->Current().start; ++i) {
      if (session->Step()) history.Push(*session);
      if (i % 64 == 0 && std::chrono::steady_clock::now() - sim0 > std::chrono::milliseconds(150))
        break;
    }
    const auto sim1 = std::chrono::steady_clock::now();

    // the demo: the stage's buttons, its end (not while the user has the partner's hand, held
    // or following, until P gives it back to the scenario), a new stage's session from 0
    if (demo) {
      demo->SetHold(pointer.left_taken || session->Driver() == game::PartnerDriver::kUser);
      if (req.demo_next) demo->Next();
      if (req.demo_previous) demo->Previous();
      if (req.demo_next || req.demo_previous || demo->Update(session->Time())) {
        adopt(StageSession(*demo, game_opt, *setup.model));
        panels.seed = static_cast<int64_t>(session->Config().seed);
        params.learner = session->Config().learner;
        params.control = session->Config().control;
        glfwSetWindowTitle(window.get(),
                           ("sticky-hands: " + session->Config().scenario.name).c_str());
      }
    }

    // the app's settings, marked for ImGui's next save when they changed, and the save
    const AppSettings now_settings{panels.view, camera.Preset(), clock.Speed(), panels.show_help};
    if (now_settings != settings) {
      settings = now_settings;
      ImGui::MarkIniSettingsDirty();
    }
    if (io.WantSaveIniSettings) {
      SaveSettings(ini);
      io.WantSaveIniSettings = false;
    }
    sim_seconds_spent += std::chrono::duration<double>(sim1 - sim0).count();
    ImGui::Render();
    // a minimised window has no pixels: the game goes on, nothing is drawn
    if (fb_w > 0 && fb_h > 0) {
      builder.Fill(*session, panels.view, &frame);
      if (session->Driver() == game::PartnerDriver::kUser) AddUserMarks(*session, grab, &frame);
      glBindFramebuffer(GL_FRAMEBUFFER, 0);
      glViewport(0, 0, fb_w, fb_h);
      renderer->Draw(frame, camera.Camera(), fb_w, fb_h);
      // the Record panel's frames: the scene, before the panels are drawn over it
      if (frame_rec.Due()) {
        // an mp4's frame is the window less an odd row or column; another size is refused
        const bool fits = fb_w - frame_rec.Width() <= 1 && fb_h - frame_rec.Height() <= 1;
        frame_rec.Write(fits ? ReadBackBuffer(frame_rec.Width(), frame_rec.Height())
                             : ReadBackBuffer(fb_w, fb_h));
        if (Outcome e = frame_rec.TakeError(); !e.message.empty()) record.status = e;
      }
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
      // the Record panel's screenshot: the window as drawn, panels included
      if (!req.screenshot.empty()) {
        try {
          render::WritePng(req.screenshot, ReadBackBuffer(fb_w, fb_h));
          record.status = {true, "saved " + req.screenshot};
        } catch (const render::RenderError& e) {
          record.status = {false, std::string("screenshot failed: ") + e.what()};
        }
      }
    } else if (!req.screenshot.empty()) {
      record.status = {false, "screenshot: the window has no pixels (minimised)"};
    }
    ++frames;

    if (wall_dt > 0) {
      // the mean frame time (a mean of 1 / dt would weigh the quick frames too much)
      stats.frame_ms = Smooth(stats.frame_ms, 1000.0 * wall_dt, 30);
      stats.fps = 1000.0 / stats.frame_ms;
      stats.sim_ratio = Smooth(stats.sim_ratio, steps * clock.Dt() / wall_dt, 30);
    }
    const bool last_frame = opt.smoke_frames > 0 && frames >= opt.smoke_frames;
    if (last_frame && !opt.screenshot.empty()) {
      if (fb_w <= 0 || fb_h <= 0)
        throw UsageError("--screenshot: the window has no pixels (minimised?)");
      try {
        render::WritePng(opt.screenshot, ReadBackBuffer(fb_w, fb_h));
      } catch (const render::RenderError& e) {
        throw UsageError(std::string("--screenshot: ") + e.what());
      }
    }
    glfwSwapBuffers(window.get());
    // drawing: the scene, the panels, the swap (it waits for the rasteriser)
    draw_seconds_spent +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - sim1).count();
    if (last_frame) break;
  }

  // the log and the frames still running go into place (the window closes)
  for (const Outcome& o : {StopLog(csv_log), frame_rec.Stop()})
    if (!o.ok) std::cerr << "sticky-hands: " << o.message << "\n";

  if (opt.smoke_frames > 0) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    int fb_w = 0, fb_h = 0;
    glfwGetFramebufferSize(window.get(), &fb_w, &fb_h);
    nlohmann::ordered_json j;
    j["frames"] = frames;
    j["fps"] = wall > 0 ? frames / wall : 0.0;
    j["wall_seconds"] = wall;
    j["sim_seconds"] = session->Time() - sim_at_start;
    j["steps"] = clock.Steps();
    j["dropped_steps"] = clock.DroppedSteps();
    // where a frame's time went (ms, means over the frames)
    j["step_ms_per_frame"] = frames > 0 ? 1000.0 * sim_seconds_spent / frames : 0.0;
    j["draw_ms_per_frame"] = frames > 0 ? 1000.0 * draw_seconds_spent / frames : 0.0;
    j["samples"] = opt.samples;
    j["width"] = fb_w;
    j["height"] = fb_h;
    j["scenario"] = session->Config().scenario.name;
    // the settings in force (from the ini, when one was read)
    j["camera"] = std::string(scene::ViewName(camera.Preset()));
    j["speed"] = clock.Speed();
    j["settings"] = ini ? ini->Path() : std::string();
    if (demo) {
      j["demo_stage"] = demo->StageIndex() + 1;
      j["caption"] = demo->CaptionAt(session->Time());
    }
    j["gl"] = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    if (!opt.screenshot.empty()) j["screenshot"] = opt.screenshot;
    std::cout << j.dump() << "\n";
  }
  // the layout and settings as they are at the end
  SaveSettings(ini);
  // GL objects go while the context is current
  renderer.reset();
  return 0;
}

}  // namespace sticky::gui
