// The orbit camera: what the presets show where, orbit, pan and zoom, projection in and out
// of perspective, and the view matrix being a rigid transform.
#include "sticky/scene/camera.h"

#include <cmath>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eigen_matchers.h"

namespace sticky::scene {
namespace {

using sticky::testing::IsNear;

constexpr double kHalfPi = 1.57079632679489661923;
constexpr int kW = 800, kH = 600;

Eigen::Vector3d Px(const Camera& c, const Eigen::Vector3d& p_W) {
  Eigen::Vector3d px;
  EXPECT_TRUE(c.Project(p_W, kW, kH, &px));
  return px;
}

std::vector<Camera> AllPresets() {
  std::vector<Camera> out;
  for (ViewPreset v :
       {ViewPreset::kFront, ViewPreset::kSide, ViewPreset::kTop, ViewPreset::kThreeQuarter}) {
    out.push_back(Camera::Preset(v));
    out.back().orthographic = false;
    out.push_back(Camera::Preset(v));
    out.back().orthographic = true;
  }
  return out;
}

TEST(Camera, NamesRoundTrip) {
  for (ViewPreset v :
       {ViewPreset::kFront, ViewPreset::kSide, ViewPreset::kTop, ViewPreset::kThreeQuarter})
    EXPECT_EQ(ParseView(ViewName(v)), v);
  EXPECT_FALSE(ParseView("back").has_value());
}

TEST(Camera, TheTargetProjectsToTheCentre) {
  for (const Camera& c : AllPresets()) {
    const Eigen::Vector3d px = Px(c, c.target);
    EXPECT_NEAR(px.x(), 0.5 * kW, 1e-3);
    EXPECT_NEAR(px.y(), 0.5 * kH, 1e-3);
    EXPECT_GT(px.z(), 0.0);
    EXPECT_LT(px.z(), 1.0);
  }
}

TEST(Camera, PresetsFaceTheWayTheySay) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX() * 0.1, y = Eigen::Vector3d::UnitY() * 0.1,
                        z = Eigen::Vector3d::UnitZ() * 0.1;
  const Camera front = Camera::Preset(ViewPreset::kFront);
  EXPECT_GT(Px(front, front.target + x).x(), 0.5 * kW + 10);  // the robot's left on the right
  EXPECT_LT(Px(front, front.target + y).y(), 0.5 * kH - 10);  // up is up
  const Camera side = Camera::Preset(ViewPreset::kSide);
  EXPECT_LT(Px(side, side.target + z).x(), 0.5 * kW - 10);  // forward to the left
  EXPECT_LT(Px(side, side.target + y).y(), 0.5 * kH - 10);
  const Camera top = Camera::Preset(ViewPreset::kTop);
  EXPECT_LT(Px(top, top.target + z).y(), 0.5 * kH - 10);  // forward up the image
  EXPECT_LT(Px(top, top.target + x).x(), 0.5 * kW - 10);  // the robot's left on the left
  EXPECT_GT(top.Eye().y(), top.target.y() + 0.9 * top.distance);
  // three-quarter: from the front-left and above, the robot's left still to the right, up up
  const Camera tq = Camera::Preset(ViewPreset::kThreeQuarter);
  const Eigen::Vector3d eye = tq.Eye() - tq.target;
  EXPECT_GT(eye.x(), 0.0);
  EXPECT_GT(eye.y(), 0.0);
  EXPECT_GT(eye.z(), 0.0);      // in front of the robot
  EXPECT_GT(eye.x(), eye.z());  // more from its left than from the front
  EXPECT_GT(Px(tq, tq.target + x).x(), 0.5 * kW + 5);
  EXPECT_LT(Px(tq, tq.target + y).y(), 0.5 * kH - 10);
  // a point nearer the eye is nearer in depth
  EXPECT_LT(Px(tq, tq.target + 0.1 * eye.normalized()).z(), Px(tq, tq.target).z());
}

TEST(Camera, OrbitClampsThePitchAndWrapsTheYaw) {
  Camera c;
  c.Orbit(0.0, 10.0);
  EXPECT_DOUBLE_EQ(c.pitch, kHalfPi);
  // straight down still has a well-defined up and projects the target to the centre
  EXPECT_NEAR(c.Up().norm(), 1.0, 1e-12);
  EXPECT_NEAR(Px(c, c.target).x(), 0.5 * kW, 1e-3);
  c.Orbit(0.0, -20.0);
  EXPECT_DOUBLE_EQ(c.pitch, -kHalfPi);
  c.Orbit(0.0, kHalfPi + 0.25);
  EXPECT_NEAR(c.pitch, 0.25, 1e-12);
  for (int k = 0; k < 10; ++k) c.Orbit(1.0, 0.0);
  EXPECT_LE(std::abs(c.yaw), 2.0 * kHalfPi + 1e-12);
  EXPECT_NEAR(std::remainder(c.yaw - 10.0, 4.0 * kHalfPi), 0.0, 1e-9);
  // the distance to the target does not change while orbiting
  EXPECT_NEAR((c.Eye() - c.target).norm(), c.distance, 1e-12);
}

TEST(Camera, PanMovesTheSceneWithThePointer) {
  for (Camera c : AllPresets()) {
    for (const Eigen::Vector2d& drag :
         {Eigen::Vector2d(40, 0), Eigen::Vector2d(0, -25), Eigen::Vector2d(-60, 30)}) {
      const Eigen::Vector3d p = c.target;
      const Eigen::Vector3d before = Px(c, p);
      c.Pan(drag.x(), drag.y(), kH);
      const Eigen::Vector3d after = Px(c, p);
      EXPECT_NEAR(after.x() - before.x(), drag.x(), 1.0);
      EXPECT_NEAR(after.y() - before.y(), drag.y(), 1.0);
    }
  }
  Camera c;
  const Eigen::Vector3d t = c.target;
  c.Pan(10, 10, 0);  // no viewport: nothing
  EXPECT_EQ(c.target, t);
}

TEST(Camera, ZoomClamps) {
  Camera c;
  c.Zoom(0.5);
  EXPECT_NEAR(c.distance, 0.8, 1e-12);
  c.Zoom(1e-9);
  EXPECT_DOUBLE_EQ(c.distance, 0.05);
  c.Zoom(1e12);
  EXPECT_DOUBLE_EQ(c.distance, 20.0);
  c.Zoom(0.0);
  c.Zoom(-2.0);
  c.Zoom(std::nan(""));
  EXPECT_DOUBLE_EQ(c.distance, 20.0);
  Camera o;
  o.orthographic = true;
  const double d = o.distance;
  o.Zoom(1e-9);
  EXPECT_DOUBLE_EQ(o.ortho_height, 0.05);
  EXPECT_DOUBLE_EQ(o.distance, d);  // orthographic zoom scales what is shown, not the distance
  o.Zoom(1e12);
  EXPECT_DOUBLE_EQ(o.ortho_height, 20.0);
}

TEST(Camera, ProjectRefusesPointsBehindTheEye) {
  for (ViewPreset v : {ViewPreset::kFront, ViewPreset::kThreeQuarter, ViewPreset::kTop}) {
    const Camera c = Camera::Preset(v);
    const Eigen::Vector3d behind = c.Eye() + (c.Eye() - c.target);
    Eigen::Vector3d px;
    EXPECT_FALSE(c.Project(behind, kW, kH, &px));
    EXPECT_FALSE(c.Project(c.target, 0, kH, &px));
  }
}

TEST(Camera, ViewIsARigidTransform) {
  for (const Camera& c : AllPresets()) {
    const Eigen::Matrix4d V = c.View().cast<double>();
    const Eigen::Matrix3d R = V.topLeftCorner<3, 3>();
    EXPECT_THAT(R * R.transpose(), IsNear(Eigen::Matrix3d::Identity(), 1e-5));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-5);
    EXPECT_EQ(V.row(3), Eigen::RowVector4d(0, 0, 0, 1));
    // the eye at the origin, the target straight ahead (-z) at the distance
    EXPECT_LT((V * c.Eye().homogeneous()).head<3>().norm(), 1e-5);
    const Eigen::Vector3d t = (V * c.target.homogeneous()).head<3>();
    EXPECT_THAT(t, IsNear(Eigen::Vector3d(0, 0, -c.distance), 1e-5));
  }
}

