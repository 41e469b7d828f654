#include "param_panels.h"

#include <cstdio>
#include <string>
#include <vector>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "sticky/control/controller.h"
#include "sticky/learning/learner.h"

namespace sticky::gui {
namespace {

// one row per parameter: a checkbox for a flag, else a text field taking its value on
// Enter; the hover shows the range and what it is
template <class Params, class Edit>
void ParamRows(const std::vector<learning::ParamInfo>& table, const Params& values,
               std::map<std::string, std::string>& editing, Edit edit) {
  for (const auto& info : table) {
    ImGui::PushID(info.name.c_str());
    if (info.kind == "bool") {
      bool on = values.Get(info.name) == "1";
      if (ImGui::Checkbox(info.name.c_str(), &on)) edit(info.name, on ? "1" : "0");
    } else {
      const bool typing = editing.count(info.name) > 0;
      std::string text = typing ? editing[info.name] : values.Get(info.name);
      ImGui::SetNextItemWidth(110);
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
    }
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s\n%s: %s", info.doc.c_str(), info.kind.c_str(), info.range.c_str());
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
  } catch (const learning::ParamError& e) {
    r.message = e.what();
    return r;
  }
  pending = next;
  r.ok = true;
  // the running learner takes what does not shape its memory; the rest waits for the reset
  learning::Learner& learner = session.Controller().GetLearner();
  learning::LearnerParams live = learner.params();
  try {
    live.Set(name, value);
    learner.SetParams(live);
  } catch (const learning::ParamError& e) {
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
  } catch (const learning::ParamError& e) {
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
  const learning::Learner& l = session.Controller().GetLearner();
  const control::ControlStatus& st = session.Controller().Status();
  ImGui::Text("prototypes %zu of %d", l.memory().Size(), l.params().max_prototypes);
  ImGui::Text("matched %.0f%% of %d steps",
              st.learner_steps > 0 ? 100.0 * st.matched_steps / st.learner_steps : 0.0,
              st.learner_steps);
  ImGui::Text("memory %.1f MB, searches %llu (cut %llu)", l.MemoryBytes() / 1e6,
              static_cast<unsigned long long>(l.stats().searches),
              static_cast<unsigned long long>(l.stats().cut));
  ImGui::Text("learner step %.0f us, budget %s", st.learner_us,
              l.params().search_budget > 0
                  ? (std::to_string(l.params().search_budget) + " voxels").c_str()
                  : "none");
  // the blending gains on logarithmic sliders (0 at the left end), applied at once
  for (const char* name : {"gp", "gv"}) {
    float value = static_cast<float>(std::stod(state.learner.Get(name)));
    ImGui::SetNextItemWidth(180);
    if (ImGui::SliderFloat((std::string(name) + "##log").c_str(), &value, 0.0f, 1.0f, "%.5f",
                           ImGuiSliderFlags_Logarithmic)) {
      char text[32];
      std::snprintf(text, sizeof text, "%.9g", static_cast<double>(value));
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
            });
  ImGui::End();
}

void ControllerPanel(game::Session& session, ParamPanelState& state, PanelRequests& req) {
  ImGui::SetNextWindowPos(ImVec2(960, 350), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(310, 360), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Controller")) {
    ImGui::End();
    return;
  }
  // the freeze, in a banner with the limit that tripped and Resume
  const control::ControlStatus& st = session.Controller().Status();
  if (st.mode == control::Mode::kFrozen) {
    ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.75f, 0.1f, 0.1f, 1.0f));
    ImGui::BeginChild("frozen", ImVec2(0, 3.2f * ImGui::GetTextLineHeightWithSpacing()), true);
    ImGui::TextWrapped("FROZEN: %s", st.freeze.Describe().c_str());
    if (ImGui::Button("Resume")) req.resume = true;
    ImGui::EndChild();
    ImGui::PopStyleColor();
  } else {
    ImGui::Text("%s, push %.1f N, hand %.2f m/s", std::string(control::ModeName(st.mode)).c_str(),
                st.push, st.hand_v.norm());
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
