// Gaze: the angles PointAt computes turn the head's and the eyes' +z onto the target (checked
// with forward kinematics); the neck turns its share of the way and the eyes the rest; targets
// beyond the joints' reach are clamped inside the limits.
#include "sticky/control/gaze.h"
#include "test_support.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

namespace sticky::control {
namespace {

const std::string kHumanoid = sticky::testing::HumanoidUrdf();

// the angle between link L's +z and the direction from its origin to p
double AimError(const robot::LinkFrames& X, int link, const Eigen::Vector3d& p) {
  const Eigen::Vector3d z = X[static_cast<size_t>(link)].linear().col(2);
  const Eigen::Vector3d d = (p - X[static_cast<size_t>(link)].translation()).normalized();
  return std::atan2(z.cross(d).norm(), z.dot(d));  // accurate near zero, unlike acos
}

class GazeTest : public ::testing::Test {
 protected:
  GazeTest() : model_(robot::RobotModel::Load(kHumanoid)), kin_(model_), gaze_(model_) {}
  robot::RobotModel model_;
  robot::Kinematics kin_;
  Gaze gaze_;
};

TEST_F(GazeTest, PointAtAimsThePairExactly) {
  // points in front of the robot, within the neck's and eyes' ranges
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.18, 0.28, 0.40), Eigen::Vector3d(-0.1, 0.8, 0.7),
        Eigen::Vector3d(0.05, 0.55, 0.80), Eigen::Vector3d(0.3, 0.2, 0.3)}) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model_.NumDofs());
    robot::LinkFrames X = kin_.Forward(q);
    const Eigen::Vector2d a = PointAt(model_, X, gaze_.Neck(), p);
    q(gaze_.Neck().pan_dof) = a.x();
    q(gaze_.Neck().tilt_dof) = a.y();
    X = kin_.Forward(q);
    EXPECT_LT(AimError(X, gaze_.Neck().tilt_link, p), 1e-9) << p.transpose();
    for (const PanTilt& e : {gaze_.LeftEye(), gaze_.RightEye()}) {
      const Eigen::Vector2d b = PointAt(model_, X, e, p);
      Eigen::VectorXd qe = q;
      qe(e.pan_dof) = b.x();
      qe(e.tilt_dof) = b.y();
      EXPECT_LT(AimError(kin_.Forward(qe), e.tilt_link, p), 1e-9) << p.transpose();
    }
  }
}

TEST_F(GazeTest, TheNeckTurnsItsShareAndTheEyesTheRest) {
  // the hand, to the left and below the eyes: within the eyes' range for every share
  const Eigen::Vector3d p(0.10, 0.55, 0.55);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model_.NumDofs());
  const Eigen::Vector2d full = PointAt(model_, kin_.Forward(q), gaze_.Neck(), p);
  for (double share : {0.0, 0.5, 1.0}) {
    Eigen::VectorXd target = q;
    // the neck's targets from the current (zero) posture
    gaze_.Targets(kin_.Forward(q), p, share, &target);
    EXPECT_NEAR(target(gaze_.Neck().pan_dof), share * full.x(), 1e-12);
    EXPECT_NEAR(target(gaze_.Neck().tilt_dof), share * full.y(), 1e-12);
    // with the head where the neck's targets put it, the eyes' targets aim them at p
    Eigen::VectorXd head = q;
    head(gaze_.Neck().pan_dof) = target(gaze_.Neck().pan_dof);
    head(gaze_.Neck().tilt_dof) = target(gaze_.Neck().tilt_dof);
    Eigen::VectorXd eyes = head;
    gaze_.Targets(kin_.Forward(head), p, share, &eyes);
    eyes(gaze_.Neck().pan_dof) = head(gaze_.Neck().pan_dof);
    eyes(gaze_.Neck().tilt_dof) = head(gaze_.Neck().tilt_dof);
    const robot::LinkFrames X = kin_.Forward(eyes);
    EXPECT_LT(AimError(X, gaze_.LeftEye().tilt_link, p), 1e-9) << share;
    EXPECT_LT(AimError(X, gaze_.RightEye().tilt_link, p), 1e-9) << share;
  }
}

TEST_F(GazeTest, TargetsOutOfReachAreClampedInsideTheLimits) {
  // straight behind and far below: beyond every joint's range
  const Eigen::Vector3d p(0.0, -2.0, -1.0);
  Eigen::VectorXd target = Eigen::VectorXd::Zero(model_.NumDofs());
  gaze_.Targets(kin_.Forward(target), p, 0.5, &target);
  for (int k = 0; k < model_.NumDofs(); ++k) {
    if (!gaze_.IsGazeDof(k)) {
      EXPECT_EQ(target(k), 0.0);
      continue;
    }
    const robot::Link& l = model_.DofLink(k);
    EXPECT_GT(target(k), l.lower) << l.joint;
    EXPECT_LT(target(k), l.upper) << l.joint;
  }
  EXPECT_EQ(
      std::count_if(model_.Links().begin(), model_.Links().end(),
                    [&](const robot::Link& l) { return l.dof >= 0 && gaze_.IsGazeDof(l.dof); }),
      6);
}

}  // namespace
}  // namespace sticky::control
