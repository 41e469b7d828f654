#include "sticky/gui/gui_app.h"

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
#include <cmath>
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

#include "sticky/app/cli_common.h"
#include "sticky/app/frame_output.h"
#include "sticky/gui/data_panels.h"
#include "sticky/gui/demo.h"
#include "sticky/gui/frame_recorder.h"
#include "sticky/gui/input.h"
#include "sticky/gui/panels.h"
#include "sticky/gui/param_panels.h"
#include "sticky/gui/settings.h"
#include "sticky/gui/sim_clock.h"
#include "sticky/io/outputs.h"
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
  // driver, which leaves allocations of its own behind (LeakSanitizer reports them from
  // glfwTerminate under CI's ASan build, as from eglTerminate for the offscreen context);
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

// The keys pressed since the last frame, each press once, with its modifiers: ImGui 1.86
// (Debian 12's) reads a key's state once a frame, so a tap shorter than a frame never showed
// as pressed (GuiDriven.AKeyTappedFasterThanAFrameStillActs). Fed by the window's key callback,
// which hands every key to ImGui's first.
struct KeyTaps {
  struct Press {
    int key = 0, mods = 0;
  };
  std::vector<Press> presses;
  GLFWwindow* window = nullptr;

  void Install(GLFWwindow* w) {
    window = w;
    glfwSetWindowUserPointer(w, this);
    glfwSetKeyCallback(w, OnKey);
  }
  // the callback stays (it still hands keys to ImGui) but finds no queue
  ~KeyTaps() {
    if (window != nullptr) glfwSetWindowUserPointer(window, nullptr);
  }
  static void OnKey(GLFWwindow* w, int key, int scancode, int action, int mods) {
    ImGui_ImplGlfw_KeyCallback(w, key, scancode, action, mods);
    auto* taps = static_cast<KeyTaps*>(glfwGetWindowUserPointer(w));
    if (taps != nullptr && action == GLFW_PRESS) taps->presses.push_back({key, mods});
  }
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
  // the plane faces the eye: a small square on it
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

// why the settings cannot be kept, said once on stderr
void SettingsNotKept(const std::string& why) {
  std::cerr << "sticky-hands: " << why << ": the window's layout and settings are not kept\n";
}

// the ini the options ask for (its folder created), read into ImGui and *s; none, for no
// persistence (one line on stderr when the folder cannot be had). s outlives the context.
std::optional<IniFile> OpenSettings(const GuiOptions& opt, AppSettings* s) {
  RegisterSettingsHandler(s);
  if (opt.no_settings) return std::nullopt;
  std::string dir = opt.config_dir;
  if (dir.empty()) {
    // a scripted run is a check or a recording: it leaves the user's config alone
    if (opt.smoke_frames > 0 || opt.seconds > 0) return std::nullopt;
    dir = ConfigDirFor(std::getenv("XDG_CONFIG_HOME"), std::getenv("HOME"));
  }
  if (dir.empty()) {
    SettingsNotKept("no HOME");
    return std::nullopt;
  }
  IniFile ini((std::filesystem::path(dir) / "imgui.ini").string());
  try {
    ini.PrepareFolder();
  } catch (const io::OutputError& e) {
    SettingsNotKept(e.what());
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
  try {
    ini->Write(std::string_view(text, size));
  } catch (const io::OutputError& e) {
    SettingsNotKept(e.what());
    ini.reset();
  }
}

// the demo's current stage: a session of its scenario (the options' seed and --set, no
// memory loaded: each stage learns from nothing) for the robot the window already draws
std::unique_ptr<game::Session> StageSession(const DemoTour& demo, app::GameOptions opt,
                                            const robot::RobotModel& model) {
  opt.scenario = demo.Current().scenario;
  const app::GameSetup next = app::PrepareGame(opt);
  return app::StartSession(model, next.config, "");
}

// a running mean over about `n` frames
double Smooth(double mean, double x, double n) {
  return mean == 0 ? x : mean + (x - mean) / n;
}

// The window's game: built once from the options (the game checked before any window), then a
// frame at a time, each frame a few small steps in order, as MuJoCo's `simulate` splits its
// loop: the panels, the keys, the mouse, the panels' requests, the simulation's steps, the
// tour, the settings, the picture, the frame's end.
class GuiApp {
 public:
  explicit GuiApp(const GuiOptions& opt);
  int Run();

 private:
  struct Prepared {
    app::GameOptions game;
    app::GameSetup setup;
    std::unique_ptr<DemoTour> demo;
  };
  static Prepared Prepare(const GuiOptions& opt);
  static GLFWwindow* OpenWindow(const GuiOptions& opt, const std::string& title);

  // a frame's steps, in order
  double FrameTime();
  void DrawPanels(PanelRequests& req);
  void DrawEveryPanel(PanelRequests& req);
  void ApplyKeys(PanelRequests& req);
  PointerInput ReadPointer() const;
  void ApplyMouse(PointerInput& pointer);
  void CarryOut(const PanelRequests& req);
  int StepGame(double wall_dt);
  void UpdateDemo(const PanelRequests& req, bool hand_held);
  void KeepSettings();
  void FollowDisplay();
  void DrawFrame(const PanelRequests& req);
  bool EndFrame(double wall_dt, int steps);
  void PrintRunLine() const;
  // the steps a timed run takes (--seconds)
  int64_t TimedSteps() const { return std::llround(opt_.seconds / clock_.Dt()); }

  void Adopt(std::unique_ptr<game::Session> next);
  void ToggleFullScreen();
  void TourCamera(const PointerInput& pointer, double wall_dt);

  const GuiOptions opt_;
  Prepared prep_;
  std::unique_ptr<game::Session> session_;
  GlfwScope glfw_;
  std::unique_ptr<GLFWwindow, WindowDeleter> window_;
  AppSettings settings_;  // before the context: its ini handler writes from it
  ImGuiScope imgui_;
  KeyTaps taps_;  // after imgui_: its callback is the window's from then on
  std::optional<IniFile> ini_;
  std::unique_ptr<render::Renderer> renderer_;
  scene::SceneBuilder builder_;
  scene::SceneFrame frame_;

  SimClock clock_;
  CameraControl camera_{scene::ViewPreset::kThreeQuarter};
  PanelState panels_;
  FrameStats stats_;
  HandGrab grab_;
  ParamPanelState params_;
  // the data panels: the plots' last seconds, the memory's file, the log and the frames
  History history_;
  MemoryPanelState memory_;
  RecordPanelState record_;
  CsvRecorder csv_log_;
  FrameRecorder frame_rec_;
  double sim_at_start_ = 0;
  int64_t steps_run_ = 0;          // since the window opened, across resets
  bool press_meant_hand_ = false;  // the left button went down on (or for) the hand
  // the tour's camera: the caption whose shot it moves to, and whether the user has taken
  // the camera since (then it is theirs until the next caption)
  int shot_caption_ = -2;
  size_t shot_stage_ = 0;
  bool camera_taken_ = false;
  int windowed_[4] = {0, 0, 0, 0};  // x, y, width, height before full screen

  // the frame loop's times
  std::chrono::steady_clock::time_point t0_, last_, sim_end_;
  int frames_ = 0, fb_w_ = 0, fb_h_ = 0;
  ImVec2 layout_at_{0, 0};  // the display's size the panels were laid out for (0: none yet)
  double sim_seconds_spent_ = 0, draw_seconds_spent_ = 0;  // wall time in steps, in drawing
};

GuiApp::Prepared GuiApp::Prepare(const GuiOptions& opt) {
  Prepared p;
  p.game = opt.game;
  if (p.game.scenario.empty()) p.game.scenario = "circle";
  // the demo: its stages' scenarios (each checked here), starting at the stage asked for
  if (opt.demo) {
    p.demo = std::make_unique<DemoTour>();
    for (const DemoStage& stage : p.demo->Stages()) {
      app::GameOptions o = p.game;
      o.scenario = stage.scenario;
      app::PrepareGame(o);
    }
    p.demo->GoTo(static_cast<size_t>(std::max(opt.demo_stage, 1) - 1));
    p.game.scenario = p.demo->Current().scenario;
  }
  p.setup = app::PrepareGame(p.game);
  if (!opt.screenshot.empty()) {
    if (opt.smoke_frames <= 0 && opt.seconds <= 0)
      throw UsageError("--screenshot: needs --smoke-frames N or --seconds S");
  }
  // the two files a timed run writes, checked together (one file for both is refused)
  io::OutputPlan outputs;
  if (!opt.screenshot.empty()) outputs.Add(opt.screenshot, "--screenshot");
  if (!opt.log.empty()) outputs.Add(opt.log, "--log");
  outputs.Check();
  return p;
}

// the window: GL 3.3 core, multisampled as asked, its context current
GLFWwindow* GuiApp::OpenWindow(const GuiOptions& opt, const std::string& title) {
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_SAMPLES, opt.samples);
  GLFWwindow* w = glfwCreateWindow(opt.width, opt.height, title.c_str(), nullptr, nullptr);
  if (!w) NoDisplay(glfw_error.empty() ? "no window could be created" : glfw_error);
  glfwMakeContextCurrent(w);
  // a smoke run draws as fast as it can; a timed run keeps to the display like play by hand
  glfwSwapInterval(opt.smoke_frames > 0 ? 0 : 1);
  return w;
}

GuiApp::GuiApp(const GuiOptions& opt)
    : opt_(opt),
      prep_(Prepare(opt)),
      session_(app::StartSession(*prep_.setup.model, prep_.setup.config, opt.load_memory)),
      window_(OpenWindow(opt, "sticky-hands: " + prep_.setup.scenario.name)),
      imgui_(window_.get()),
      ini_(OpenSettings(opt, &settings_)),
      renderer_(std::make_unique<render::Renderer>()),
      builder_(*prep_.setup.model),
      clock_(session_->World().Params().dt) {
  taps_.Install(window_.get());
  panels_.seed = static_cast<int64_t>(prep_.setup.config.seed);
  params_.learner = prep_.setup.config.learner;
  params_.control = prep_.setup.config.control;
  record_.ffmpeg_available = !app::FindFfmpeg().empty();
  sim_at_start_ = session_->Time();
  // the settings the ini had (the defaults without one)
  panels_.view = settings_.view;
  panels_.show_help = settings_.show_help;
  camera_.SetView(settings_.camera);
  clock_.SetSpeed(settings_.speed);
  layout_at_ =
      ImVec2(static_cast<float>(settings_.display_w), static_cast<float>(settings_.display_h));
  // --log: from the first step, as play writes it
  if (!opt.log.empty()) {
    record_.csv_path = opt.log;
    record_.status = StartLog(csv_log_, opt.log);
    if (!record_.status.ok) throw UsageError("--log: " + record_.status.message);
  }
}

// a new game in the window (a Reset, a demo stage): the Partner panel's settings, no grab,
// the clock from 0, no pending learner note, new plots; a CSV log is kept as it is (its time
// would start again) and goes on in a new numbered file, said in the Record panel
void GuiApp::Adopt(std::unique_ptr<game::Session> next) {
  session_ = std::move(next);
  ApplyPartnerSettings(panels_, *session_);
  grab_.End();
  clock_.Reset();
  sim_at_start_ = session_->Time();
  params_.learner_needs_reset = false;
  params_.learner_message.clear();
  history_.Clear();
  if (csv_log_.Recording()) record_.status = ContinueLog(csv_log_);
}

// the tour's shots: each caption eases the camera to what it talks about, unless the user
// turns the camera meanwhile (then it stays theirs until the next)
void GuiApp::TourCamera(const PointerInput& pointer, double wall_dt) {
  const DemoTour* demo = prep_.demo.get();
  if (!demo) return;
  const int caption = demo->CaptionIndexAt(session_->Time());
  if (caption != shot_caption_ || demo->StageIndex() != shot_stage_) {
    shot_caption_ = caption;
    shot_stage_ = demo->StageIndex();
    camera_taken_ = false;
  }
  if (!pointer.imgui_wants_mouse && (DragFor(pointer) != Drag::kNone || pointer.wheel != 0))
    camera_taken_ = true;
  if (camera_taken_ || camera_.Following()) return;
  const Shot shot = demo->ShotAt(session_->Time());
  if (shot == Shot::kWide) {
    const scene::Camera wide = scene::Camera::Preset(camera_.Preset());
    const double size =
        wide.orthographic ? wide.ortho_height : 2 * wide.distance * std::tan(0.5 * wide.fov_y);
    camera_.EaseTo(wide.target, size, wall_dt, 0.8);
    return;
  }
  // the loop's shot eases its centre slowly, so the camera does not swing round with the hand
  const Eigen::Vector3d contact =
      0.5 * (session_->Controller().Status().hand + session_->Hand().Position());
  camera_.EaseTo(contact, ShotSize(shot), wall_dt, shot == Shot::kLoop ? 1.5 : 0.6);
}

// F11: the primary monitor's whole screen at its mode, or back to the window as it was
void GuiApp::ToggleFullScreen() {
  GLFWwindow* w = window_.get();
  if (glfwGetWindowMonitor(w)) {
    glfwSetWindowMonitor(w, nullptr, windowed_[0], windowed_[1], windowed_[2], windowed_[3], 0);
    return;
  }
  GLFWmonitor* monitor = glfwGetPrimaryMonitor();
  const GLFWvidmode* mode = monitor ? glfwGetVideoMode(monitor) : nullptr;
  if (!mode) return;
  glfwGetWindowPos(w, &windowed_[0], &windowed_[1]);
  glfwGetWindowSize(w, &windowed_[2], &windowed_[3]);
  glfwSetWindowMonitor(w, monitor, 0, 0, mode->width, mode->height, mode->refreshRate);
}

int GuiApp::Run() {
  t0_ = last_ = std::chrono::steady_clock::now();
  while (!glfwWindowShouldClose(window_.get())) {
    const double wall_dt = FrameTime();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    FollowDisplay();
    PanelRequests req;
    DrawPanels(req);
    ApplyKeys(req);
    ResetDialog(session_->Controller().Learner().Memory().Size(), req);
    PointerInput pointer = ReadPointer();
    ApplyMouse(pointer);
    camera_.Apply(pointer);
    camera_.Follow(session_->Controller().Status().hand, session_->Hand().Position(), wall_dt);
    TourCamera(pointer, wall_dt);
    CarryOut(req);
    const int steps = StepGame(wall_dt);
    UpdateDemo(req, pointer.left_taken);
    KeepSettings();
    DrawFrame(req);
    if (EndFrame(wall_dt, steps)) break;
  }
  // the log and the frames still running go into place (the window closes)
  for (const Outcome& o : {StopLog(csv_log_), frame_rec_.Stop()})
    if (!o.ok) std::cerr << "sticky-hands: " << o.message << "\n";
  if (opt_.smoke_frames > 0 || opt_.seconds > 0) PrintRunLine();
  // the layout and settings as they are at the end
  SaveSettings(ini_);
  // a state gone non-finite is an error, as in play
  return session_->Summarize().finite ? 0 : 1;
}

// the events, the framebuffer's size, the wall time since the last frame (the first frame's
// is the start-up's, shaders and fonts: not owed to the simulation)
double GuiApp::FrameTime() {
  glfwPollEvents();
  glfwGetFramebufferSize(window_.get(), &fb_w_, &fb_h_);
  const auto now = std::chrono::steady_clock::now();
  const double wall_dt = frames_ == 0 ? 0.0 : std::chrono::duration<double>(now - last_).count();
  last_ = now;
  return wall_dt;
}

void GuiApp::DrawPanels(PanelRequests& req) {
  game::Session& s = *session_;
  // on the scene whatever Tab hides: who leads, the selected hand's hint, a freeze's banner
  LeadSign(s);
  if (grab_.Selected() && !grab_.Active())
    ImGui::GetBackgroundDrawList()->AddText(
        ImVec2(12, ImGui::GetIO().DisplaySize.y - 2 * ImGui::GetFontSize()),
        IM_COL32(120, 210, 255, 255),
        "hand selected: a left drag anywhere leads it (G or Esc: let go of the selection)");
  if (panels_.hidden) {
    ImGui::GetBackgroundDrawList()->AddText(ImVec2(12, 10), IM_COL32(200, 200, 200, 160),
                                            "Tab: panels");
  } else {
    DrawEveryPanel(req);
  }
  // last: in front of any panel clicked this frame
  FreezeBanner(s, req);
}

void GuiApp::DrawEveryPanel(PanelRequests& req) {
  game::Session& s = *session_;
  SimulationPanel(s, clock_, stats_, panels_, req);
  ViewPanel(camera_, panels_, req);
  // a tour is watched: its parameter panels stay out of the way
  if (!prep_.demo) {
    LearnerPanel(s, params_, req);
    ControllerPanel(s, params_);
  }
  PartnerPanel(s, grab_, panels_);
  HelpPanel(panels_);
  // a tour's caption takes the bottom of the window: the plots start folded there
  if (prep_.demo) ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
  PlotsPanel(history_);
  MemoryPanel(s, memory_);
  RecordPanel(csv_log_, frame_rec_.Info(), record_, req);
  if (prep_.demo) CaptionPanel(*prep_.demo, s.Time(), req);
}

// the keys over the scene (none while ImGui wants the keyboard or the pointer is on a panel)
void GuiApp::ApplyKeys(PanelRequests& req) {
  ImGuiIO& io = ImGui::GetIO();
  std::vector<int> pressed;
  bool shift_step = false;  // Shift+N: one physics step
  for (const KeyTaps::Press& p : taps_.presses) {
    pressed.push_back(p.key);
    if (p.key == GLFW_KEY_N) shift_step = (p.mods & GLFW_MOD_SHIFT) != 0;
  }
  taps_.presses.clear();
  const bool over_scene = ImGui::IsMousePosValid() && !io.WantCaptureMouse;
  game::Session& s = *session_;
  for (Action a : KeyActions(pressed, io.WantCaptureKeyboard, over_scene)) {
    switch (a) {
      case Action::kTogglePause:
        clock_.TogglePause();
        break;
      case Action::kStep:
        clock_.SetPaused(true);
        clock_.RequestStep(shift_step ? 1 : LearnerPeriodSteps(s, clock_));
        break;
      case Action::kReset:
        req.reset = true;
        break;
      case Action::kFaster:
        clock_.SetSpeed(clock_.Speed() * 2);
        break;
      case Action::kSlower:
        clock_.SetSpeed(clock_.Speed() / 2);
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
        if (s.UserLeading())
          s.UserFollow();
        else
          s.UserLead(s.Hand().Position());  // held where it is
        break;
      case Action::kPartnerToScript:
        grab_.End();
        grab_.Select(false);
        s.ReturnToScript();
        break;
      case Action::kSelectHand:
        grab_.Select(!grab_.Selected());
        break;
      case Action::kDeselect:
        grab_.Select(false);
        break;
      case Action::kResume:
        req.resume = true;
        break;
      case Action::kTogglePanels:
        panels_.hidden = !panels_.hidden;
        break;
      case Action::kFullScreen:
        ToggleFullScreen();
        break;
      case Action::kFollowContact:
        camera_.SetFollow(!camera_.Following());
        break;
      case Action::kNone:
        break;
    }
  }
}

// the mouse over the scene for the camera
PointerInput GuiApp::ReadPointer() const {
  const ImGuiIO& io = ImGui::GetIO();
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
  pointer.height_px = fb_h_;
  return pointer;
}

// the partner's hand under the pointer: a press takes it, a drag leads it, Ctrl + wheel moves
// its plane, the release lets the partner follow
void GuiApp::ApplyMouse(PointerInput& pointer) {
  const ImGuiIO& io = ImGui::GetIO();
  game::Session& s = *session_;
  const double sx = io.DisplaySize.x > 0 ? fb_w_ / io.DisplaySize.x : 1.0,
               sy = io.DisplaySize.y > 0 ? fb_h_ / io.DisplaySize.y : 1.0;
  Eigen::Vector3d o, d;
  const bool ray =
      ImGui::IsMousePosValid() &&
      camera_.Camera().Ray(io.MousePos.x * sx, io.MousePos.y * sy, fb_w_, fb_h_, &o, &d);
  const Eigen::Vector3d hand = s.Hand().Position();
  // on or near the hand's disc on the screen (in the pointer's points, not the framebuffer's
  // pixels), or anywhere once it is selected (G)
  Eigen::Vector2d disc = Eigen::Vector2d::Constant(NAN);
  double disc_r = 0;
  if (ScreenDisc(camera_.Camera(), hand, s.Hand().Params().radius, fb_w_, fb_h_, &disc, &disc_r)) {
    disc = Eigen::Vector2d(disc.x() / sx, disc.y() / sy);
    disc_r /= sy;
  }
  const bool takes =
      ray && !io.WantCaptureMouse &&
      (HandGrab::Hit(o, d, hand, s.Hand().Params().radius) >= 0 ||
       HandGrab::PressTakes(grab_.Selected(), Eigen::Vector2d(io.MousePos.x, io.MousePos.y), disc,
                            disc_r));
  if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !io.KeyShift) {
    // a press that meant the hand never orbits, even when the plane cannot be had
    press_meant_hand_ = takes;
    if (takes && grab_.Begin(o, d, hand, camera_.Camera().Eye() - hand)) s.UserLead(hand);
  }
  if (!io.MouseDown[0]) press_meant_hand_ = false;
  if (press_meant_hand_) pointer.left_taken = true;
  if (grab_.Active()) {
    if (!io.MouseDown[0]) {
      grab_.End();
      s.UserFollow();
    } else {
      if (io.KeyCtrl && io.MouseWheel != 0) {
        grab_.Nudge(io.MouseWheel);
        pointer.wheel = 0;  // not the camera's zoom
      }
      Eigen::Vector3d centre;
      if (ray && grab_.Target(o, d, &centre)) s.UserLead(centre);
      pointer.left_taken = true;
    }
  }
  if (takes || grab_.Active()) ImGui::SetMouseCursor(ImGuiMouseCursor_Hand);
}

