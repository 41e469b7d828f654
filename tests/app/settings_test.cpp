// The window's kept settings with no window: the ini handler writes the app's settings and
// reads them back through ImGui's own ini text (with no backend), ignores what it cannot
// read, the per-user folder comes from XDG_CONFIG_HOME or HOME, and the file is replaced
// whole or not at all.
#include "sticky/gui/settings.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "sticky/io/outputs.h"

namespace {

namespace fs = std::filesystem;
using sticky::gui::AppSettings;
using sticky::gui::ConfigDirFor;
using sticky::gui::IniFile;
using sticky::scene::ViewPreset;

// an ImGui context with no backend, the handler registered for *s
struct Context {
  explicit Context(AppSettings* s) {
    ctx = ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    sticky::gui::RegisterSettingsHandler(s);
  }
  ~Context() { ImGui::DestroyContext(ctx); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ImGuiContext* ctx;
};

AppSettings NotTheDefaults() {
  AppSettings s;
  s.view.prototypes = false;
  s.view.grid = false;
  s.view.gaze = false;
  s.view.predicted_steps = 35;
  s.view.force_scale = 0.0125;
  s.camera = ViewPreset::kSide;
  s.speed = 0.1 * 3;  // not exactly representable in decimal: the text must round-trip
  s.show_help = true;
  s.display_w = 1600;
  s.display_h = 900;
  return s;
}

// the ini text ImGui writes with the handler writing s
std::string Written(const AppSettings& s) {
  AppSettings copy = s;
  Context c(&copy);
  return ImGui::SaveIniSettingsToMemory();
}

// what a fresh context's handler reads from an ini text
AppSettings ReadBack(const std::string& ini) {
  AppSettings s;
  Context c(&s);
  ImGui::LoadIniSettingsFromMemory(ini.data(), ini.size());
  return s;
}

TEST(Settings, TheHandlerWritesThemAndReadsThemBack) {
  const AppSettings s = NotTheDefaults();
  ASSERT_NE(s, AppSettings());
  const std::string ini = Written(s);
  EXPECT_NE(ini.find("[StickyHands][Settings]"), std::string::npos) << ini;
  EXPECT_NE(ini.find("camera=side"), std::string::npos) << ini;
  EXPECT_EQ(ReadBack(ini), s) << ini;
  // and with ImGui's own windows in the same file
  const std::string with_window = "[Window][Simulation]\nPos=100,200\nSize=300,100\n\n" + ini;
  EXPECT_EQ(ReadBack(with_window), s);
}

TEST(Settings, EverySwitchAndPresetRoundTrips) {
  for (ViewPreset v :
       {ViewPreset::kFront, ViewPreset::kSide, ViewPreset::kTop, ViewPreset::kThreeQuarter}) {
    AppSettings s;
    s.camera = v;
    s.view.robot = false;
    s.view.partner = false;
    s.view.knots = false;
    s.view.force = false;
    s.view.workspace = false;
    s.speed = 8.0;
    EXPECT_EQ(ReadBack(Written(s)), s) << sticky::scene::ViewName(v);
  }
}

TEST(Settings, AMalformedIniIsIgnoredLineByLine) {
  const std::string ini =
      "garbage with no section\n"
      "[StickyHands][Settings]\n"
      "view.grid=0\n"         // good
      "view.robot=maybe\n"    // not a boolean
      "camera=upside-down\n"  // no such preset
      "speed=100\n"           // out of range
      "speed=nan\n"
      "speed=\n"
      "view.predicted_steps=12x\n"
      "display=1600\n"  // no height
      "display=0x900\n"
      "display=1600x-1\n"
      "no equals sign here\n"
      "=1\n"
      "unknown.key=1\n"
      "help=1\n"  // good
      "[StickyHands][SomeOtherEntry]\n"
      "view.partner=0\n"  // not our entry: skipped
      "[Window][Broken\n"
      "Pos=abc\n";
  AppSettings expected;
  expected.view.grid = false;
  expected.show_help = true;
  EXPECT_EQ(ReadBack(ini), expected);
  // nothing readable at all: the defaults
  EXPECT_EQ(ReadBack(std::string("\0\x01\xff[[[]]]\n=\n", 12)), AppSettings());
  EXPECT_EQ(ReadBack(""), AppSettings());
}

TEST(Settings, ALineIsTakenOnlyWhenItIsRight) {
  AppSettings s;
  EXPECT_TRUE(sticky::gui::ReadSettingsLine(s, "speed = 2"));
  EXPECT_EQ(s.speed, 2.0);
  EXPECT_FALSE(sticky::gui::ReadSettingsLine(s, "speed=0.1")) << "below 0.25x";
  EXPECT_FALSE(sticky::gui::ReadSettingsLine(s, "speed=inf"));
  EXPECT_EQ(s.speed, 2.0) << "unchanged by the refused lines";
  EXPECT_TRUE(sticky::gui::ReadSettingsLine(s, "camera=top\r"));
  EXPECT_EQ(s.camera, ViewPreset::kTop);
  EXPECT_FALSE(sticky::gui::ReadSettingsLine(s, "view.force_scale=-1"));
}

TEST(ConfigDir, FromXdgConfigHomeElseHome) {
  EXPECT_EQ(ConfigDirFor("/x/cfg", "/home/u"), "/x/cfg/sticky-hands");
  EXPECT_EQ(ConfigDirFor(nullptr, "/home/u"), "/home/u/.config/sticky-hands");
  EXPECT_EQ(ConfigDirFor("", "/home/u"), "/home/u/.config/sticky-hands") << "empty is unset";
  EXPECT_EQ(ConfigDirFor("relative/cfg", "/home/u"), "/home/u/.config/sticky-hands")
      << "the XDG spec ignores a relative path";
  EXPECT_EQ(ConfigDirFor(nullptr, nullptr), "");
  EXPECT_EQ(ConfigDirFor(nullptr, ""), "");
}

// what a call of the ini file refused, "" when it went through
template <class F>
std::string Why(F call) {
  try {
    call();
  } catch (const sticky::io::OutputError& e) {
    return e.what();
  }
  return "";
}

class IniFileTest : public ::testing::Test {
 protected:
  IniFileTest() {
    dir_ = fs::temp_directory_path() / ("sticky_settings_" + std::to_string(getpid()));
    fs::remove_all(dir_);
  }
  ~IniFileTest() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(IniFileTest, TheFolderIsMadeAndTheFileReplacedWhole) {
  const IniFile ini((dir_ / "a" / "b" / "imgui.ini").string());
  EXPECT_FALSE(ini.Read()) << "none yet";
  ASSERT_EQ(Why([&] { ini.PrepareFolder(); }), "");
  EXPECT_TRUE(fs::is_directory(dir_ / "a" / "b"));
  ASSERT_EQ(Why([&] { ini.Write("first\n"); }), "");
  EXPECT_EQ(ini.Read().value_or("?"), "first\n");
  ASSERT_EQ(Why([&] { ini.Write("second, longer\n"); }), "");
  EXPECT_EQ(ini.Read().value_or("?"), "second, longer\n");
  ASSERT_EQ(Why([&] { ini.Write("3\n"); }), "");
  EXPECT_EQ(ini.Read().value_or("?"), "3\n") << "no tail of the longer text left";
  // no temporary left beside it
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "a" / "b")) {
    ++files;
    EXPECT_EQ(e.path().filename(), "imgui.ini");
  }
  EXPECT_EQ(files, 1);
}

TEST_F(IniFileTest, AFolderThatCannotBeMadeIsSaidAndTheOldFileStays) {
  fs::create_directories(dir_);
  // a file where the folder should be
  std::ofstream(dir_ / "blocker") << "x";
  const IniFile blocked((dir_ / "blocker" / "imgui.ini").string());
  std::string why = Why([&] { blocked.PrepareFolder(); });
  EXPECT_NE(why.find("blocker"), std::string::npos) << why;
  EXPECT_FALSE(Why([&] { blocked.Write("x"); }).empty());

  // a write that cannot be renamed into place (the name is a folder) keeps what is there
  fs::create_directories(dir_ / "imgui.ini" / "inside");
  const IniFile onto_folder((dir_ / "imgui.ini").string());
  why = Why([&] { onto_folder.Write("new"); });
  EXPECT_NE(why.find("rename"), std::string::npos) << why;
  EXPECT_TRUE(fs::is_directory(dir_ / "imgui.ini" / "inside"));
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos)
        << "the temporary was removed: " << e.path();
}

}  // namespace
