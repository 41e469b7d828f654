// The panels run with ImGui and no backend (no window, no GL): they draw, ask for nothing
// untouched, and the speed slider's logarithmic mapping covers 0.25x to 8x.
#include "sticky/gui/panels.h"
#include "sticky/gui/param_panels.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <imgui.h>

#include <imgui_internal.h>
#include "headless_imgui.h"

#include "humanoid.h"
#include "sticky/learning/params.h"
#include "sticky/robot/robot_model.h"
#include "sticky/scenarios/scenario.h"

namespace {

using namespace sticky::gui;

// a session of the circle scenario
struct Game {
  sticky::robot::RobotModel model = sticky::testing::Humanoid();
  sticky::game::SessionConfig cfg = [] {
    sticky::game::SessionConfig c;
    c.scenario = sticky::scenarios::LoadScenario(std::string(STICKY_SOURCE_DIR) +
                                                 "/assets/scenarios/circle.toml");
    return c;
  }();
  sticky::game::Session session{model, cfg};
};

TEST(ParamEdits, ALearnerParameterAppliesAtOnceWhereItCan) {
  Game g;
  sticky::learning::LearnerParams pending = g.cfg.learner;
  const ParamEdit e = EditLearnerParam(g.session, pending, "gp", "0.125");
  EXPECT_TRUE(e.ok) << e.message;
  EXPECT_FALSE(e.needs_reset);
  EXPECT_EQ(pending.gp, 0.125);
  EXPECT_EQ(g.session.Controller().Learner().Params().gp, 0.125) << "the running learner";
}

TEST(ParamEdits, OneThatShapesTheMemoryWaitsForTheReset) {
  Game g;
  sticky::learning::LearnerParams pending = g.cfg.learner;
  const double voxel = g.session.Controller().Learner().Params().voxel;
  const ParamEdit e = EditLearnerParam(g.session, pending, "voxel", "0.05");
  EXPECT_TRUE(e.ok) << e.message;
  EXPECT_TRUE(e.needs_reset);
  EXPECT_NE(e.message.find("reset"), std::string::npos) << e.message;
  EXPECT_EQ(pending.voxel, 0.05);
  EXPECT_EQ(g.session.Controller().Learner().Params().voxel, voxel) << "unchanged for now";
}

TEST(ParamEdits, ABadValueChangesNothingAndSaysWhy) {
  Game g;
  sticky::learning::LearnerParams pending = g.cfg.learner;
  const sticky::learning::LearnerParams before = pending;
  for (const char* v : {"2", "abc", "nan"}) {
    const ParamEdit e = EditLearnerParam(g.session, pending, "gp", v);
    EXPECT_FALSE(e.ok) << v;
    EXPECT_NE(e.message.find("gp"), std::string::npos) << v << ": " << e.message;
  }
  EXPECT_EQ(pending, before);
  EXPECT_FALSE(EditLearnerParam(g.session, pending, "no_such", "1").ok);
  sticky::control::ControlParams cp = g.cfg.control;
  const ParamEdit bad = EditControlParam(g.session, cp, "max_hand_speed", "-1");
  EXPECT_FALSE(bad.ok);
  EXPECT_EQ(cp, g.cfg.control);
}

TEST(ParamEdits, AControllerParameterAppliesAtOnce) {
  Game g;
  sticky::control::ControlParams pending = g.cfg.control;
  const ParamEdit e = EditControlParam(g.session, pending, "max_hand_speed", "0.5");
  EXPECT_TRUE(e.ok) << e.message;
  EXPECT_EQ(pending.max_hand_speed, 0.5);
  EXPECT_EQ(g.session.Controller().Params().max_hand_speed, 0.5);
  const ParamEdit flag = EditControlParam(g.session, pending, "safety", "0");
  EXPECT_TRUE(flag.ok) << flag.message;
  EXPECT_FALSE(g.session.Controller().Params().safety);
}

class Panels : public ::testing::Test {
 protected:
  sticky::testing::HeadlessImGui imgui_;
};

TEST(PanelsSpeed, TheSliderIsLogarithmicOverTheSpeedRange) {
  EXPECT_DOUBLE_EQ(SpeedFromSlider(0), SimClock::kMinSpeed);
  EXPECT_DOUBLE_EQ(SpeedFromSlider(1), SimClock::kMaxSpeed);
  EXPECT_NEAR(SpeedFromSlider(0.4), 1.0, 1e-12) << "1x at 2/5 of the way (0.25 * 32^0.4)";
  for (double s : {0.25, 0.5, 1.0, 3.0, 8.0})
    EXPECT_NEAR(SpeedFromSlider(SliderFromSpeed(s)), s, 1e-12);
  EXPECT_DOUBLE_EQ(SpeedFromSlider(-1), SimClock::kMinSpeed);
  EXPECT_DOUBLE_EQ(SpeedFromSlider(2), SimClock::kMaxSpeed);
}

TEST_F(Panels, DrawWithNoBackendAndAskForNothingUntouched) {
  Game g;
  sticky::game::Session& session = g.session;
  ParamPanelState params;
  params.learner = g.cfg.learner;
  params.control = g.cfg.control;
  SimClock clock(0.002);
  CameraControl camera;
  PanelState state;
  state.show_help = true;
  FrameStats stats;
  for (int frame = 0; frame < 3; ++frame) {
    ImGui::NewFrame();
    PanelRequests req;
    SimulationPanel(session, clock, stats, state, req);
    ViewPanel(camera, state, req);
    HelpPanel(state);
    LearnerPanel(session, params, req);
    ControllerPanel(session, params);
    ImGui::Render();
    EXPECT_FALSE(req.reset || req.resume || req.view_changed || req.reset_camera) << frame;
    ASSERT_NE(ImGui::GetDrawData(), nullptr);
    // auto-sized windows show from the second frame (the first one measures them)
    if (frame > 0) {
      EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 100) << "the panels drew";
    }
  }
  for (const char* name : {"Simulation", "View", "Help", "Learner", "Controller"})
    EXPECT_NE(ImGui::FindWindowByName(name), nullptr) << name;
  EXPECT_FALSE(clock.Paused());
  EXPECT_EQ(clock.Speed(), 1.0);
  EXPECT_TRUE(state.show_help);
  EXPECT_EQ(params.learner, g.cfg.learner) << "drawing changes no parameter";
  EXPECT_EQ(params.control, g.cfg.control);
}

