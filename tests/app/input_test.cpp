// The window's bindings: keys to actions (none while ImGui has the keyboard), drags to the
// camera (none while ImGui has the mouse).
#include "input.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <gtest/gtest.h>

namespace {

using namespace sticky::gui;
using sticky::scene::Camera;
using sticky::scene::ViewPreset;

TEST(Input, KeysMapToActions) {
  EXPECT_EQ(KeyAction(GLFW_KEY_SPACE), Action::kTogglePause);
  EXPECT_EQ(KeyAction(GLFW_KEY_N), Action::kStep);
  EXPECT_EQ(KeyAction(GLFW_KEY_R), Action::kReset);
  EXPECT_EQ(KeyAction(GLFW_KEY_1), Action::kViewFront);
  EXPECT_EQ(KeyAction(GLFW_KEY_4), Action::kViewThreeQuarter);
  EXPECT_EQ(KeyAction(GLFW_KEY_Q), Action::kNone);
  for (int k : BoundKeys()) EXPECT_NE(KeyAction(k), Action::kNone) << k;
}

TEST(Input, KeysDoNothingWhileImGuiHasTheKeyboard) {
  const std::vector<int> keys = {GLFW_KEY_SPACE, GLFW_KEY_Q, GLFW_KEY_R};
  EXPECT_EQ(KeyActions(keys, false), (std::vector<Action>{Action::kTogglePause, Action::kReset}));
  EXPECT_TRUE(KeyActions(keys, true).empty());
}

TEST(Input, DragsOrbitOrPan) {
  PointerInput in;
  EXPECT_EQ(DragFor(in), Drag::kNone);
  in.left = true;
  EXPECT_EQ(DragFor(in), Drag::kOrbit);
  in.left_taken = true;
  EXPECT_EQ(DragFor(in), Drag::kNone) << "a left drag on a grabbed object is not the camera's";
  in = {};
  in.right = true;
  EXPECT_EQ(DragFor(in), Drag::kOrbit);
  in.shift = true;
  EXPECT_EQ(DragFor(in), Drag::kPan);
  in = {};
  in.middle = true;
  EXPECT_EQ(DragFor(in), Drag::kPan);
}

TEST(Input, TheCameraFollowsTheMouseUnlessImGuiHasIt) {
  CameraControl cam(ViewPreset::kFront);
  const Camera start = cam.Camera();
  PointerInput in;
  in.left = true;
  in.dx = 100;
  in.imgui_wants_mouse = true;
  cam.Apply(in);
  EXPECT_EQ(cam.Camera().yaw, start.yaw) << "over a panel: nothing";
  in.imgui_wants_mouse = false;
  cam.Apply(in);
  EXPECT_NEAR(cam.Camera().yaw, start.yaw - 100 * CameraControl::kOrbitRadPerPx, 1e-12);
  // pan moves the target, not the angles
  in = {};
  in.middle = true;
  in.dy = 50;
  const Camera before = cam.Camera();
  cam.Apply(in);
  EXPECT_GT((cam.Camera().target - before.target).norm(), 1e-3);
  EXPECT_EQ(cam.Camera().yaw, before.yaw);
  // the wheel zooms in
  in = {};
  in.wheel = 2;
  cam.Apply(in);
  EXPECT_NEAR(cam.Camera().distance, before.distance * 0.81, 1e-9);
  // reset: the preset again
  cam.Reset();
  EXPECT_EQ(cam.Camera().yaw, start.yaw);
  EXPECT_EQ(cam.Camera().distance, start.distance);
  EXPECT_TRUE(cam.Camera().target.isApprox(start.target));
  cam.SetView(ViewPreset::kTop);
  EXPECT_EQ(cam.Preset(), ViewPreset::kTop);
  EXPECT_EQ(cam.Camera().pitch, Camera::Preset(ViewPreset::kTop).pitch);
}

}  // namespace
