// End-to-end tests of `sticky-hands gui`: refused in one line with no display, and under a
// virtual X server (Xvfb, started here on a free display) a smoke run whose screenshot holds
// the robot and the panels.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "humanoid.h"
#include "log_csv.h"
#include "run_program.h"
#include "sticky/game/session.h"
#include "sticky/render/offscreen.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/scenario.h"
#include "sticky/scene/builder.h"
#include "sticky/scene/camera.h"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using sticky::testing::Describe;
using sticky::testing::ExpectOneLineError;
using sticky::testing::RunResult;

class GuiNoDisplay : public sticky::testing::ProgramTest {
 protected:
  GuiNoDisplay() : ProgramTest("sticky_gui_") {}
};

TEST_F(GuiNoDisplay, SaysSoInOneLineAndHowToRunHeadless) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"gui", "--scenario", "circle"}, std::vector<std::string>{}}) {
    const RunResult r = sticky::testing::RunProgram(io_, args, {"DISPLAY="});
    ExpectOneLineError(r, {"no display", "sticky-hands play --scenario NAME --frames 30"});
  }
}

TEST_F(GuiNoDisplay, BadInputIsRefusedBeforeAnyWindow) {
  ExpectOneLineError(
      sticky::testing::RunProgram(io_, {"gui", "--scenario", "no-such-scenario"}, {"DISPLAY="}),
      {"no-such-scenario"});
  ExpectOneLineError(
      sticky::testing::RunProgram(io_, {"gui", "--screenshot", P("x.png")}, {"DISPLAY="}),
      {"--screenshot", "--smoke-frames"});
  // a timed run's two files on one path, before any window
  ExpectOneLineError(
      sticky::testing::RunProgram(
          io_, {"gui", "--seconds", "1", "--screenshot", P("x.png"), "--log", P("x.png")},
          {"DISPLAY="}),
      {"--screenshot and --log name the same file"});
  EXPECT_FALSE(fs::exists(P("x.png")));
}