// the panels' requests that change the game or the camera
void GuiApp::CarryOut(const PanelRequests& req) {
  if (req.view_changed) camera_.SetView(req.view);
  if (req.reset_camera) camera_.Reset();
  if (req.toggle_follow) camera_.SetFollow(!camera_.Following());
  if (req.resume) session_->Controller().Resume();
  if (req.reset && req.reset_confirmed) {
    game::SessionConfig cfg = session_->Config();
    cfg.seed = static_cast<uint64_t>(panels_.seed);
    cfg.learner = params_.learner;
    cfg.control = params_.control;
    // the old session stays when the new one cannot be built (a memory file gone)
    try {
      std::unique_ptr<game::Session> next =
          app::StartSession(*prep_.setup.model, cfg, opt_.load_memory);
      const Outcome kept = req.reset_keep_memory ? CarryMemory(*session_, *next) : Outcome{};
      Adopt(std::move(next));
      if (!kept.message.empty()) memory_.status = kept;
    } catch (const std::exception& e) {
      std::cerr << "sticky-hands: reset failed: " << e.what() << "\n";
    }
  }
  if (req.frames_stop) record_.status = frame_rec_.Stop();
  if (req.frames_start) record_.status = frame_rec_.Start(record_, fb_w_, fb_h_, clock_.Dt());
}

