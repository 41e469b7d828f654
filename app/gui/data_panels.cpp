#include "sticky/gui/data_panels.h"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <utility>
#include <vector>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "sticky/control/controller.h"
#include "sticky/learning/learner.h"

namespace sticky::gui {
namespace {

Outcome Ok(std::string message) {
  return {true, std::move(message)};
}
Outcome Failed(std::string message) {
  return {false, std::move(message)};
}

std::string Prototypes(size_t n) {
  return std::to_string(n) + (n == 1 ? " prototype" : " prototypes");
}

// the status line: green for a success, orange for a failure
void StatusLine(const Outcome& status) {
  if (status.message.empty()) return;
  const ImVec4 colour = status.ok ? ImVec4(0.4f, 0.85f, 0.4f, 1) : ImVec4(0.95f, 0.55f, 0.2f, 1);
  ImGui::PushTextWrapPos(ImGui::GetFontSize() * 22);
  ImGui::TextColored(colour, "%s", status.message.c_str());
  ImGui::PopTextWrapPos();
}

// one plot over the history: the current value in its label, a y range from 0 (or the
// smallest value) to a little above the largest, never narrower than `min_span`; the value
// axis's ends written at its left, a time axis under it (ticks back from now over the
// `seconds` the history spans)
void Plot(const char* name, const std::vector<float>& v, const char* format, float min_span,
          bool from_zero, float width, double seconds) {
  char label[96];
  if (v.empty()) {
    std::snprintf(label, sizeof label, "%s: -", name);
  } else {
    char value[48];
    std::snprintf(value, sizeof value, format, static_cast<double>(v.back()));
    std::snprintf(label, sizeof label, "%s: %s", name, value);
  }
  ImGui::TextUnformatted(label);
  float lo = 0, hi = min_span;
  if (!v.empty()) {
    const auto [mn, mx] = std::minmax_element(v.begin(), v.end());
    lo = from_zero ? 0.0f : *mn;
    hi = std::max(*mx + 0.1f * (*mx - lo), lo + min_span);
  }
  ImGui::PushID(name);
  ImGui::PlotLines("##plot", v.empty() ? nullptr : v.data(), static_cast<int>(v.size()), 0, nullptr,
                   lo, hi, ImVec2(width, 42));
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImU32 ink = IM_COL32(190, 190, 190, 200);
  char text[48];
  std::snprintf(text, sizeof text, format, static_cast<double>(hi));
  dl->AddText(ImVec2(a.x + 2, a.y), ink, text);
  std::snprintf(text, sizeof text, format, static_cast<double>(lo));
  dl->AddText(ImVec2(a.x + 2, b.y - ImGui::GetFontSize()), ink, text);
  // the time axis: evenly spaced ticks and their labels back from the newest sample
  const float axis_y = b.y + 1;
  dl->AddLine(ImVec2(a.x, axis_y), ImVec2(b.x, axis_y), ink);
  for (int k = 0; seconds > 0 && k * 10.0 <= seconds + 1e-9; ++k) {
    const float x = b.x - static_cast<float>(k * 10.0 / seconds) * (b.x - a.x);
    dl->AddLine(ImVec2(x, axis_y), ImVec2(x, axis_y + 4), ink);
    if (k == 0)
      std::snprintf(text, sizeof text, "now");
    else
      std::snprintf(text, sizeof text, "-%d s", 10 * k);
    const float w = ImGui::CalcTextSize(text).x;
    dl->AddText(ImVec2(std::clamp(x - 0.5f * w, a.x, b.x - w), axis_y + 4), ink, text);
  }
  ImGui::Dummy(ImVec2(width, ImGui::GetFontSize() + 5));
  ImGui::PopID();
}

}  // namespace

Outcome SaveMemory(const game::Session& session, const std::string& path) {
  if (path.empty()) return Failed("save: no file name");
  const learning::Learner& learner = session.Controller().Learner();
  try {
    learner.Save(path);
  } catch (const std::exception& e) {
    return Failed(std::string("save failed: ") + e.what());
  }
  return Ok("saved " + Prototypes(learner.Memory().Size()) + " to " + path);
}

Outcome LoadMemory(game::Session& session, const std::string& path) {
  if (path.empty()) return Failed("load: no file name");
  control::Controller& c = session.Controller();
  try {
    learning::Learner loaded(c.Learner().Params());
    loaded.Load(path);  // the whole state, parameters included; ReplaceLearner puts ours back
    c.ReplaceLearner(std::move(loaded));
  } catch (const std::exception& e) {
    return Failed(std::string("load failed (memory kept): ") + e.what());
  }
  return Ok("loaded " + Prototypes(c.Learner().Memory().Size()) + " from " + path);
}

Outcome CarryMemory(const game::Session& from, game::Session& to) {
  control::Controller& c = to.Controller();
  try {
    c.ReplaceLearner(learning::Learner::Deserialize(from.Controller().Learner().Serialize(),
                                                    "the running memory"));
  } catch (const std::exception& e) {
    return Failed(std::string("reset: the memory could not be kept: ") + e.what());
  }
  return Ok("reset, keeping " + Prototypes(c.Learner().Memory().Size()));
}

Outcome ClearMemory(game::Session& session) {
  control::Controller& c = session.Controller();
  const size_t before = c.Learner().Memory().Size();
  try {
    c.ReplaceLearner(learning::Learner(c.Learner().Params()));
  } catch (const std::exception& e) {
    return Failed(std::string("clear failed: ") + e.what());
  }
  return Ok("cleared " + Prototypes(before));
}

Outcome StartLog(CsvRecorder& log, const std::string& path) {
  try {
    log.Start(path);
  } catch (const std::exception& e) {
    return Failed(std::string("log: ") + e.what());
  }
  return Ok("logging to " + path + " (written when it stops)");
}

Outcome StopLog(CsvRecorder& log) {
  if (!log.Recording()) return Ok("");
  const std::string path = log.Path();
  const uint64_t rows = log.Rows();
  try {
    log.Stop();
  } catch (const std::exception& e) {
    return Failed(std::string("log failed: ") + e.what());
  }
  return Ok("wrote " + std::to_string(rows) + " rows to " + path);
}

Outcome ContinueLog(CsvRecorder& log) {
  if (!log.Recording()) return Ok("");
  const std::string was = log.Path();
  const Outcome stopped = StopLog(log);
  if (!stopped.ok) return stopped;
  const std::string next = NumberedPath(was);
  const Outcome started = StartLog(log, next);
  if (!started.ok) return Failed(stopped.message + "; " + started.message);
  return Ok("reset: " + stopped.message + "; the log goes on in " + next);
}

void PlotsPanel(const History& history) {
  ImGui::SetNextWindowPos(ImVec2(330, 515), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(620, 200), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Plots")) {
    ImGui::End();
    return;
  }
  KeepOnScreen();
  const float w = std::max(80.0f, 0.5f * ImGui::GetContentRegionAvail().x - 6);
  const auto force = history.Series([](const HistorySample& s) { return s.force_n; });
  // no prediction yet: plotted as 0
  const auto error = history.Series(
      [](const HistorySample& s) { return std::max(0.0, 1000.0 * s.prediction_error); });
  const auto protos = history.Series([](const HistorySample& s) { return s.prototypes; });
  const auto shifts = history.Series([](const HistorySample& s) { return s.knot_shifts; });
  // the time the plots span, first sample to newest
  const double span = history.Empty() ? 0.0 : history.Newest().t - history.At(0).t;

  if (ImGui::BeginTable("plots", 2)) {
    ImGui::TableNextColumn();
    Plot("contact force (N)", force, "%.2f", 2.0f, true, w, span);
    ImGui::TableNextColumn();
    Plot("prediction error (mm)", error, "%.1f", 5.0f, true, w, span);
    ImGui::TableNextColumn();
    Plot("prototypes", protos, "%.0f", 10.0f, false, w, span);
    ImGui::TableNextColumn();
    char name[64];
    std::snprintf(name, sizeof name, "knot translations per 0.1 s (%.0f in all)",
                  history.Empty() ? 0.0 : history.Newest().knot_shifts_total);
    Plot(name, shifts, "%.0f", 1.0f, true, w, span);
    ImGui::EndTable();
  }
  if (ImGui::IsWindowHovered())
    ImGui::SetTooltip(
        "the last %.0f s (one sample per log row)\nprediction error: how far the learner's "
        "one-step prediction was from the sample it then saw",
        history.Empty() ? 0.0 : history.Newest().t - history.At(0).t);
  ImGui::End();
}

void MemoryPanel(game::Session& session, MemoryPanelState& state) {
  // collapsed at first, in the left column under View (it grows when opened)
  ImGui::SetNextWindowPos(ImVec2(10, 620), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(140, 0), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Memory", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  KeepOnScreen();
  const learning::Learner& learner = session.Controller().Learner();
  ImGui::Text("%s, %.1f MB", Prototypes(learner.Memory().Size()).c_str(),
              static_cast<double>(learner.MemoryBytes()) / (1 << 20));
  ImGui::SetNextItemWidth(220);
  ImGui::InputText("file##memory", &state.path);
  if (ImGui::Button("Save")) state.status = SaveMemory(session, state.path);
  ImGui::SameLine();
  if (ImGui::Button("Load")) state.status = LoadMemory(session, state.path);
  ImGui::SameLine();
  if (ImGui::Button("Clear")) state.status = ClearMemory(session);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("forget every prototype (the game goes on)");
  StatusLine(state.status);
  ImGui::End();
}

void RecordPanel(CsvRecorder& log, const FrameRecordingInfo& frames, RecordPanelState& state,
                 PanelRequests& req) {
  ImGui::SetNextWindowPos(ImVec2(10, 650), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(140, 0), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowCollapsed(true, ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Record", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  KeepOnScreen();
  // the CSV log: the path is fixed while it runs
  bool logging = log.Recording();
  ImGui::BeginDisabled(logging);
  ImGui::SetNextItemWidth(220);
  ImGui::InputText("csv##record", &state.csv_path);
  ImGui::EndDisabled();
  if (ImGui::Checkbox("log CSV", &logging)) {
    std::error_code ec;
    if (!logging) {
      state.status = StopLog(log);
    } else if (std::filesystem::exists(state.csv_path, ec)) {
      // a file already there is not replaced without asking
      state.csv_alternative = NumberedPath(state.csv_path);
      ImGui::OpenPopup("Replace the log?");
    } else {
      state.status = StartLog(log, state.csv_path);
    }
  }
  if (ImGui::BeginPopupModal("Replace the log?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s is already there.", state.csv_path.c_str());
    if (ImGui::Button("Replace it")) {
      state.status = StartLog(log, state.csv_path);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button(("Write " + state.csv_alternative).c_str())) {
      state.csv_path = state.csv_alternative;
      state.status = StartLog(log, state.csv_path);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (log.Recording()) {
    ImGui::SameLine();
    ImGui::Text("%llu rows", static_cast<unsigned long long>(log.Rows()));
  }

  // a screenshot of the window, panels included
  ImGui::Separator();
  ImGui::SetNextItemWidth(220);
  ImGui::InputText("png##shot", &state.screenshot_path);
  if (ImGui::Button("Screenshot")) {
    if (state.screenshot_path.empty())
      state.status = Failed("screenshot: no file name");
    else
      req.screenshot = state.screenshot_path;
  }

  // frames by simulated time: the scene without the panels, at the window's size
  ImGui::Separator();
  ImGui::BeginDisabled(frames.active);
  int kind = state.video ? 1 : 0;
  ImGui::RadioButton("PNG sequence", &kind, 0);
  ImGui::SameLine();
  ImGui::RadioButton("mp4", &kind, 1);
  state.video = kind == 1;
  ImGui::SetNextItemWidth(220);
  if (state.video)
    ImGui::InputText("mp4##frames", &state.video_path);
  else
    ImGui::InputText("folder##frames", &state.frames_dir);
  ImGui::SetNextItemWidth(100);
  ImGui::InputInt("frames per sim s", &state.frames_hz);
  state.frames_hz = std::clamp(state.frames_hz, 1, 120);
  ImGui::EndDisabled();
  const bool no_ffmpeg = state.video && !state.ffmpeg_available;
  if (no_ffmpeg)
    ImGui::TextColored(ImVec4(0.95f, 0.55f, 0.2f, 1), "ffmpeg is not installed: no mp4");
  if (!frames.active) {
    if (ImGui::Button("Start frames")) {
      if (no_ffmpeg)
        state.status = Failed("mp4: ffmpeg is not installed (apt-get install ffmpeg)");
      else if ((state.video ? state.video_path : state.frames_dir).empty())
        state.status = Failed("frames: no file name");
      else
        req.frames_start = true;
    }
  } else {
    if (ImGui::Button("Stop frames")) req.frames_stop = true;
    ImGui::Text("%d frames to %s", frames.frames, frames.target.c_str());
  }
  StatusLine(state.status);
  ImGui::End();
}

}  // namespace sticky::gui
