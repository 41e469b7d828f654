// The panels run with ImGui and no backend (no window, no GL): they draw, ask for nothing
// untouched, and the speed slider's logarithmic mapping covers 0.25x to 8x.
#include "panels.h"

#include <string>

#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "sticky/scenarios/scenario.h"
#include "sticky/sim/robot_model.h"

namespace {

using namespace sticky::gui;

class Panels : public ::testing::Test {
 protected:
  void SetUp() override {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(1280, 720);
    io.DeltaTime = 1.0f / 60;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  }
  void TearDown() override { ImGui::DestroyContext(); }
};

TEST(PanelsSpeed, TheSliderIsLogarithmicOverTheSpeedRange) {
  EXPECT_DOUBLE_EQ(SpeedFromSlider(0), SimClock::kMinSpeed);
  EXPECT_DOUBLE_EQ(SpeedFromSlider(1), SimClock::kMaxSpeed);
  EXPECT_NEAR(SpeedFromSlider(0.4), 1.0, 1e-12) << "1x at 2/5 of the way (0.25 * 32^0.4)";
  for (double s : {0.25, 0.5, 1.0, 3.0, 8.0}) EXPECT_NEAR(SpeedFromSlider(SliderFromSpeed(s)), s, 1e-12);
  EXPECT_DOUBLE_EQ(SpeedFromSlider(-1), SimClock::kMinSpeed);
  EXPECT_DOUBLE_EQ(SpeedFromSlider(2), SimClock::kMaxSpeed);
}

TEST_F(Panels, DrawWithNoBackendAndAskForNothingUntouched) {
  const auto model = sticky::sim::RobotModel::Load(std::string(STICKY_SOURCE_DIR) +
                                                   "/assets/robots/humanoid.urdf");
  sticky::game::SessionConfig cfg;
  cfg.scenario = sticky::scenarios::LoadScenario(std::string(STICKY_SOURCE_DIR) +
                                                 "/assets/scenarios/circle.toml");
  sticky::game::Session session(model, cfg);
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
    ImGui::Render();
    EXPECT_FALSE(req.reset || req.resume || req.view_changed || req.reset_camera) << frame;
    ASSERT_NE(ImGui::GetDrawData(), nullptr);
    // auto-sized windows show from the second frame (the first one measures them)
    if (frame > 0) {
      EXPECT_GT(ImGui::GetDrawData()->TotalVtxCount, 100) << "the panels drew";
    }
  }
  for (const char* name : {"Simulation", "View", "Help"})
    EXPECT_NE(ImGui::FindWindowByName(name), nullptr) << name;
  EXPECT_FALSE(clock.Paused());
  EXPECT_EQ(clock.Speed(), 1.0);
  EXPECT_TRUE(state.show_help);
}

}  // namespace