// the simulation's steps for this frame; a demo stage that starts into its scenario plays up
// to there as fast as it can, drawing a frame now and then (the caption says it skips ahead)
int GuiApp::StepGame(double wall_dt) {
  game::Session& s = *session_;
  const bool skipping = prep_.demo && s.Time() < prep_.demo->Current().start;
  int steps = skipping ? 0 : clock_.Advance(wall_dt);
  // a timed run ends on its step exactly
  if (opt_.seconds > 0)
    steps =
        static_cast<int>(std::min<int64_t>(steps, std::max<int64_t>(0, TimedSteps() - steps_run_)));
  steps_run_ += steps;
  const auto sim0 = std::chrono::steady_clock::now();
  for (int i = 0; i < steps; ++i) {
    if (s.Step()) {
      history_.Push(s);
      csv_log_.Add(s.LastRow());
    }
    frame_rec_.AfterStep();  // counts the frames due by simulated time
  }
  for (int i = 1; skipping && s.Time() < prep_.demo->Current().start; ++i) {
    if (s.Step()) history_.Push(s);
    if (i % 64 == 0 && std::chrono::steady_clock::now() - sim0 > std::chrono::milliseconds(150))
      break;
  }
  sim_end_ = std::chrono::steady_clock::now();
  sim_seconds_spent_ += std::chrono::duration<double>(sim_end_ - sim0).count();
  return steps;
}