TEST(Camera, OrthographicShowsItsHeightAtAnyDepth) {
  Camera c = Camera::Preset(ViewPreset::kFront);
  c.orthographic = true;
  c.ortho_height = 0.8;
  // a quarter of the height above the target: a quarter of the image up
  const Eigen::Vector3d up = c.target + Eigen::Vector3d(0, 0.2, 0);
  EXPECT_NEAR(Px(c, up).y(), 0.25 * kH, 1e-3);
  // a point's image does not depend on its depth, only its window depth does
  const Eigen::Vector3d side = c.target + Eigen::Vector3d(0.1, 0, 0);
  const Eigen::Vector3d nearer = side + Eigen::Vector3d(0, 0, 0.5);
  EXPECT_NEAR(Px(c, side).x(), Px(c, nearer).x(), 1e-3);
  EXPECT_LT(Px(c, nearer).z(), Px(c, side).z());
  // the aspect widens what is shown, not the scale: 0.1 m is 0.1 / 0.8 of the height
  EXPECT_NEAR(Px(c, side).x() - 0.5 * kW, 0.1 / 0.8 * kH, 1e-3);
  // in perspective the nearer point lies farther from the centre
  c.orthographic = false;
  EXPECT_GT(Px(c, nearer).x(), Px(c, side).x());
}

