#include "sticky/gui/panels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>
#include <imgui_internal.h>  // BringWindowToDisplayFront, the windows' list

#include "sticky/control/controller.h"

namespace sticky::gui {

double SpeedFromSlider(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return SimClock::kMinSpeed * std::pow(SimClock::kMaxSpeed / SimClock::kMinSpeed, u);
}

double SliderFromSpeed(double speed) {
  speed = std::clamp(speed, SimClock::kMinSpeed, SimClock::kMaxSpeed);
  return std::log(speed / SimClock::kMinSpeed) /
         std::log(SimClock::kMaxSpeed / SimClock::kMinSpeed);
}

// s: a lag of the game behind the wall clock shown in the Simulation panel
constexpr double kLagShown = 0.005;

int LearnerPeriodSteps(const game::Session& session, const SimClock& clock) {
  const double rate = session.Config().control.learn_rate;
  if (!(rate > 0)) return 1;
  return std::max(1, static_cast<int>(std::lround(1.0 / (rate * clock.Dt()))));
}

void SimulationPanel(const game::Session& session, SimClock& clock, const FrameStats& stats,
                     PanelState& state, PanelRequests& req) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Simulation", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  ImGui::Text("%s", session.Config().scenario.name.c_str());
  // paused, a single physics step shows
  if (clock.Paused())
    ImGui::Text("t = %.3f s   %.0f fps (%.1f ms)", session.Time(), stats.fps, stats.frame_ms);
  else
    ImGui::Text("t = %.2f s   %.0f fps (%.1f ms)", session.Time(), stats.fps, stats.frame_ms);
  ImGui::Text("%.2fx real time%s", stats.sim_ratio, clock.Paused() ? "   PAUSED" : "");
  if (clock.RecentLag() > kLagShown)
    ImGui::TextColored(ImVec4(0.85f, 0.45f, 0.1f, 1), "fell behind the wall clock by %.2f s lately",
                       clock.RecentLag());

