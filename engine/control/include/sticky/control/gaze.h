// Pointing the head and the eyes at a point: the neck turns a fixed share of the angle, the
// eyes the rest, each from where it actually is (as real eyes compensate a lagging head).
#pragma once

#include <Eigen/Core>

#include "sticky/robot/kinematics.h"
#include "sticky/robot/robot_model.h"

namespace sticky::control {

/// A pan-tilt pair: the pan joint, then the tilt joint, with the link they turn looking
/// along its +z at zero angles (the URDF's convention: link frames parallel to the robot
/// frame at zero, forward +z).
struct PanTilt {
  int pan_dof = -1, tilt_dof = -1;
  int pan_link = -1, tilt_link = -1;
};

/// Angles (pan, tilt) that turn the pair's +z toward p_W from the pair's base as the frames
/// place it. Exact for orthogonal axes meeting at the tilt joint (the robot's neck and eyes).
Eigen::Vector2d PointAt(const robot::RobotModel& model, const robot::LinkFrames& X_WL,
                        const PanTilt& pair, const Eigen::Vector3d& p_W);

/// The robot's neck and eyes, found by their joint names (neck_pan, neck_tilt, l_eye_pan,
/// l_eye_tilt, r_eye_pan, r_eye_tilt); throws robot::RobotModelError when one is missing.
class Gaze {
 public:
  explicit Gaze(const robot::RobotModel& model);
  /// Joint targets for the gaze joints in q_target (other entries untouched): the neck
  /// head_share of the way toward p_W, the eyes the rest from the head as X_WL has it; all
  /// within the joints' limits minus a small margin.
  void Targets(const robot::LinkFrames& X_WL, const Eigen::Vector3d& p_W, double head_share,
               Eigen::VectorXd* q_target) const;
  const PanTilt& Neck() const { return neck_; }
  const PanTilt& LeftEye() const { return eyes_[0]; }
  const PanTilt& RightEye() const { return eyes_[1]; }
  /// True when dof k is a neck or eye joint.
  bool IsGazeDof(int k) const;

 private:
  double Clamp(int dof, double q) const;
  const robot::RobotModel& model_;
  PanTilt neck_;
  PanTilt eyes_[2];
};

}  // namespace sticky::control