// an Xvfb of our own on a display it picks (-displayfd), stopped at the end
class Xvfb {
 public:
  static constexpr const char* kBinary = "/usr/bin/Xvfb";
  Xvfb() {
    int fds[2];
    if (pipe(fds) != 0) return;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 3);
    std::vector<std::string> args = {kBinary, "-displayfd",  "3",         "-screen",
                                     "0",     "1280x720x24", "-nolisten", "tcp"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int e = posix_spawn(&pid_, kBinary, &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    if (e != 0) {
      pid_ = -1;
      close(fds[0]);
      return;
    }
    // the display number, once Xvfb is ready (10 s at most)
    std::string number;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    fcntl(fds[0], F_SETFL, O_NONBLOCK);
    while (std::chrono::steady_clock::now() < deadline) {
      char c;
      const ssize_t n = read(fds[0], &c, 1);
      if (n == 1 && c == '\n') break;
      if (n == 1) number += c;
      if (n == 0) break;  // Xvfb closed it: it failed
      if (n < 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    close(fds[0]);
    if (!number.empty()) display_ = ":" + number;
  }
  ~Xvfb() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      int status = 0;
      waitpid(pid_, &status, 0);
    }
  }
  Xvfb(const Xvfb&) = delete;
  Xvfb& operator=(const Xvfb&) = delete;
  const std::string& Display() const { return display_; }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

// the window tests need a virtual X server; scripts/setup.sh installs it (CI has it), so they
// skip only on a machine set up otherwise, and say how to get it
#define SKIP_WITHOUT_XVFB()                                                                \
  do {                                                                                     \
    if (!fs::exists(Xvfb::kBinary))                                                        \
      GTEST_SKIP() << Xvfb::kBinary                                                        \
                   << " is not installed (apt-get install xvfb, or scripts/setup.sh): no " \
                      "window to open here";                                               \
  } while (0)

class GuiSmoke : public sticky::testing::ProgramTest {
 protected:
  GuiSmoke() : ProgramTest("sticky_gui_smoke_") {}
};

// how far a pixel is from an RGB colour (the largest channel difference)
int Diff(const uint8_t* p, int r, int g, int b) {
  return std::max({std::abs(p[0] - r), std::abs(p[1] - g), std::abs(p[2] - b)});
}

TEST_F(GuiSmoke, RunsFramesAndTheScreenshotHoldsTheRobotAndThePanels) {
  SKIP_WITHOUT_XVFB();
  Xvfb x;
  ASSERT_FALSE(x.Display().empty()) << "Xvfb did not start";
  const std::string shot = P("smoke.png");
  const RunResult r = sticky::testing::RunProgram(
      io_, {"gui", "--scenario", "circle", "--smoke-frames", "120", "--screenshot", shot},
      {"DISPLAY=" + x.Display()});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  // one JSON line with frames and fps
  ASSERT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << Describe(r);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("frames").get<int>(), 120);
  EXPECT_GT(j.at("fps").get<double>(), 0.0);
  EXPECT_GT(j.at("sim_seconds").get<double>(), 0.0) << "the scenario played";
  EXPECT_EQ(j.at("width").get<int>(), 1280);
  EXPECT_EQ(j.at("height").get<int>(), 720);

  const sticky::render::Image im = sticky::render::ReadPng(shot);
  ASSERT_EQ(im.width, 1280);
  ASSERT_EQ(im.height, 720);

  // the robot: the torso (it does not move) where the default camera projects it, in
  // neither the background's colour nor the panels'
  const auto model = sticky::testing::Humanoid();
  sticky::game::SessionConfig cfg;
  cfg.scenario = sticky::scenarios::LoadScenario(std::string(STICKY_SOURCE_DIR) +
                                                 "/assets/scenarios/circle.toml");
  sticky::game::Session session(model, cfg);
  sticky::scene::SceneBuilder builder(model);
  sticky::scene::SceneFrame frame;
  builder.Fill(session, {}, &frame);
  const int torso = model.LinkIndex("torso");
  int shape = -1;
  for (size_t i = 0; i < builder.Shapes().size() && shape < 0; ++i)
    if (builder.Shapes()[i].link == torso) shape = static_cast<int>(i);
  ASSERT_GE(shape, 0) << "the torso has a shape";
  const auto cam = sticky::scene::Camera::Preset(sticky::scene::ViewPreset::kThreeQuarter);
  Eigen::Vector3d px;
  ASSERT_TRUE(
      cam.Project(frame.solids[static_cast<size_t>(shape)].X_WS.translation(), 1280, 720, &px));
  const sticky::render::RenderStyle style;
  const int bg_r = static_cast<int>(std::lround(style.background[0] * 255)),
            bg_g = static_cast<int>(std::lround(style.background[1] * 255)),
            bg_b = static_cast<int>(std::lround(style.background[2] * 255));
  int robot = 0, n = 0;
  for (int dy = -4; dy <= 4; ++dy)
    for (int dx = -4; dx <= 4; ++dx, ++n) {
      const int x = static_cast<int>(px.x()) + dx, y = static_cast<int>(px.y()) + dy;
      ASSERT_TRUE(x >= 0 && y >= 0 && x < im.width && y < im.height) << px.transpose();
      const uint8_t* p = im.At(x, y);
      // lit light grey-blue: clearly not the background, bright, blue at least as strong
      // as red (the dark panels and the skin-coloured partner are neither)
      if (Diff(p, bg_r, bg_g, bg_b) > 12 && p[0] > 70 && p[2] + 10 >= p[0]) ++robot;
    }
  EXPECT_GT(robot, n * 3 / 4) << "the robot's torso at " << px.transpose();

  // the panels: the Simulation window at the top left, ImGui's dark window background
  int dark = 0, m = 0;
  for (int y = 60; y < 120; y += 2)
    for (int x = 20; x < 280; x += 4, ++m) {
      const uint8_t* p = im.At(x, y);
      if (p[0] < 60 && p[1] < 60 && p[2] < 60) ++dark;
    }
  EXPECT_GT(dark, m / 2) << "the Simulation panel's background at the top left";
}

TEST_F(GuiNoDisplay, TheDemoPlaysItsOwnScenarios) {
  ExpectOneLineError(
      sticky::testing::RunProgram(io_, {"gui", "--demo", "--scenario", "circle"}, {"DISPLAY="}),
      {"--demo", "--scenario"});
  ExpectOneLineError(sticky::testing::RunProgram(io_, {"gui", "--demo-stage", "2"}, {"DISPLAY="}),
                     {"--demo-stage", "--demo"});
  ExpectOneLineError(
      sticky::testing::RunProgram(io_, {"gui", "--demo", "--demo-stage", "9"}, {"DISPLAY="}),
      {"--demo-stage"});
  // no display: refused before any config folder is made
  const RunResult r = sticky::testing::RunProgram(
      io_, {"gui", "--demo"}, {"DISPLAY=", "HOME=" + P("home"), "XDG_CONFIG_HOME="});
  ExpectOneLineError(r, {"no display"});
  EXPECT_FALSE(fs::exists(P("home")));
}

// a smoke run under an Xvfb of its own; the JSON line it printed
nlohmann::json Smoke(const fs::path& io, const std::vector<std::string>& args,
                     std::vector<std::string> env = {}) {
  Xvfb x;
  if (x.Display().empty()) {
    ADD_FAILURE() << "Xvfb did not start";
    return {};
  }
  env.push_back("DISPLAY=" + x.Display());
  std::vector<std::string> all = {"gui"};
  all.insert(all.end(), args.begin(), args.end());
  const RunResult r = sticky::testing::RunProgram(io, all, env);
  if (r.rc != 0 || std::count(r.out.begin(), r.out.end(), '\n') != 1) {
    ADD_FAILURE() << Describe(r);
    return {};
  }
  nlohmann::json j = nlohmann::json::parse(r.out);
  j["stderr"] = r.err;
  return j;
}

TEST_F(GuiSmoke, TheDemoStartsAtItsFirstStageOrTheOneAskedFor) {
  SKIP_WITHOUT_XVFB();
  const nlohmann::json first = Smoke(io_, {"--demo", "--smoke-frames", "20"});
  ASSERT_FALSE(first.is_null());
  EXPECT_EQ(first.at("scenario"), "circle");
  EXPECT_EQ(first.at("demo_stage"), 1);
  EXPECT_NE(first.at("caption").get<std::string>().find("10 cm circle"), std::string::npos)
      << first.at("caption");
  // the shove's stage starts 12 s into its scenario: played up to there first
  const nlohmann::json shove = Smoke(io_, {"--demo", "--demo-stage", "4", "--smoke-frames", "60"});
  ASSERT_FALSE(shove.is_null());
  EXPECT_EQ(shove.at("scenario"), "shove");
  EXPECT_EQ(shove.at("demo_stage"), 4);
  EXPECT_GE(shove.at("sim_seconds").get<double>(), 12.0) << "skipped ahead to the stage";
  EXPECT_NE(shove.at("caption").get<std::string>().find("shove"), std::string::npos)
      << shove.at("caption");
}

TEST_F(GuiSmoke, TheLayoutAndSettingsAreKeptInTheConfigFolder) {
  SKIP_WITHOUT_XVFB();
  const fs::path dir = P("cfg");
  const nlohmann::json a = Smoke(io_, {"--smoke-frames", "5", "--config-dir", dir.string()});
  ASSERT_FALSE(a.is_null());
  EXPECT_EQ(a.at("settings"), (dir / "imgui.ini").string());
  const std::string ini = sticky::testing::ReadFile(dir / "imgui.ini");
  EXPECT_NE(ini.find("[Window][Simulation]"), std::string::npos) << ini;
  EXPECT_NE(ini.find("[StickyHands][Settings]"), std::string::npos) << ini;
  EXPECT_NE(ini.find("camera=three-quarter"), std::string::npos) << ini;

  // settings of its own, amid lines it cannot read: taken, the rest ignored, and kept
  sticky::testing::WriteFile(dir / "imgui.ini",
                             "[StickyHands][Settings]\ncamera=top\nspeed=2\nspeed=zzz\nhelp=1\n"
                             "nonsense\n[Window][Simulation\nPos=1,2\n[Broken]\n");
  const nlohmann::json b = Smoke(io_, {"--smoke-frames", "5", "--config-dir", dir.string()});
  ASSERT_FALSE(b.is_null());
  EXPECT_EQ(b.at("camera"), "top");
  EXPECT_EQ(b.at("speed").get<double>(), 2.0);
  const std::string again = sticky::testing::ReadFile(dir / "imgui.ini");
  EXPECT_NE(again.find("camera=top"), std::string::npos) << again;
  EXPECT_NE(again.find("help=1"), std::string::npos) << again;
  EXPECT_EQ(again.find("nonsense"), std::string::npos) << again;

  // --no-settings: neither read nor written
  const nlohmann::json c =
      Smoke(io_, {"--smoke-frames", "5", "--no-settings"}, {"XDG_CONFIG_HOME=" + P("xdg")});
  ASSERT_FALSE(c.is_null());
  EXPECT_EQ(c.at("camera"), "three-quarter");
  EXPECT_EQ(c.at("settings"), "");
  EXPECT_FALSE(fs::exists(P("xdg")));
}

// a layout kept full screen (1600 x 900), opened in the 1280 x 720 window: the panel that
// was at the right edge is at the right edge again, the one at the left stays
TEST_F(GuiSmoke, ALayoutKeptAtAnotherSizeOpensInItsShape) {
  SKIP_WITHOUT_XVFB();
  const fs::path dir = P("cfg_size");
  fs::create_directories(dir);
  sticky::testing::WriteFile(dir / "imgui.ini",
                             "[Window][Learner]\nPos=1280,10\nSize=310,330\nCollapsed=0\n\n"
                             "[Window][Simulation]\nPos=10,10\nSize=253,230\nCollapsed=0\n\n"
                             "[StickyHands][Settings]\ndisplay=1600x900\n");
  const nlohmann::json a = Smoke(io_, {"--smoke-frames", "5", "--config-dir", dir.string()});
  ASSERT_FALSE(a.is_null());
  const std::string ini = sticky::testing::ReadFile(dir / "imgui.ini");
  EXPECT_NE(ini.find("[Window][Learner]\nPos=960,10\n"), std::string::npos) << ini;
  EXPECT_NE(ini.find("[Window][Simulation]\nPos=10,10\n"), std::string::npos) << ini;
  EXPECT_NE(ini.find("display=1280x720"), std::string::npos) << ini;
}

TEST_F(GuiSmoke, ASmokeRunLeavesTheUsersFolderAloneAndABadFolderIsSaidOnce) {
  SKIP_WITHOUT_XVFB();
  const nlohmann::json a =
      Smoke(io_, {"--smoke-frames", "5"}, {"HOME=" + P("home"), "XDG_CONFIG_HOME=" + P("xdg")});
  ASSERT_FALSE(a.is_null());
  EXPECT_EQ(a.at("settings"), "");
  EXPECT_FALSE(fs::exists(P("home")));
  EXPECT_FALSE(fs::exists(P("xdg")));

  // a folder that cannot be made: one line, and the window runs all the same
  sticky::testing::WriteFile(P("file"), "x");
  const nlohmann::json b =
      Smoke(io_, {"--smoke-frames", "5", "--config-dir", (fs::path(P("file")) / "cfg").string()});
  ASSERT_FALSE(b.is_null());
  const std::string err = b.at("stderr");
  // said once (whatever else the GL driver may say)
  const size_t said = err.find("not kept");
  EXPECT_NE(said, std::string::npos) << err;
  EXPECT_EQ(err.find("not kept", said + 1), std::string::npos) << err;
  EXPECT_NE(err.find("file"), std::string::npos) << "names the folder: " << err;
  EXPECT_EQ(b.at("settings"), "");
}

// a timed run is a test's or a recorded demo's: S simulated seconds, play's summary and the
// window's frames in one line, and untouched its --log is play's log.csv byte for byte
TEST_F(GuiSmoke, ATimedRunPrintsPlaysSummaryAndLogsWhatPlayLogs) {
  SKIP_WITHOUT_XVFB();
  const std::string log = P("gui.csv");
  const nlohmann::json j =
      Smoke(io_, {"--scenario", "circle", "--seconds", "2.5", "--log", log, "--no-settings"});
  ASSERT_FALSE(j.is_null());
  EXPECT_DOUBLE_EQ(j.at("seconds").get<double>(), 2.5);
  EXPECT_EQ(j.at("steps").get<int>(), 1250);
  for (const char* key : {"contact_fraction", "force_mean_n", "freezes", "partner_lost",
                          "prototypes", "finite", "frames", "fps", "log"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_GT(j.at("frames").get<int>(), 10);
  EXPECT_GT(j.at("contact_fraction").get<double>(), 0.9);
  EXPECT_EQ(j.at("log").get<std::string>(), log);
  const RunResult play = sticky::testing::RunProgram(
      io_, {"play", "--scenario", "circle", "--seconds", "2.5", "--out", P("play"), "--quiet"});
  ASSERT_EQ(play.rc, 0) << Describe(play);
  EXPECT_EQ(sticky::testing::ReadFile(log), sticky::testing::ReadFile(P("play/log.csv")));
}

TEST_F(GuiNoDisplay, TimedRunsAndLogsRefuseBadInputInOneLine) {
  ExpectOneLineError(sticky::testing::RunProgram(io_, {"gui", "--seconds", "nan"}, {"DISPLAY="}),
                     {"--seconds"});
  ExpectOneLineError(sticky::testing::RunProgram(io_, {"gui", "--seconds", "-1"}, {"DISPLAY="}),
                     {"--seconds"});
  // two ways to end a run: one at a time
  ExpectOneLineError(sticky::testing::RunProgram(
                         io_, {"gui", "--seconds", "2", "--smoke-frames", "5"}, {"DISPLAY="}),
                     {"--seconds", "--smoke-frames"});
  ExpectOneLineError(
      sticky::testing::RunProgram(io_, {"gui", "--log", P("absent/log.csv")}, {"DISPLAY="}),
      {"absent"});
  ExpectOneLineError(sticky::testing::RunProgram(io_, {"gui", "--log", P("")}, {"DISPLAY="}),
                     {"folder"});
}

// A newcomer's first minutes, through the X server as a person's mouse and keys would come:
// the view's key, G to take the partner's hand without aiming, a drag of screen circles one
// way or the other, the release; the log (--log) and the summary (--seconds) of the real
// window then say whether it held. Issue 13 had it lose the contact in 91% of the
// rows and freeze on release in the three-quarter view.
class GuiDriven : public sticky::testing::ProgramTest {
 protected:
  GuiDriven() : ProgramTest("sticky_gui_driven_") {}

  // a program started with ours as its environment but the display; its stdout into `out`
  static pid_t Start(const std::vector<std::string>& args, const std::string& display,
                     const std::string& out = "/dev/null", const std::string& err = "/dev/null") {
    std::vector<std::string> env = sticky::testing::Environment({"DISPLAY=" + display});
    std::vector<char*> argv, envp;
    std::vector<std::string> a = args;
    for (auto& x : a) argv.push_back(x.data());
    argv.push_back(nullptr);
    for (auto& x : env) envp.push_back(x.data());
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int e = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    return e == 0 ? pid : -1;
  }
  static int Wait(pid_t pid) {
    int status = 0;
    if (pid <= 0 || waitpid(pid, &status, 0) != pid) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  static int Run(const std::vector<std::string>& args, const std::string& display) {
    return Wait(Start(args, display));
  }
  static void Xdo(const std::string& display, std::vector<std::string> args) {
    args.insert(args.begin(), "xdotool");
    EXPECT_EQ(Run(args, display), 0) << args[1];
  }
  static void Key(const std::string& display, const std::string& key) {
    Xdo(display, {"keydown", key});
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    Xdo(display, {"keyup", key});
  }
};

// the view's key and the way round the screen circle goes (+1: clockwise on the screen, y down)
struct DriveCase {
  const char* name;
  const char* view_key;
  int way;
};

void PrintTo(const DriveCase& c, std::ostream* os) {
  *os << c.name;
}

class GuiDrivenView : public GuiDriven, public ::testing::WithParamInterface<DriveCase> {};

TEST_P(GuiDrivenView, GTakesTheHandADragLeadsAndAfterTheReleaseTheRobotCarriesTheLoopOn) {
  SKIP_WITHOUT_XVFB();
  if (!fs::exists("/usr/bin/xdotool"))
    GTEST_SKIP() << "/usr/bin/xdotool is not installed (apt-get install xdotool, or "
                    "scripts/setup.sh): nothing to drive the window with";
  constexpr double kLap = 6.0, kLaps = 2.0, kAfter = 10.0, kRadiusPx = 40;
  const char* view = GetParam().view_key;
  {
    Xvfb x;
    ASSERT_FALSE(x.Display().empty()) << "Xvfb did not start";
    const std::string d = x.Display(), log = P(std::string("drive") + view + ".csv"),
                      out = P(std::string("drive") + view + ".json");
    const double seconds = 2.0 + kLaps * kLap + kAfter;
    // the window, in the background; its JSON line into a file
    const pid_t gui = Start({sticky::testing::Program().string(), "gui", "--scenario", "circle",
                             "--no-settings", "--seconds", std::to_string(seconds), "--log", log},
                            d, out, out + ".err");
    ASSERT_GT(gui, 0);
    Xdo(d, {"search", "--sync", "--name", "sticky-hands"});
    // over the scene, away from the hand (the keys act there), the view, G
    const double cx = 640, cy = 300;
    Xdo(d, {"mousemove", std::to_string(int(cx)), std::to_string(int(cy))});
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    Key(d, view);
    std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    Key(d, "g");
    Xdo(d, {"mousedown", "1"});
    const auto t0 = std::chrono::steady_clock::now();
    const double drag = kLaps * kLap;
    for (;;) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (t > drag) break;
      const double a = GetParam().way * 2 * M_PI * t / kLap;
      Xdo(d, {"mousemove", std::to_string(int(cx + kRadiusPx * (std::cos(a) - 1))),
              std::to_string(int(cy + kRadiusPx * std::sin(a)))});
      std::this_thread::sleep_for(std::chrono::milliseconds(15));
    }
    Xdo(d, {"mouseup", "1"});
    ASSERT_EQ(Wait(gui), 0) << sticky::testing::ReadFile(out + ".err");
    const nlohmann::json j = nlohmann::json::parse(sticky::testing::ReadFile(out));
    EXPECT_EQ(j.at("freezes").get<int>(), 0) << j.dump();

    // the log: the user's lead (partner_mode lead, from G to the release), then following
    const sticky::testing::Log rows = sticky::testing::ParseLog(sticky::testing::ReadFile(log));
    ASSERT_FALSE(rows.rows.empty()) << "an empty log";
    double led_from = -1, released = -1;
    for (size_t i = 0; i < rows.rows.size(); ++i) {
      const double t = rows.At(i, "t");
      if (rows.Word(i, "partner_mode") == "lead" && t > 1.0) {
        if (led_from < 0) led_from = t;
        released = t;
      }
    }
    // the circle's script leads throughout: the drag led (G took the hand, pressed 110 px away
    // from it), and the release left the user's partner following (below)
    ASSERT_GT(released - led_from, 3.0) << "the drag led the hand";
    int during = 0, during_contact = 0, after = 0, after_contact = 0, after_playing = 0,
        following = 0;
    double path = 0;
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo, last(0, 0, 0);
    bool first = true;
    for (size_t i = 0; i < rows.rows.size(); ++i) {
      const double t = rows.At(i, "t");
      const bool contact = rows.At(i, "contact") > 0.5;
      if (t > led_from + 0.5 && t <= released) {
        ++during;
        during_contact += contact;
      }
      if (t > released + 3.0) {
        const Eigen::Vector3d h(rows.At(i, "hand_x"), rows.At(i, "hand_y"), rows.At(i, "hand_z"));
        ++after;
        after_contact += contact;
        after_playing += rows.Word(i, "mode") == "playing";
        following += rows.Word(i, "partner_mode") == "follow";
        if (!first) path += (h - last).norm();
        first = false;
        last = h;
        lo = lo.cwiseMin(h);
        hi = hi.cwiseMax(h);
      }
    }
    const double after_s = after / 10.0;
    std::printf(
        "view %s: dragged %.1f s, contact %.3f; after the release %.1f s: contact %.3f, "
        "playing %.3f, %.1f cm/s, extent %.1f cm\n",
        view, (released - led_from), double(during_contact) / during, after_s,
        double(after_contact) / after, double(after_playing) / after, 100 * path / after_s,
        100 * (hi - lo).maxCoeff());
    ASSERT_GT(during, 0);
    ASSERT_GT(after, 30) << "time left after the release";
    EXPECT_EQ(following, after) << "the user's partner follows: G took the hand from the script";
    EXPECT_GE(double(during_contact) / during, 0.98) << "the contact held while dragging";
    EXPECT_GE(double(after_contact) / after, 0.98) << "in contact after the release";
    EXPECT_GE(double(after_playing) / after, 0.98)
        << "not lost, not frozen; the window said: " << sticky::testing::ReadFile(out + ".err");
    // a loop carried on: moving at a hand's pace, not run away
    EXPECT_GT(path / after_s, 0.03) << "the robot carried a loop on";
    EXPECT_LT((hi - lo).maxCoeff(), 0.30) << "and stayed on it";
  }
}

// xdotool's `key` sends the press and the release together, a tap shorter than a frame: each
// of two such taps of - halves the speed (ImGui 1.86 alone saw neither)
TEST_F(GuiDriven, AKeyTappedFasterThanAFrameStillActs) {
  SKIP_WITHOUT_XVFB();
  if (!fs::exists("/usr/bin/xdotool"))
    GTEST_SKIP() << "/usr/bin/xdotool is not installed (apt-get install xdotool, or "
                    "scripts/setup.sh): nothing to drive the window with";
  Xvfb x;
  ASSERT_FALSE(x.Display().empty()) << "Xvfb did not start";
  const std::string d = x.Display(), out = P("tap.json");
  const pid_t gui = Start({sticky::testing::Program().string(), "gui", "--scenario", "circle",
                           "--no-settings", "--seconds", "4"},
                          d, out, out + ".err");
  ASSERT_GT(gui, 0);
  Xdo(d, {"search", "--sync", "--name", "sticky-hands"});
  Xdo(d, {"mousemove", "640", "300"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  Xdo(d, {"key", "--delay", "0", "minus"});
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  Xdo(d, {"key", "--delay", "0", "minus"});
  ASSERT_EQ(Wait(gui), 0) << sticky::testing::ReadFile(out + ".err");
  const nlohmann::json j = nlohmann::json::parse(sticky::testing::ReadFile(out));
  EXPECT_DOUBLE_EQ(j.at("speed").get<double>(), 0.25) << j.dump();
}

INSTANTIATE_TEST_SUITE_P(
    Views, GuiDrivenView,
    ::testing::Values(DriveCase{"three_quarter_cw", "4", 1},
                      DriveCase{"three_quarter_ccw", "4", -1}, DriveCase{"front_cw", "1", 1},
                      DriveCase{"front_ccw", "1", -1}, DriveCase{"side_cw", "2", 1},
                      DriveCase{"side_ccw", "2", -1}),
    [](const ::testing::TestParamInfo<DriveCase>& i) { return std::string(i.param.name); });

}  // namespace