// the tour: the stage's buttons, its end (not while the user has the partner's hand, held or
// following, until P gives it back to the scenario), a new stage's session from 0
void GuiApp::UpdateDemo(const PanelRequests& req, bool hand_held) {
  DemoTour* demo = prep_.demo.get();
  if (!demo) return;
  demo->SetHold(hand_held || session_->Driver() == game::PartnerDriver::kUser);
  if (req.demo_next) demo->Next();
  if (req.demo_previous) demo->Previous();
  if (req.demo_next || req.demo_previous || demo->Update(session_->Time())) {
    Adopt(StageSession(*demo, prep_.game, *prep_.setup.model));
    panels_.seed = static_cast<int64_t>(session_->Config().seed);
    params_.learner = session_->Config().learner;
    params_.control = session_->Config().control;
    glfwSetWindowTitle(window_.get(),
                       ("sticky-hands: " + session_->Config().scenario.name).c_str());
  }
}

// full screen, a resized window, or a layout kept at another size: the panels on the right
// and at the bottom go with their edges (GuiSmoke.ALayoutKeptAtAnotherSizeOpensInItsShape)
void GuiApp::FollowDisplay() {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  if (layout_at_.x > 0 && layout_at_.y > 0 &&
      (display.x != layout_at_.x || display.y != layout_at_.y)) {
    // the first frame: the panels are made from the kept layout in it
    if (frames_ == 0) {
      FollowKeptLayout(layout_at_, display);
    } else {
      FollowDisplayEdges(layout_at_, display);
    }
  }
  layout_at_ = display;
}

