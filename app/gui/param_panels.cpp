#include "sticky/gui/param_panels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "sticky/control/controller.h"
#include "sticky/learning/learner.h"

namespace sticky::gui {

std::string ShowValue(const std::string& kind, const std::string& text) {
  if (kind != "real") return text;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(v)) return text;
  char out[32];
  std::snprintf(out, sizeof out, "%.6g", v);
  return out;
}

std::string ParamLabel(const core::ParamInfo& info, const std::string& value) {
  std::string words = info.unit.empty() ? info.doc : info.doc + " (" + info.unit + ")";
  // an angle in degrees as well: M_a = pi/4 reads 45 deg
  if (info.unit == "rad") {
    char deg[32];
    std::snprintf(deg, sizeof deg, "[%.4g deg] ", std::strtod(value.c_str(), nullptr) * 180 / M_PI);
    words = deg + words;
  }
  return words;
}

std::string ParamTooltip(const core::ParamInfo& info) {
  const std::string unit = info.unit.empty() ? "" : " " + info.unit;
  return info.name + ": " + info.doc + "\n" + info.kind + ", " + info.range + unit +
         (info.kind == "bool" ? "" : "\nEnter applies the value typed");
}

namespace {

// one row per parameter: a checkbox for a flag, else a text field taking its value on
// Enter; the hover shows the range and what it is
template <class Params, class Edit>
void ParamRows(const std::vector<core::ParamInfo>& table, const Params& values,
               std::map<std::string, std::string>& editing, Edit edit,
               const std::vector<std::string>& elsewhere = {}) {
  for (const auto& info : table) {
    // one control per parameter: those with their own (the gains' sliders) are not repeated
    if (std::find(elsewhere.begin(), elsewhere.end(), info.name) != elsewhere.end()) continue;
    ImGui::PushID(info.name.c_str());
    const std::string value = values.Get(info.name);
    if (info.kind == "bool") {
      bool on = value == "1";
      if (ImGui::Checkbox(info.name.c_str(), &on)) edit(info.name, on ? "1" : "0");
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", ParamTooltip(info).c_str());
      ImGui::SameLine();
      ImGui::TextDisabled("%s", ParamLabel(info, value).c_str());
    } else {
      const bool typing = editing.count(info.name) > 0;
      std::string text = typing ? editing[info.name] : ShowValue(info.kind, value);
      ImGui::SetNextItemWidth(90);
      const bool enter =
          ImGui::InputText(info.name.c_str(), &text, ImGuiInputTextFlags_EnterReturnsTrue);
      if (enter) {
        editing.erase(info.name);
        edit(info.name, text);
      } else if (ImGui::IsItemActive()) {
        editing[info.name] = text;
      } else {
        editing.erase(info.name);  // left without Enter: back to the value
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", ParamTooltip(info).c_str());
      ImGui::SameLine();
      ImGui::TextDisabled("%s", ParamLabel(info, value).c_str());
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", ParamTooltip(info).c_str());
    }
    ImGui::PopID();
  }
}

}  // namespace

ParamEdit EditLearnerParam(game::Session& session, learning::LearnerParams& pending,
                           const std::string& name, const std::string& value) {
  ParamEdit r;
  learning::LearnerParams next = pending;
  try {
    next.Set(name, value);
    next.Validate();
  } catch (const core::ParamError& e) {
    r.message = e.what();
    return r;
  }
  pending = next;
  r.ok = true;
  // the running learner takes what does not shape its memory; the rest waits for the reset
  learning::Learner& learner = session.Controller().Learner();
  learning::LearnerParams live = learner.Params();
  try {
    live.Set(name, value);
    learner.SetParams(live);
  } catch (const core::ParamError& e) {
    r.needs_reset = true;
    r.message = name + " shapes the memory: it applies when the game is reset (Reset)";
  }
  return r;
}

ParamEdit EditControlParam(game::Session& session, control::ControlParams& pending,
                           const std::string& name, const std::string& value) {
  ParamEdit r;
  control::ControlParams next = pending;
  try {
    next.Set(name, value);
    next.Validate();
    control::ControlParams live = session.Controller().Params();
    live.Set(name, value);
    session.Controller().SetParams(live);
  } catch (const core::ParamError& e) {
    r.message = e.what();
    return r;
  }
  pending = next;
  r.ok = true;
  return r;
}

void LearnerPanel(game::Session& session, ParamPanelState& state, PanelRequests& req) {
  ImGui::SetNextWindowPos(ImVec2(960, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(310, 330), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Learner")) {
    ImGui::End();
    return;
  }
  // live figures
  const learning::Learner& l = session.Controller().Learner();
  const control::ControlStatus& st = session.Controller().Status();
  ImGui::Text("prototypes %zu of %d", l.Memory().Size(), l.Params().max_prototypes);
  ImGui::Text("matched %.0f%% of %d steps",
              st.learner_steps > 0 ? 100.0 * st.matched_steps / st.learner_steps : 0.0,
              st.learner_steps);
  ImGui::Text("memory %.1f MB, searches %llu (cut %llu)", l.MemoryBytes() / 1e6,
              static_cast<unsigned long long>(l.Stats().searches),
              static_cast<unsigned long long>(l.Stats().cut));
  ImGui::Text("learner step %.0f us, budget %s", st.learner_us,
              l.Params().search_budget > 0
                  ? (std::to_string(l.Params().search_budget) + " voxels").c_str()
                  : "none");
  // the blending gains on fine logarithmic sliders (Ctrl+click types a value, 0 included),
  // with kGainStep steps either side; applied at once
  for (const char* name : {"gp", "gv"}) {
    const core::ParamInfo& info =
        *std::find_if(learning::ParamTable().begin(), learning::ParamTable().end(),
                      [&](const core::ParamInfo& i) { return i.name == name; });
    double value = std::stod(state.learner.Get(name));
    std::optional<double> next;
    ImGui::PushID(name);
    ImGui::TextUnformatted(
        (std::string(name) + ": " + ParamLabel(info, state.learner.Get(name))).c_str());
    ImGui::SetNextItemWidth(kGainSliderPx);
    double shown = value;
    if (ImGui::SliderScalar("##log", ImGuiDataType_Double, &shown, &kGainMin, &kGainMax, "%.4g",
                            ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_NoRoundToFormat))
      next = shown;
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s\nCtrl+click to type a value (0 to 1)", ParamTooltip(info).c_str());
    ImGui::SameLine();
    if (ImGui::SmallButton("-")) next = value / kGainStep;
    ImGui::SameLine();
    if (ImGui::SmallButton("+")) next = value > 0 ? value * kGainStep : kGainMin;
    ImGui::PopID();
    if (next) {
      char text[32];
      std::snprintf(text, sizeof text, "%.6g", *next);
      const ParamEdit e = EditLearnerParam(session, state.learner, name, text);
      state.learner_message = e.message;
    }
  }
  if (!state.learner_message.empty())
    ImGui::TextColored(
        state.learner_needs_reset ? ImVec4(0.95f, 0.75f, 0.2f, 1) : ImVec4(1, 0.4f, 0.4f, 1), "%s",
        state.learner_message.c_str());
  if (state.learner_needs_reset && ImGui::Button("Reset now")) req.reset = true;
  ImGui::Separator();
  ParamRows(learning::ParamTable(), state.learner, state.editing,
            [&](const std::string& name, const std::string& value) {
              const ParamEdit e = EditLearnerParam(session, state.learner, name, value);
              state.learner_message = e.message;
              if (e.needs_reset) state.learner_needs_reset = true;
            },
            {"gp", "gv"});
  ImGui::End();
}

void ControllerPanel(game::Session& session, ParamPanelState& state) {
  ImGui::SetNextWindowPos(ImVec2(960, 350), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(310, 360), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Controller")) {
    ImGui::End();
    return;
  }
  // a freeze: the limit and figures as logged (the banner over the scene has the plain words
  // and the one Resume)
  const control::ControlStatus& st = session.Controller().Status();
  if (st.mode == control::Mode::kFrozen) {
    ImGui::PushTextWrapPos(0.0f);
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "frozen: %s", st.freeze.Describe().c_str());
    ImGui::PopTextWrapPos();
  } else {
    ImGui::Text("%s, push %.1f N, hand %.2f m/s", std::string(control::ModeName(st.mode)).c_str(),
                st.push, st.hand_v.norm());
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("the robot's mode, the partner's push it estimates (N), its hand's speed");
    ImGui::Text("it feels the partner leading: %.0f%%", 100 * st.partner_leads);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip(
          "partner_leads: 100%% the partner moves the pair (the robot follows its depth), 0%% "
          "the robot leads (it keeps the taught depth, the press is force)");
  }
  if (!state.control_message.empty())
    ImGui::TextColored(ImVec4(1, 0.4f, 0.4f, 1), "%s", state.control_message.c_str());
  ImGui::Separator();
  ParamRows(control::ControlParamTable(), state.control, state.editing,
            [&](const std::string& name, const std::string& value) {
              state.control_message = EditControlParam(session, state.control, name, value).message;
            });
  ImGui::End();
}

}  // namespace sticky::gui
