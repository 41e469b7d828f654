// The window's bindings: keys to actions (none while ImGui has the keyboard), drags to the
// camera (none while ImGui has the mouse).
#include "sticky/gui/input.h"

#include <cmath>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eigen_matchers.h"

namespace {

using sticky::testing::IsNear;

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
  EXPECT_EQ(KeyAction(GLFW_KEY_F11), Action::kFullScreen);
  EXPECT_EQ(KeyAction(GLFW_KEY_TAB), Action::kTogglePanels);
}

TEST(Input, KeysActOnlyOverTheSceneAndNotWhileImGuiHasTheKeyboard) {
  const std::vector<int> keys = {GLFW_KEY_SPACE, GLFW_KEY_Q, GLFW_KEY_R};
  EXPECT_EQ(KeyActions(keys, false, true),
            (std::vector<Action>{Action::kTogglePause, Action::kReset}));
  EXPECT_TRUE(KeyActions(keys, true, true).empty());
  // the pointer over a panel or out of the window: stray typing does nothing
  EXPECT_TRUE(KeyActions(keys, false, false).empty());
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
  EXPECT_THAT(cam.Camera().target, IsNear(start.target, 1e-13));
  cam.SetView(ViewPreset::kTop);
  EXPECT_EQ(cam.Preset(), ViewPreset::kTop);
  EXPECT_EQ(cam.Camera().pitch, Camera::Preset(ViewPreset::kTop).pitch);
}

}  // namespace