// the app's settings, marked for ImGui's next save when they changed, and the save
void GuiApp::KeepSettings() {
  const AppSettings now{panels_.view,
                        camera_.Preset(),
                        clock_.Speed(),
                        panels_.show_help,
                        static_cast<int>(layout_at_.x),
                        static_cast<int>(layout_at_.y)};
  if (now != settings_) {
    settings_ = now;
    ImGui::MarkIniSettingsDirty();
  }
  ImGuiIO& io = ImGui::GetIO();
  if (io.WantSaveIniSettings) {
    SaveSettings(ini_);
    io.WantSaveIniSettings = false;
  }
}

// the scene, the recorded frame, the panels over it, the panel's screenshot; a minimised
// window has no pixels: the game goes on, nothing is drawn
void GuiApp::DrawFrame(const PanelRequests& req) {
  ImGui::Render();
  if (fb_w_ <= 0 || fb_h_ <= 0) {
    if (!req.screenshot.empty())
      record_.status = {false, "screenshot: the window has no pixels (minimised)"};
    return;
  }
  builder_.Fill(*session_, panels_.view, &frame_);
  if (session_->Driver() == game::PartnerDriver::kUser) AddUserMarks(*session_, grab_, &frame_);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  glViewport(0, 0, fb_w_, fb_h_);
  renderer_->Draw(frame_, camera_.Camera(), fb_w_, fb_h_);
  // the Record panel's frames: the scene, before the panels are drawn over it; an mp4's frame
  // is the window less an odd row or column, another size is refused
  if (frame_rec_.Due()) {
    const bool fits = fb_w_ - frame_rec_.Width() <= 1 && fb_h_ - frame_rec_.Height() <= 1;
    frame_rec_.Write(fits ? ReadBackBuffer(frame_rec_.Width(), frame_rec_.Height())
                          : ReadBackBuffer(fb_w_, fb_h_));
    if (Outcome e = frame_rec_.TakeError(); !e.message.empty()) record_.status = e;
  }
  ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
  // the Record panel's screenshot: the window as drawn, panels included
  if (!req.screenshot.empty()) {
    try {
      render::WritePng(req.screenshot, ReadBackBuffer(fb_w_, fb_h_));
      record_.status = {true, "saved " + req.screenshot};
    } catch (const render::RenderError& e) {
      record_.status = {false, std::string("screenshot failed: ") + e.what()};
    }
  }
}