// one frame of the dialog; `press`: a button of `window` to activate first (an item is
// activated in one frame and pressed in the next)
PanelRequests DialogFrame(size_t prototypes, bool ask, const char* window = nullptr,
                          const char* press = nullptr) {
  ImGui::NewFrame();
  if (window) {
    ImGuiWindow* w = ImGui::FindWindowByName(window);
    EXPECT_NE(w, nullptr) << window;
    if (w) ImGui::ActivateItem(w->GetID(press));
  }
  PanelRequests req;
  req.reset = ask;
  ResetDialog(prototypes, req);
  ImGui::Render();
  return req;
}

// a stray R wiped the learnt memory with no question (issue 13)
TEST_F(Panels, AResetWithALearntMemoryAsksFirst) {
  PanelRequests req = DialogFrame(0, true);
  EXPECT_TRUE(req.reset && req.reset_confirmed) << "nothing learnt: nothing to ask";
  EXPECT_FALSE(req.reset_keep_memory);

  req = DialogFrame(42, true);
  EXPECT_FALSE(req.reset) << "held for the answer";
  EXPECT_FALSE(ImGui::GetCurrentContext()->OpenPopupStack.empty()) << "asked";
  DialogFrame(42, false);
  DialogFrame(42, false, "Reset the game?", "Reset, keep what it learnt");
  req = DialogFrame(42, false);
  EXPECT_TRUE(req.reset && req.reset_confirmed && req.reset_keep_memory);
  EXPECT_TRUE(ImGui::GetCurrentContext()->OpenPopupStack.empty()) << "answered";

  DialogFrame(42, true);
  DialogFrame(42, false, "Reset the game?", "Reset and forget");
  req = DialogFrame(42, false);
  EXPECT_TRUE(req.reset && req.reset_confirmed);
  EXPECT_FALSE(req.reset_keep_memory);

  DialogFrame(42, true);
  DialogFrame(42, false, "Reset the game?", "Cancel");
  req = DialogFrame(42, false);
  EXPECT_FALSE(req.reset);
  EXPECT_TRUE(ImGui::GetCurrentContext()->OpenPopupStack.empty()) << "answered";
}