// a pixel's ray runs through every point that projects to that pixel (the mouse picks what
// is drawn under it), in perspective and orthographic, at the presets and a turned camera
TEST(Camera, ARaysPointsProjectToItsPixel) {
  for (bool ortho : {false, true}) {
    for (ViewPreset v :
         {ViewPreset::kFront, ViewPreset::kSide, ViewPreset::kTop, ViewPreset::kThreeQuarter}) {
      Camera c = Camera::Preset(v);
      c.orthographic = ortho;
      c.Orbit(0.3, -0.2);
      for (const Eigen::Vector2d& px :
           {Eigen::Vector2d(400, 300), Eigen::Vector2d(13, 590), Eigen::Vector2d(790.5, 40.25)}) {
        Eigen::Vector3d o, d;
        ASSERT_TRUE(c.Ray(px.x(), px.y(), kW, kH, &o, &d));
        EXPECT_NEAR(d.norm(), 1.0, 1e-12);
        for (double s : {0.1, 1.0, 3.0}) {
          Eigen::Vector3d q;
          ASSERT_TRUE(c.Project(o + s * d, kW, kH, &q));
          EXPECT_NEAR(q.x(), px.x(), 1e-3) << ViewName(v) << (ortho ? " ortho" : "");
          EXPECT_NEAR(q.y(), px.y(), 1e-3) << ViewName(v) << (ortho ? " ortho" : "");
        }
        // it goes away from the eye: the depth grows along it
        Eigen::Vector3d q1, q2;
        c.Project(o + 0.5 * d, kW, kH, &q1);
        c.Project(o + 2.0 * d, kW, kH, &q2);
        EXPECT_LT(q1.z(), q2.z());
      }
    }
  }
  // the centre pixel's ray passes through the target
  const Camera c = Camera::Preset(ViewPreset::kThreeQuarter);
  Eigen::Vector3d o, d;
  ASSERT_TRUE(c.Ray(kW / 2.0, kH / 2.0, kW, kH, &o, &d));
  const Eigen::Vector3d to = c.target - o;
  EXPECT_LT((to - d * d.dot(to)).norm(), 1e-6);
  EXPECT_FALSE(c.Ray(1, 1, 0, kH, &o, &d));
  EXPECT_FALSE(c.Ray(std::nan(""), 1, kW, kH, &o, &d));
}

}  // namespace
}  // namespace sticky::scene