// the frame's statistics, a smoke run's screenshot, the swap; true when the run is done
bool GuiApp::EndFrame(double wall_dt, int steps) {
  ++frames_;
  if (wall_dt > 0) {
    // the mean frame time (a mean of 1 / dt would weigh the quick frames too much)
    stats_.frame_ms = Smooth(stats_.frame_ms, 1000.0 * wall_dt, 30);
    stats_.fps = 1000.0 / stats_.frame_ms;
    stats_.sim_ratio = Smooth(stats_.sim_ratio, steps * clock_.Dt() / wall_dt, 30);
  }
  const bool last_frame = (opt_.smoke_frames > 0 && frames_ >= opt_.smoke_frames) ||
                          (opt_.seconds > 0 && steps_run_ >= TimedSteps());
  if (last_frame && !opt_.screenshot.empty()) {
    if (fb_w_ <= 0 || fb_h_ <= 0)
      throw UsageError("--screenshot: the window has no pixels (minimised?)");
    try {
      render::WritePng(opt_.screenshot, ReadBackBuffer(fb_w_, fb_h_));
    } catch (const render::RenderError& e) {
      throw render::RenderError(std::string("--screenshot: ") + e.what());
    }
  }
  glfwSwapBuffers(window_.get());
  // drawing: the scene, the panels, the swap (it waits for the rasteriser)
  draw_seconds_spent_ +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sim_end_).count();
  return last_frame;
}