TEST_F(Panels, TheSignSaysWhoLeadsAndAFreezeHasABannerInFrontWithResume) {
  Game g;
  for (int i = 0; i < 1500; ++i) g.session.Step();  // 3 s of the circle, led by its script
  EXPECT_EQ(WhoLeads(g.session), Lead::kPartner);
  EXPECT_EQ(LeadWords(Lead::kPartner, false), "PARTNER LEADS");
  EXPECT_EQ(LeadWords(Lead::kPartner, true), "YOU LEAD");
  EXPECT_EQ(LeadWords(Lead::kRobot, false), "ROBOT LEADS");
  EXPECT_EQ(LeadWords(Lead::kLost, true).rfind("LOST", 0), 0u);

  g.session.Controller().Freeze(g.session.Time());
  g.session.Step();
  ASSERT_EQ(WhoLeads(g.session), Lead::kFrozen);
  // drawn over a panel that was focused last: the banner is in front of it
  for (int frame = 0; frame < 3; ++frame) {
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(400, 0));
    ImGui::SetNextWindowSize(ImVec2(500, 300));
    ImGui::Begin("Other");
    ImGui::End();
    ImGui::SetWindowFocus("Other");  // clicked: brought to the front
    PanelRequests req;
    FreezeBanner(g.session, req);
    ImGui::Render();
  }
  ImGuiWindow* banner = ImGui::FindWindowByName("##freeze");
  ASSERT_NE(banner, nullptr);
  const ImVector<ImGuiWindow*>& order = ImGui::GetCurrentContext()->Windows;  // back to front
  EXPECT_GT(order.index_from_ptr(order.find(banner)),
            order.index_from_ptr(order.find(ImGui::FindWindowByName("Other"))))
      << "displayed in front of the focused panel";
  // Resume
  ImGui::NewFrame();
  ImGui::ActivateItem(banner->GetID("Resume (Enter)"));
  PanelRequests req;
  FreezeBanner(g.session, req);
  ImGui::Render();
  ImGui::NewFrame();
  FreezeBanner(g.session, req);
  ImGui::Render();
  EXPECT_TRUE(req.resume);
}

// the fields showed float noise (0.0823500007, 7.9999998e-05, M_a as 0.7853981633974) and
// bare names (mp, gd) until hovered
TEST(ParamText, ValuesToSixDigitsLabelsInWordsWithUnitsAndAnglesInDegrees) {
  EXPECT_EQ(ShowValue("real", "0.0823500007"), "0.08235");
  EXPECT_EQ(ShowValue("real", "7.9999998e-05"), "8e-05");
  EXPECT_EQ(ShowValue("real", "0.7853981633974"), "0.785398");
  EXPECT_EQ(ShowValue("int", "20000"), "20000");
  EXPECT_EQ(ShowValue("real", "abc"), "abc");
  const auto& table = sticky::learning::ParamTable();
  const auto find = [&](const char* name) {
    return *std::find_if(table.begin(), table.end(),
                         [&](const sticky::core::ParamInfo& i) { return i.name == name; });
  };
  EXPECT_EQ(ParamLabel(find("mp"), "0.15"), "prediction match bound M_p (m)");
  EXPECT_EQ(ParamLabel(find("ma"), "0.7853981633974"), "[45 deg] prediction match bound M_a (rad)");
  EXPECT_EQ(ParamLabel(find("gp"), "0.0025"), "positional gravity g_p (eq 6)");
  const std::string tip = ParamTooltip(find("mp"));
  for (const char* part : {"mp", "M_p", "(0, 2] m", "real"})
    EXPECT_NE(tip.find(part), std::string::npos) << part << " in " << tip;
  // every parameter has a label in words and a tooltip with its range
  for (const auto& info : table) {
    EXPECT_FALSE(ParamLabel(info, "1").empty()) << info.name;
    EXPECT_NE(ParamTooltip(info).find(info.range), std::string::npos) << info.name;
  }
}

// the learner panel's frame; `press`: an item of it to activate first
void LearnerFrame(Game& g, ParamPanelState& params, const char* press = nullptr) {
  ImGui::NewFrame();
  if (press) {
    ImGuiWindow* w = ImGui::FindWindowByName("Learner");
    ASSERT_NE(w, nullptr);
    ImGui::PushOverrideID(w->GetID("gp"));
    const ImGuiID id = ImGui::GetID(press);
    ImGui::PopID();
    ImGui::ActivateItem(id);
  }
  PanelRequests req;
  LearnerPanel(g.session, params, req);
  ImGui::Render();
}

