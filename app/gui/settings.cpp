#include "sticky/gui/settings.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>

#include <imgui.h>
#include <imgui_internal.h>

#include "sticky/gui/sim_clock.h"
#include "sticky/io/outputs.h"

namespace sticky::gui {
namespace {

namespace fs = std::filesystem;

// the View switches by name, for writing and reading alike
struct Switch {
  const char* key;
  bool scene::SceneOptions::*field;
};
constexpr Switch kSwitches[] = {
    {"view.robot", &scene::SceneOptions::robot},
    {"view.partner", &scene::SceneOptions::partner},
    {"view.prototypes", &scene::SceneOptions::prototypes},
    {"view.knots", &scene::SceneOptions::knots},
    {"view.predicted", &scene::SceneOptions::predicted},
    {"view.gaze", &scene::SceneOptions::gaze},
    {"view.force", &scene::SceneOptions::force},
    {"view.workspace", &scene::SceneOptions::workspace},
    {"view.grid", &scene::SceneOptions::grid},
};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

std::optional<bool> ParseBool(std::string_view v) {
  if (v == "1" || v == "true") return true;
  if (v == "0" || v == "false") return false;
  return std::nullopt;
}

std::optional<double> ParseDouble(std::string_view v) {
  // strtod wants a terminated string; the value is short
  const std::string s(v);
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(s.c_str(), &end);
  if (errno != 0 || end != s.c_str() + s.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

// the largest display side taken from an ini (px)
constexpr int kMaxDisplayPx = 100000;

std::optional<int> ParseInt(std::string_view v) {
  int x = 0;
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || p != v.data() + v.size()) return std::nullopt;
  return x;
}

// the ini handler's callbacks: one entry, [StickyHands][Settings]
void* ReadOpen(ImGuiContext*, ImGuiSettingsHandler* h, const char* name) {
  // another entry name (a later version's): its lines are skipped
  return std::strcmp(name, "Settings") == 0 ? h->UserData : nullptr;
}

void ReadLine(ImGuiContext*, ImGuiSettingsHandler*, void* entry, const char* line) {
  ReadSettingsLine(*static_cast<AppSettings*>(entry), line);
}

void WriteAll(ImGuiContext*, ImGuiSettingsHandler* h, ImGuiTextBuffer* out) {
  const std::string lines = SettingsLines(*static_cast<const AppSettings*>(h->UserData));
  out->appendf("[%s][Settings]\n", h->TypeName);
  out->append(lines.c_str());
  out->append("\n");
}

}  // namespace

bool AppSettings::operator==(const AppSettings& o) const {
  for (const Switch& s : kSwitches)
    if (view.*s.field != o.view.*s.field) return false;
  return view.predicted_steps == o.view.predicted_steps && view.force_scale == o.view.force_scale &&
         camera == o.camera && speed == o.speed && show_help == o.show_help &&
         display_w == o.display_w && display_h == o.display_h;
}

std::string SettingsLines(const AppSettings& s) {
  std::ostringstream out;
  for (const Switch& sw : kSwitches) out << sw.key << "=" << (s.view.*sw.field ? 1 : 0) << "\n";
  out << "view.predicted_steps=" << s.view.predicted_steps << "\n";
  char buf[64];
  // enough significant digits that the value read back is the value written
  std::snprintf(buf, sizeof buf, "%.17g", s.view.force_scale);
  out << "view.force_scale=" << buf << "\n";
  out << "camera=" << scene::ViewName(s.camera) << "\n";
  std::snprintf(buf, sizeof buf, "%.17g", s.speed);
  out << "speed=" << buf << "\n";
  out << "help=" << (s.show_help ? 1 : 0) << "\n";
  if (s.display_w > 0 && s.display_h > 0)
    out << "display=" << s.display_w << "x" << s.display_h << "\n";
  return out.str();
}

bool ReadSettingsLine(AppSettings& s, std::string_view line) {
  const size_t eq = line.find('=');
  if (eq == std::string_view::npos) return false;
  const std::string_view key = Trim(line.substr(0, eq)), value = Trim(line.substr(eq + 1));
  for (const Switch& sw : kSwitches) {
    if (key != sw.key) continue;
    const auto b = ParseBool(value);
    if (!b) return false;
    s.view.*sw.field = *b;
    return true;
  }
  if (key == "view.predicted_steps") {
    const auto n = ParseInt(value);
    if (!n || *n < 0 || *n > 200) return false;
    s.view.predicted_steps = *n;
    return true;
  }
  if (key == "view.force_scale") {
    const auto x = ParseDouble(value);
    if (!x || *x <= 0 || *x > 1) return false;
    s.view.force_scale = *x;
    return true;
  }
  if (key == "camera") {
    const auto v = scene::ParseView(value);
    if (!v) return false;
    s.camera = *v;
    return true;
  }
  if (key == "speed") {
    const auto x = ParseDouble(value);
    if (!x || *x < SimClock::kMinSpeed || *x > SimClock::kMaxSpeed) return false;
    s.speed = *x;
    return true;
  }
  if (key == "display") {
    const size_t x = value.find('x');
    if (x == std::string_view::npos) return false;
    const auto w = ParseInt(value.substr(0, x)), h = ParseInt(value.substr(x + 1));
    if (!w || !h || *w < 1 || *h < 1 || *w > kMaxDisplayPx || *h > kMaxDisplayPx) return false;
    s.display_w = *w;
    s.display_h = *h;
    return true;
  }
  if (key == "help") {
    const auto b = ParseBool(value);
    if (!b) return false;
    s.show_help = *b;
    return true;
  }
  return false;
}

void RegisterSettingsHandler(AppSettings* s) {
  ImGuiContext& g = *ImGui::GetCurrentContext();
  ImGuiSettingsHandler h;
  h.TypeName = "StickyHands";
  h.TypeHash = ImHashStr("StickyHands");
  h.ReadOpenFn = ReadOpen;
  h.ReadLineFn = ReadLine;
  h.WriteAllFn = WriteAll;
  h.UserData = s;
  // ImGui 1.86 has no AddSettingsHandler: its own handlers are pushed like this
  g.SettingsHandlers.push_back(h);
}

std::string ConfigDirFor(const char* xdg_config_home, const char* home) {
  // the XDG spec: a relative XDG_CONFIG_HOME is invalid and ignored
  if (xdg_config_home && xdg_config_home[0] == '/')
    return (fs::path(xdg_config_home) / "sticky-hands").string();
  if (home && home[0] != '\0') return (fs::path(home) / ".config" / "sticky-hands").string();
  return "";
}

void IniFile::PrepareFolder() const {
  const fs::path dir = fs::path(path_).parent_path();
  std::error_code ec;
  if (!dir.empty()) fs::create_directories(dir, ec);
  if (!ec && (dir.empty() || fs::is_directory(dir, ec))) return;
  throw io::OutputError("cannot create " + dir.string() +
                        (ec ? ": " + ec.message() : ": not a folder"));
}

std::optional<std::string> IniFile::Read() const {
  std::ifstream in(path_, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return ss.str();
}

void IniFile::Write(std::string_view text) const {
  const std::string tmp = path_ + ".tmp" + std::to_string(getpid());
  auto fail = [&](const std::string& what) {
    throw io::OutputError(what + " " + tmp + ": " + std::strerror(errno));
  };
  const int fd = open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create");
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      close(fd);
      unlink(tmp.c_str());
      errno = e;
      fail("cannot write");
    }
    done += static_cast<size_t>(n);
  }
  // on disk before the rename: a crash then leaves the old file or the whole new one
  int e = 0;
  if (fsync(fd) != 0) e = errno;
  if (close(fd) != 0 && e == 0) e = errno;
  if (e != 0) {
    unlink(tmp.c_str());
    errno = e;
    fail("cannot flush");
  }
  if (std::rename(tmp.c_str(), path_.c_str()) != 0) {
    e = errno;
    unlink(tmp.c_str());
    errno = e;
    throw io::OutputError("cannot rename " + tmp + " to " + path_ + ": " + std::strerror(errno));
  }
}

}  // namespace sticky::gui