// a scripted run's line: a timed run's starts with play's summary of the game since the last
// reset; then the window's frames and where their time went
void GuiApp::PrintRunLine() const {
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  nlohmann::ordered_json j;
  if (opt_.seconds > 0) {
    j = app::SummaryJson(*session_, wall);
    j["log"] = opt_.log.empty() ? std::string() : record_.csv_path;
  }
  j["frames"] = frames_;
  j["fps"] = wall > 0 ? frames_ / wall : 0.0;
  j["wall_seconds"] = wall;
  j["sim_seconds"] = session_->Time() - sim_at_start_;
  if (opt_.seconds <= 0) j["steps"] = clock_.Steps();
  j["dropped_steps"] = clock_.DroppedSteps();
  // where a frame's time went (ms, means over the frames)
  j["step_ms_per_frame"] = frames_ > 0 ? 1000.0 * sim_seconds_spent_ / frames_ : 0.0;
  j["draw_ms_per_frame"] = frames_ > 0 ? 1000.0 * draw_seconds_spent_ / frames_ : 0.0;
  j["samples"] = opt_.samples;
  j["width"] = fb_w_;
  j["height"] = fb_h_;
  if (opt_.seconds <= 0) j["scenario"] = session_->Config().scenario.name;
  // the settings in force (from the ini, when one was read)
  j["camera"] = std::string(scene::ViewName(camera_.Preset()));
  j["speed"] = clock_.Speed();
  j["settings"] = ini_ ? ini_->Path() : std::string();
  if (prep_.demo) {
    j["demo_stage"] = prep_.demo->StageIndex() + 1;
    j["caption"] = prep_.demo->CaptionAt(session_->Time());
  }
  j["gl"] = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  if (!opt_.screenshot.empty()) j["screenshot"] = opt_.screenshot;
  std::cout << j.dump() << "\n";
}

}  // namespace

int RunGui(const GuiOptions& opt) {
  GuiApp app(opt);
  return app.Run();
}

}  // namespace sticky::gui