TEST_F(Panels, TheGainsHaveOneFineLogarithmicSliderEachAndStepButtons) {
  Game g;
  ParamPanelState params;
  params.learner = g.cfg.learner;
  params.control = g.cfg.control;
  for (int i = 0; i < 3; ++i) LearnerFrame(g, params);
  const double gp = g.session.Controller().Learner().Params().gp;
  LearnerFrame(g, params, "+");
  LearnerFrame(g, params);
  EXPECT_NEAR(g.session.Controller().Learner().Params().gp, gp * kGainStep, 1e-9)
      << "+ takes 10% more, at once";
  LearnerFrame(g, params, "-");
  LearnerFrame(g, params);
  EXPECT_NEAR(g.session.Controller().Learner().Params().gp, gp, 1e-9);
  // a decade every 55 px: 50 px of drag is at most a factor of 10^(50/55), not 33
  EXPECT_LT(std::pow(kGainMax / kGainMin, 50.0 / kGainSliderPx), 8.5);
}

TEST_F(Panels, TheSignFollowsWhatThePartnerDoes) {
  Game g;
  sticky::game::SessionConfig cfg = g.cfg;
  cfg.scenario = sticky::scenarios::LoadScenario(std::string(STICKY_SOURCE_DIR) +
                                                 "/assets/scenarios/lead-then-follow.toml");
  sticky::game::Session s(g.model, cfg);
  while (s.Time() < 5) s.Step();
  EXPECT_EQ(WhoLeads(s), Lead::kPartner);
  while (s.Time() < 62) s.Step();  // the script follows from 60 s
  EXPECT_EQ(WhoLeads(s), Lead::kRobot);
  s.UserLead(s.Hand().Position());
  s.Step();
  EXPECT_EQ(WhoLeads(s), Lead::kPartner);
  EXPECT_EQ(LeadWords(WhoLeads(s), true), "YOU LEAD");
  s.UserFollow();
  s.Step();
  EXPECT_EQ(WhoLeads(s), Lead::kRobot);
}

}  // namespace

// full screen and back: the panels at the right and the bottom go with those edges, the
// left column (to its folded panels, clear of the bottom) stays, and the layout comes back
// as it was
TEST(PanelLayout, PanelsOnTheRightAndBottomFollowTheirEdgesWhenTheDisplayResizes) {
  sticky::testing::HeadlessImGui imgui;
  struct Panel {
    const char* name;
    ImVec2 at, size;
  };
  const Panel panels[] = {{"left", {10, 10}, {250, 230}},
                          {"right", {960, 10}, {310, 330}},
                          {"bottom", {330, 515}, {620, 200}},
                          {"low left", {10, 620}, {140, 24}},
                          {"folded", {10, 600}, {200, 300}}};
  auto frame = [&](ImVec2 display, const ImVec2* resized_from) {
    ImGui::GetIO().DisplaySize = display;
    ImGui::NewFrame();
    if (resized_from != nullptr) FollowDisplayEdges(*resized_from, display);
    for (const Panel& p : panels) {
      ImGui::SetNextWindowPos(p.at, ImGuiCond_FirstUseEver);
      ImGui::SetNextWindowSize(p.size, ImGuiCond_Always);
      // open it would reach past the bottom; folded it is a title bar 100 px above it
      ImGui::SetNextWindowCollapsed(std::string(p.name) == "folded", ImGuiCond_Always);
      ImGui::Begin(p.name);
      ImGui::End();
    }
    ImGui::Render();
  };
  auto at = [](const char* name) { return ImGui::FindWindowByName(name)->Pos; };
  const ImVec2 small(1280, 720), large(1600, 900);
  frame(small, nullptr);
  frame(large, &small);
  EXPECT_FLOAT_EQ(at("left").x, 10);
  EXPECT_FLOAT_EQ(at("left").y, 10);
  EXPECT_FLOAT_EQ(at("right").x, 1280);  // 10 px from the right edge, as before
  EXPECT_FLOAT_EQ(at("right").y, 10);
  EXPECT_FLOAT_EQ(at("bottom").x, 330);
  EXPECT_FLOAT_EQ(at("bottom").y, 695);  // 5 px from the bottom, as before
  EXPECT_FLOAT_EQ(at("low left").x, 10);
  EXPECT_FLOAT_EQ(at("low left").y, 620);  // 76 px above the bottom: not at the edge
  EXPECT_FLOAT_EQ(at("folded").y, 600);
  frame(small, &large);
  for (const Panel& p : panels) {
    EXPECT_FLOAT_EQ(at(p.name).x, p.at.x) << p.name;
    EXPECT_FLOAT_EQ(at(p.name).y, p.at.y) << p.name;
  }
}