  if (ImGui::Button(clock.Paused() ? "Resume (Space)" : "Pause (Space)")) clock.TogglePause();
  ImGui::SameLine();
  if (ImGui::Button("Step (N)")) {
    clock.SetPaused(true);
    clock.RequestStep(ImGui::GetIO().KeyShift ? 1 : LearnerPeriodSteps(session, clock));
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("one learner period (0.1 s); with Shift one physics step (%.0f ms)",
                      1e3 * clock.Dt());
  ImGui::SameLine();
  if (ImGui::Button("Reset (R)")) req.reset = true;

  // speed: a logarithmic slider showing the factor
  float u = static_cast<float>(SliderFromSpeed(clock.Speed()));
  char label[32];
  std::snprintf(label, sizeof label, "%.2fx", clock.Speed());
  ImGui::SetNextItemWidth(180);
  if (ImGui::SliderFloat("speed", &u, 0.0f, 1.0f, label)) clock.SetSpeed(SpeedFromSlider(u));
  if (ImGui::Button("1x")) clock.SetSpeed(1.0);

  // the seed the next reset uses
  ImGui::SetNextItemWidth(180);
  ImGui::InputScalar("seed", ImGuiDataType_S64, &state.seed);
  if (state.seed < 0) state.seed = 0;
  ImGui::SameLine();
  if (ImGui::Button("Apply")) req.reset = true;

  // the robot's state (a freeze: the Controller panel has its banner and Resume)
  const control::ControlStatus& st = session.Controller().Status();
  ImGui::Text("robot: %s   force %.1f N", std::string(control::ModeName(st.mode)).c_str(),
              session.Contact().Force().norm());
  ImGui::Text("prototypes %zu   knot shifts %d", session.LastRow().prototypes, st.shifts);
  ImGui::Checkbox("Help", &state.show_help);
  ImGui::End();
}

void ViewPanel(const CameraControl& camera, PanelState& state, PanelRequests& req) {
  ImGui::SetNextWindowPos(ImVec2(10, 410), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("View", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  // the camera's presets (the current one highlighted) and reset
  const scene::ViewPreset presets[] = {scene::ViewPreset::kFront, scene::ViewPreset::kSide,
                                       scene::ViewPreset::kTop, scene::ViewPreset::kThreeQuarter};
  for (size_t i = 0; i < 4; ++i) {
    if (i > 0) ImGui::SameLine();
    const std::string name(scene::ViewName(presets[i]));
    const bool current = camera.Preset() == presets[i];
    if (current)
      ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
    if (ImGui::Button(name.c_str())) {
      req.view_changed = true;
      req.view = presets[i];
    }
    if (current) ImGui::PopStyleColor();
  }
  if (ImGui::Button("Reset camera (C)")) req.reset_camera = true;
  ImGui::SameLine();
  bool follow = camera.Following();
  if (ImGui::Checkbox("follow the contact (F)", &follow)) req.toggle_follow = true;

  scene::SceneOptions& o = state.view;
  ImGui::Checkbox("robot", &o.robot);
  ImGui::SameLine();
  ImGui::Checkbox("partner", &o.partner);
  ImGui::Checkbox("prototypes", &o.prototypes);
  ImGui::SameLine();
  ImGui::Checkbox("knots", &o.knots);
  ImGui::Checkbox("predicted path", &o.predicted);
  ImGui::SameLine();
  ImGui::Checkbox("gaze", &o.gaze);
  ImGui::Checkbox("force arrow", &o.force);
  ImGui::SameLine();
  ImGui::Checkbox("workspace", &o.workspace);
  ImGui::Checkbox("floor grid", &o.grid);
  ImGui::End();
}

void HelpPanel(PanelState& state) {
  if (!state.show_help) return;
  ImGui::SetNextWindowPos(ImVec2(300, 45), ImGuiCond_FirstUseEver);
  if (ImGui::Begin("Help", &state.show_help, ImGuiWindowFlags_AlwaysAutoResize))
    ImGui::TextUnformatted(BindingsHelp().c_str());
  ImGui::End();
}

void ApplyPartnerSettings(const PanelState& state, game::Session& session) {
  const double push = std::clamp(static_cast<double>(state.push_n), 0.0, kMaxPanelPush);
  session.SetPartnerPush(state.own_push ? push : -1.0);
  session.SetScenarioSpeed(std::clamp(static_cast<double>(state.scenario_speed), kMinScenarioSpeed,
                                      game::Session::kMaxScenarioSpeed));
}

void PartnerPanel(game::Session& session, const HandGrab& grab, PanelState& state) {
  ImGui::SetNextWindowPos(ImVec2(10, 250), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Partner", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  const bool scripted = session.Driver() == game::PartnerDriver::kScript;
  int who = scripted ? 0 : (session.UserLeading() ? 1 : 2);
  const int was = who;
  ImGui::RadioButton("scenario (P)", &who, 0);
  ImGui::SameLine();
  ImGui::RadioButton("mouse leads", &who, 1);
  ImGui::SameLine();
  ImGui::RadioButton("mouse follows", &who, 2);
  if (who != was) {
    if (who == 0) session.ReturnToScript();
    if (who == 1) session.UserLead(session.Hand().Position());  // held where it is
    if (who == 2) session.UserFollow();
  }
  const scenarios::PartnerCommand& c = session.Partner();
  if (scripted)
    ImGui::Text("%s, segment %d, scenario time %.1f s",
                std::string(scenarios::ModeName(c.mode)).c_str(), c.segment + 1,
                session.ScenarioTime());
  else
    ImGui::Text("the mouse's partner %s", session.UserLeading() ? "leads" : "follows the robot");
  if (grab.Active())
    ImGui::TextColored(ImVec4(0.4f, 0.8f, 1.0f, 1),
                       "holding the hand: plane %+.0f mm into the scene", 1000.0 * grab.Depth());
  else
    ImGui::TextDisabled("drag the partner's hand to lead (L: lead/follow)");

  ImGui::SetNextItemWidth(180);
  if (ImGui::SliderFloat("scenario speed", &state.scenario_speed,
                         static_cast<float>(kMinScenarioSpeed),
                         static_cast<float>(game::Session::kMaxScenarioSpeed), "%.2fx",
                         ImGuiSliderFlags_Logarithmic))
    ApplyPartnerSettings(state, session);
  if (ImGui::Checkbox("own push", &state.own_push)) ApplyPartnerSettings(state, session);
  ImGui::SameLine();
  ImGui::BeginDisabled(!state.own_push);
  ImGui::SetNextItemWidth(120);
  if (ImGui::SliderFloat("N##push", &state.push_n, 0.0f, static_cast<float>(kMaxPanelPush), "%.1f"))
    ApplyPartnerSettings(state, session);
  ImGui::EndDisabled();
  ImGui::Text("push %.1f N   contact %s, %.1f N", session.PartnerPush(),
              session.Contact().in_contact ? "yes" : "no", session.Contact().normal_force);
  ImGui::End();
}

void CaptionPanel(const DemoTour& tour, double t, PanelRequests& req) {
  // at the bottom, in the middle: the robot and the partner stand in the upper half
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  constexpr float kWidth = 620;
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y - 10), ImGuiCond_FirstUseEver,
                          ImVec2(0.5f, 1.0f));
  ImGui::SetNextWindowBgAlpha(0.85f);
  if (!ImGui::Begin("Caption", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    return;
  }
  // a little larger than the other panels: read from across a room
  ImGui::SetWindowFontScale(1.25f);
  const DemoStage& stage = tour.Current();
  ImGui::TextColored(ImVec4(0.55f, 0.8f, 1.0f, 1), "Stage %zu of %zu: %s", tour.StageIndex() + 1,
                     tour.StageCount(), stage.title.c_str());
  ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + kWidth);
  ImGui::TextUnformatted(tour.CaptionAt(t).c_str());
  ImGui::PopTextWrapPos();

  // the stage's progress in the game's time (a hold stretches it)
  const double length = tour.EndTime() - stage.start;
  const double into = std::clamp(t - stage.start, 0.0, length);
  char label[64];
  std::snprintf(label, sizeof label, "%.0f / %.0f s%s", into, length,
                tour.Held() ? "  (held while you play)" : "");
  if (ImGui::Button("< Previous")) req.demo_previous = true;
  ImGui::SameLine();
  if (ImGui::Button("Next >")) req.demo_next = true;
  ImGui::SameLine();
  ImGui::ProgressBar(length > 0 ? static_cast<float>(into / length) : 0.0f,
                     ImVec2(kWidth - ImGui::GetCursorPosX() + ImGui::GetStyle().WindowPadding.x, 0),
                     label);
  ImGui::End();
}

void KeepOnScreen() {
  const ImVec2 display = ImGui::GetIO().DisplaySize, at = ImGui::GetWindowPos(),
               size = ImGui::GetWindowSize();
  const ImVec2 to(std::clamp(at.x, 0.0f, std::max(0.0f, display.x - size.x)),
                  std::clamp(at.y, 0.0f, std::max(0.0f, display.y - size.y)));
  if (to.x != at.x || to.y != at.y) ImGui::SetWindowPos(to);
}

namespace {

// where a panel at `at`, `size` as it shows, goes when the display changes from before to
// after: with the right or bottom edge when it touches it and lies on that side of the
// middle, within a slack for the default layout's gap to the edge
// (PanelLayout.PanelsOnTheRightAndBottomFollowTheirEdgesWhenTheDisplayResizes)
ImVec2 FollowedPos(ImVec2 at, ImVec2 size, ImVec2 before, ImVec2 after) {
  constexpr float kEdgeSlackPx = 24.0f;
  ImVec2 to = at;
  if (at.x + size.x >= before.x - kEdgeSlackPx && at.x + 0.5f * size.x > 0.5f * before.x)
    to.x = std::max(0.0f, at.x + after.x - before.x);
  if (at.y + size.y >= before.y - kEdgeSlackPx && at.y + 0.5f * size.y > 0.5f * before.y)
    to.y = std::max(0.0f, at.y + after.y - before.y);
  return to;
}

}  // namespace

void FollowDisplayEdges(ImVec2 before, ImVec2 after) {
  for (ImGuiWindow* w : ImGui::GetCurrentContext()->Windows) {
    if (w->ParentWindow != nullptr ||
        (w->Flags & (ImGuiWindowFlags_Tooltip | ImGuiWindowFlags_Popup)) != 0)
      continue;
    // as it shows: a folded panel by its title bar
    const ImVec2 to = FollowedPos(w->Pos, w->Size, before, after);
    if (to.x != w->Pos.x || to.y != w->Pos.y) ImGui::SetWindowPos(w, to);
  }
}

void FollowKeptLayout(ImVec2 before, ImVec2 after) {
  ImChunkStream<ImGuiWindowSettings>& kept = ImGui::GetCurrentContext()->SettingsWindows;
  const float folded = ImGui::GetFrameHeight();
  // the ini keeps shorts
  auto kept_px = [](float v) { return static_cast<short>(std::min(v, 32767.0f)); };
  for (ImGuiWindowSettings* ws = kept.begin(); ws != nullptr; ws = kept.next_chunk(ws)) {
    const ImVec2 size(ws->Size.x, ws->Collapsed ? folded : ws->Size.y);
    const ImVec2 to = FollowedPos(ImVec2(ws->Pos.x, ws->Pos.y), size, before, after);
    ws->Pos = ImVec2ih(kept_px(to.x), kept_px(to.y));
  }
}

Lead WhoLeads(const game::Session& session) {
  const control::ControlStatus& st = session.Controller().Status();
  if (st.mode == control::Mode::kFrozen) return Lead::kFrozen;
  if (st.mode == control::Mode::kLost) return Lead::kLost;
  // what the partner does, which the app knows (the robot only guesses it: a leader on the
  // loop the robot learnt moves as the robot would)
  if (session.Driver() == game::PartnerDriver::kUser)
    return session.UserLeading() ? Lead::kPartner : Lead::kRobot;
  switch (session.Partner().mode) {
    case scenarios::PartnerMode::kFollow:
      return Lead::kRobot;
    case scenarios::PartnerMode::kAway:
      return Lead::kLost;
    case scenarios::PartnerMode::kLead:
    case scenarios::PartnerMode::kShove:
      break;
  }
  return Lead::kPartner;
}

std::string LeadWords(Lead lead, bool user_partner) {
  switch (lead) {
    case Lead::kPartner:
      return user_partner ? "YOU LEAD" : "PARTNER LEADS";
    case Lead::kRobot:
      return "ROBOT LEADS";
    case Lead::kLost:
      return user_partner ? "LOST: the robot waits for your hand"
                          : "LOST: the robot waits for the partner's hand";
    case Lead::kFrozen:
      return "FROZEN";
  }
  return "";
}

void LeadSign(const game::Session& session) {
  const Lead lead = WhoLeads(session);
  if (lead == Lead::kFrozen) return;  // the banner says it
  const std::string words = LeadWords(lead, session.Driver() == game::PartnerDriver::kUser);
  // the partner's skin, the robot's palm, amber for a loss
  const ImU32 colour = lead == Lead::kPartner ? IM_COL32(222, 173, 140, 255)
                       : lead == Lead::kRobot ? IM_COL32(90, 150, 230, 255)
                                              : IM_COL32(240, 160, 40, 255);
  ImDrawList* dl = ImGui::GetBackgroundDrawList();
  ImFont* font = ImGui::GetFont();
  const float size = 2.0f * ImGui::GetFontSize();
  const ImVec2 text = font->CalcTextSizeA(size, 1e9f, 0.0f, words.c_str());
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const ImVec2 at(0.5f * (display.x - text.x), 12.0f);
  dl->AddRectFilled(ImVec2(at.x - 12, at.y - 6), ImVec2(at.x + text.x + 12, at.y + text.y + 6),
                    IM_COL32(20, 22, 28, 190), 8.0f);
  dl->AddText(font, size, at, colour, words.c_str());
}

void FreezeBanner(const game::Session& session, PanelRequests& req) {
  const control::ControlStatus& st = session.Controller().Status();
  if (st.mode != control::Mode::kFrozen) return;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0.5f * display.x, 10), ImGuiCond_Always, ImVec2(0.5f, 0.0f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(360, 0),
                                      ImVec2(std::max(360.0f, display.x - 40), 1e9f));
  ImGui::PushStyleColor(ImGuiCol_WindowBg, ImVec4(0.55f, 0.08f, 0.06f, 0.95f));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoMove;
  if (ImGui::Begin("##freeze", nullptr, flags)) {
    // above every panel, without taking the keyboard from a text field
    ImGui::BringWindowToDisplayFront(ImGui::GetCurrentWindow());
    ImGui::SetWindowFontScale(1.3f);
    ImGui::PushTextWrapPos(std::min(640.0f, display.x - 60));
    ImGui::TextUnformatted(st.freeze.Plain().c_str());
    ImGui::PopTextWrapPos();
    ImGui::TextUnformatted("It holds still until you resume.");
    if (ImGui::Button("Resume (Enter)")) req.resume = true;
  }
  ImGui::End();
  ImGui::PopStyleColor();
}

void ResetDialog(size_t prototypes, PanelRequests& req) {
  constexpr const char* kTitle = "Reset the game?";
  if (req.reset && !req.reset_confirmed) {
    if (prototypes == 0) {
      req.reset_confirmed = true;  // nothing learnt: nothing to lose
    } else {
      req.reset = false;
      ImGui::OpenPopup(kTitle);
    }
  }
  if (!ImGui::BeginPopupModal(kTitle, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::Text("The robot has learnt %zu prototypes. A reset starts the game again.", prototypes);
  if (ImGui::Button("Reset, keep what it learnt")) {
    req.reset = req.reset_confirmed = req.reset_keep_memory = true;
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Reset and forget")) {
    req.reset = req.reset_confirmed = true;
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel") || ImGui::IsKeyPressed(ImGuiKey_Escape)) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

}  // namespace sticky::gui
