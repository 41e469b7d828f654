// The window's settings kept between runs: ImGui's layout and the app's own switches (View,
// camera preset, speed, help), both in one imgui.ini in a per-user folder. No GL, no window:
// an ImGui context with no backend is enough, so all of it is tested without a display.
//
// ImGui 1.86 writes its ini with a plain fopen("w"): a crash mid-write leaves a truncated
// file. So the app sets io.IniFilename = nullptr, reads the file itself before the first
// frame, and writes it (when ImGui says io.WantSaveIniSettings, and at exit) through IniFile:
// a temporary file in the same folder, flushed, then renamed over the old one.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "sticky/scene/camera.h"
#include "sticky/scene/scene.h"

namespace sticky::gui {

/// What the app keeps in the ini besides ImGui's windows.
struct AppSettings {
  scene::SceneOptions view;  ///< the View panel's switches
  scene::ViewPreset camera = scene::ViewPreset::kThreeQuarter;
  double speed = 1.0;  ///< the simulation's speed factor
  bool show_help = false;
  /// The display's size (px) the panels' layout was kept at, 0 x 0 when not known: a layout
  /// kept at one size opens in its shape at another (FollowDisplayEdges).
  int display_w = 0, display_h = 0;
  bool operator==(const AppSettings& o) const;
  bool operator!=(const AppSettings& o) const { return !(*this == o); }
};

/// The settings as `key=value` lines (what the ini's [StickyHands][Settings] entry holds).
std::string SettingsLines(const AppSettings& s);
/// One `key=value` line into s; false (s unchanged) for an unknown key, a malformed line or
/// a value out of range.
bool ReadSettingsLine(AppSettings& s, std::string_view line);

/// Registers the ini handler "StickyHands" with the current ImGui context: reading an ini
/// fills *s (malformed lines ignored), writing one writes *s. s must outlive the context.
/// Call after CreateContext and before loading the ini.
void RegisterSettingsHandler(AppSettings* s);

/// The per-user config folder: $XDG_CONFIG_HOME/sticky-hands when that is set to an absolute
/// path, else $HOME/.config/sticky-hands, else "" (nowhere). Null or empty means unset.
std::string ConfigDirFor(const char* xdg_config_home, const char* home);

/// An ini file written atomically.
class IniFile {
 public:
  explicit IniFile(std::string path) : path_(std::move(path)) {}
  /// Creates the folder of the file when missing; io::OutputError when it cannot be had.
  void PrepareFolder() const;
  /// The file's text; none when it does not exist or cannot be read.
  std::optional<std::string> Read() const;
  /// Replaces the file with `text` (a temporary file beside it, renamed); on failure the old
  /// file stays as it was, and io::OutputError says why.
  void Write(std::string_view text) const;
  const std::string& Path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace sticky::gui