namespace {

using sticky::gui::HandGrab;

// a camera's ray toward a point from an eye
void RayTo(const Eigen::Vector3d& eye, const Eigen::Vector3d& p, Eigen::Vector3d* o,
           Eigen::Vector3d* d) {
  *o = eye;
  *d = (p - eye).normalized();
}

TEST(HandGrab, PicksTheHandWithinItsMargin) {
  const Eigen::Vector3d c(0.2, 0.3, 0.35), eye(0.5, 0.6, 1.5);
  Eigen::Vector3d o, d;
  RayTo(eye, c, &o, &d);
  const double s = HandGrab::Hit(o, d, c, 0.04);
  EXPECT_NEAR(s, (c - eye).norm() - 0.04 - HandGrab::kPickMargin, 1e-9);
  // a ray passing 5 cm beside the centre misses a 4 cm hand (margin 1.5 cm); 5 cm does not
  const Eigen::Vector3d side = d.cross(Eigen::Vector3d::UnitY()).normalized();
  RayTo(eye, c + 0.06 * side, &o, &d);
  EXPECT_LT(HandGrab::Hit(o, d, c, 0.04), 0.0);
  RayTo(eye, c + 0.05 * side, &o, &d);
  EXPECT_GT(HandGrab::Hit(o, d, c, 0.04), 0.0);
  // behind the eye: no hit
  EXPECT_LT(HandGrab::Hit(o, -d, c, 0.04), 0.0);
}

TEST(HandGrab, TheHandFollowsThePointerOnItsPlane) {
  const Eigen::Vector3d c(0.2, 0.3, 0.35), eye(0.6, 0.5, 1.4), forward = Eigen::Vector3d::UnitZ();
  HandGrab g;
  EXPECT_FALSE(g.Active());
  Eigen::Vector3d o, d, out;
  EXPECT_FALSE(g.Target(eye, Eigen::Vector3d(0, 0, -1), &out)) << "nothing held";
  // grabbed 2 cm off its centre: the same ray leaves the hand where it is (no jump)
  RayTo(eye, c + Eigen::Vector3d(0.02, 0.01, 0), &o, &d);
  ASSERT_TRUE(g.Begin(o, d, c, forward));
  EXPECT_TRUE(g.Active());
  ASSERT_TRUE(g.Target(o, d, &out));
  EXPECT_THAT(out, IsNear(c, 1e-9));
  // the pointer 10 cm left on the plane: the hand 10 cm left, at the same depth
  RayTo(eye, c + Eigen::Vector3d(0.12, 0.01, 0), &o, &d);
  ASSERT_TRUE(g.Target(o, d, &out));
  EXPECT_THAT(out, IsNear(c + Eigen::Vector3d(0.10, 0, 0), 1e-9));
  // two clicks into the scene: the plane (and the hand) 2 cm back along -normal
  g.Nudge(2);
  EXPECT_NEAR(g.Depth(), 0.02, 1e-12);
  ASSERT_TRUE(g.Target(o, d, &out));
  EXPECT_NEAR(out.z(), c.z() - 0.02, 1e-9);
  // the depth is bounded either way
  g.Nudge(100);
  EXPECT_NEAR(g.Depth(), HandGrab::kMaxDepth, 1e-12);
  g.Nudge(-1000);
  EXPECT_NEAR(g.Depth(), -HandGrab::kMaxDepth, 1e-12);
  g.Nudge(std::nan(""));
  EXPECT_NEAR(g.Depth(), -HandGrab::kMaxDepth, 1e-12);
  // a ray grazing the plane would throw the hand far: it stays within reach
  g.Nudge(1000);
  ASSERT_TRUE(g.Target(eye, Eigen::Vector3d(1, 0, -1e-3).normalized(), &out));
  EXPECT_THAT(out, IsNear(c - HandGrab::kMaxDepth * forward, HandGrab::kMaxReach + 1e-9));
  // along the plane or away from it: keep the last point
  EXPECT_FALSE(g.Target(eye, Eigen::Vector3d(1, 0, 0), &out));
  EXPECT_FALSE(g.Target(eye, Eigen::Vector3d(0, 0, 1), &out));
  g.End();
  EXPECT_FALSE(g.Active());
  // a ray along the plane takes nothing
  EXPECT_FALSE(g.Begin(Eigen::Vector3d(0, 0, 0.35), Eigen::Vector3d(1, 0, 0), c, forward));
  EXPECT_FALSE(g.Active());
}

// in every preset and an orbit, the plane faces the eye: the hand stays under the pointer
// (its grab offset kept) and a 41 px drag moves it what 41 px span at its depth (about 7 cm
// at the presets' 1.6 m), not 0.36 m as the palm's plane seen edge-on did
TEST(HandGrab, InEveryViewTheHandStaysUnderThePointer) {
  using sticky::scene::Camera;
  const Eigen::Vector3d c(0.18, 0.28, 0.34);
  const int w = 1280, h = 720;
  std::vector<Camera> views;
  for (const ViewPreset v :
       {ViewPreset::kFront, ViewPreset::kSide, ViewPreset::kTop, ViewPreset::kThreeQuarter})
    views.push_back(Camera::Preset(v));
  views.push_back(Camera::Preset(ViewPreset::kThreeQuarter));
  views.back().Orbit(0.9, 0.4);
  for (const Camera& cam : views) {
    Eigen::Vector3d px;
    ASSERT_TRUE(cam.Project(c, w, h, &px));
    Eigen::Vector3d o, d, out;
    // taken 6 px off its centre
    ASSERT_TRUE(cam.Ray(px.x() + 6, px.y() - 4, w, h, &o, &d));
    HandGrab g;
    ASSERT_TRUE(g.Begin(o, d, c, cam.Eye() - c));
    double most = 0;
    for (const auto& [dx, dy] : {std::pair{41.0, 0.0}, {0.0, 41.0}, {-29.0, 29.0}}) {
      ASSERT_TRUE(cam.Ray(px.x() + 6 + dx, px.y() - 4 + dy, w, h, &o, &d));
      ASSERT_TRUE(g.Target(o, d, &out));
      Eigen::Vector3d q;
      ASSERT_TRUE(cam.Project(out, w, h, &q));
      EXPECT_NEAR(q.x(), px.x() + dx, 0.5);
      EXPECT_NEAR(q.y(), px.y() + dy, 0.5);
      most = std::max(most, (out - c).norm());
    }
    const double per_px = 2.0 * (cam.Eye() - c).norm() * std::tan(cam.fov_y / 2) / h;
    EXPECT_LT(most, 1.05 * 41.0 * per_px) << "yaw " << cam.yaw << " pitch " << cam.pitch;
  }
}

TEST(Input, ViewKeysPickTheirPresets) {
  using sticky::gui::ViewOf;
  EXPECT_EQ(ViewOf(KeyAction(GLFW_KEY_1)), ViewPreset::kFront);
  EXPECT_EQ(ViewOf(KeyAction(GLFW_KEY_2)), ViewPreset::kSide);
  EXPECT_EQ(ViewOf(KeyAction(GLFW_KEY_3)), ViewPreset::kTop);
  EXPECT_EQ(ViewOf(KeyAction(GLFW_KEY_4)), ViewPreset::kThreeQuarter);
  EXPECT_FALSE(ViewOf(Action::kReset).has_value());
}

TEST(HandGrab, KeysSwitchThePartner) {
  EXPECT_EQ(sticky::gui::KeyAction(GLFW_KEY_L), sticky::gui::Action::kTogglePartnerLead);
  EXPECT_EQ(sticky::gui::KeyAction(GLFW_KEY_P), sticky::gui::Action::kPartnerToScript);
}

TEST(Input, TheWindowKeysHaveTheirActions) {
  EXPECT_EQ(KeyAction(GLFW_KEY_G), Action::kSelectHand);
  EXPECT_EQ(KeyAction(GLFW_KEY_ESCAPE), Action::kDeselect);
  EXPECT_EQ(KeyAction(GLFW_KEY_ENTER), Action::kResume);
  EXPECT_EQ(KeyAction(GLFW_KEY_KP_ENTER), Action::kResume);
  EXPECT_EQ(KeyAction(GLFW_KEY_TAB), Action::kTogglePanels);
  EXPECT_EQ(KeyAction(GLFW_KEY_F11), Action::kFullScreen);
  EXPECT_EQ(KeyAction(GLFW_KEY_F), Action::kFollowContact);
  for (const char* words : {"G ", "Enter", "Tab", "F11", "F  "})
    EXPECT_NE(BindingsHelp().find(words), std::string::npos) << words;
}

// the hand 20 px across at 0.1 m/s was missed, and the miss orbited: a press within
// kPickPixels of its disc takes it, and anywhere once it is selected
TEST(HandGrab, APressNearTheHandOrAnywhereOnceSelectedTakesIt) {
  const Camera cam = Camera::Preset(ViewPreset::kThreeQuarter);
  const Eigen::Vector3d c(0.18, 0.28, 0.34);
  Eigen::Vector2d disc;
  double r = 0;
  ASSERT_TRUE(ScreenDisc(cam, c, 0.04, 1280, 720, &disc, &r));
  // 4 cm at about 1.6 m, 720 px over 0.7 rad: about 24 px
  const double expected = 0.04 / ((cam.Eye() - c).norm() * 2 * std::tan(cam.fov_y / 2)) * 720;
  EXPECT_NEAR(r, expected, 0.1 * expected);
  const Eigen::Vector2d right(1, 0);
  EXPECT_TRUE(HandGrab::PressTakes(false, disc + (r + HandGrab::kPickPixels - 1) * right, disc, r));
  EXPECT_FALSE(
      HandGrab::PressTakes(false, disc + (r + HandGrab::kPickPixels + 1) * right, disc, r));
  EXPECT_TRUE(HandGrab::PressTakes(true, disc + 400 * right, disc, r));
  EXPECT_FALSE(HandGrab::PressTakes(false, Eigen::Vector2d(NAN, 0), disc, r));
  // behind the eye: no disc
  EXPECT_FALSE(
      ScreenDisc(cam, cam.Eye() + 2 * (cam.Eye() - cam.target), 0.04, 1280, 720, &disc, &r));

  // selected, a grab taken far from the hand keeps the hand where it is
  HandGrab g;
  g.Select(true);
  EXPECT_TRUE(g.Selected());
  Eigen::Vector3d px, o, d, out;
  ASSERT_TRUE(cam.Project(c, 1280, 720, &px));
  ASSERT_TRUE(cam.Ray(px.x() + 300, px.y() + 150, 1280, 720, &o, &d));
  ASSERT_TRUE(g.Begin(o, d, c, cam.Eye() - c));
  ASSERT_TRUE(g.Target(o, d, &out));
  EXPECT_THAT(out, IsNear(c, 1e-9));
  ASSERT_TRUE(cam.Ray(px.x() + 330, px.y() + 150, 1280, 720, &o, &d));
  ASSERT_TRUE(g.Target(o, d, &out));
  Eigen::Vector3d q;
  ASSERT_TRUE(cam.Project(out, 1280, 720, &q));
  // the same step in W as the pointer's hit 300 px away: a pixel off in perspective
  EXPECT_NEAR(q.x(), px.x() + 30, 2.0) << "the drag moves it, from where it was";
}

TEST(Input, TheFollowingCameraFramesBothHandsAndAPanEndsIt) {
  CameraControl cam(ViewPreset::kThreeQuarter);
  const Eigen::Vector3d palm(0.05, 0.30, 0.30), hand(0.09, 0.30, 0.33);
  cam.Follow(palm, hand, 1.0);
  EXPECT_EQ(cam.Camera().target, Camera::Preset(ViewPreset::kThreeQuarter).target)
      << "not following: nothing moves";
  cam.SetFollow(true);
  for (int i = 0; i < 300; ++i) cam.Follow(palm, hand, 1.0 / 60);  // 5 s
  EXPECT_THAT(cam.Camera().target, IsNear(0.5 * (palm + hand), 1e-4));
  // the hands and the margin fill kFollowFill of the height
  const double shown = 2 * cam.Camera().distance * std::tan(cam.Camera().fov_y / 2);
  EXPECT_NEAR(shown * CameraControl::kFollowFill, 0.05 + 2 * CameraControl::kFollowMargin, 1e-3);
  // after one time constant the camera has gone about 63% of the way
  CameraControl half(ViewPreset::kThreeQuarter);
  half.SetFollow(true);
  const Eigen::Vector3d t0 = half.Camera().target;
  half.Follow(palm, hand, CameraControl::kFollowTau);
  EXPECT_NEAR((half.Camera().target - t0).norm() / (0.5 * (palm + hand) - t0).norm(),
              1 - std::exp(-1.0), 1e-9);
  // the wheel scales the framing, a pan ends following
  PointerInput in;
  in.wheel = 2;
  cam.Apply(in);
  for (int i = 0; i < 300; ++i) cam.Follow(palm, hand, 1.0 / 60);
  EXPECT_NEAR(2 * cam.Camera().distance * std::tan(cam.Camera().fov_y / 2) / shown, 0.81, 1e-3);
  in = {};
  in.middle = true;
  in.dx = 30;
  cam.Apply(in);
  EXPECT_FALSE(cam.Following());
}

}  // namespace
