// The arm posture the robot and sim tests start from: upper arm forward and out, elbow bent, palm
// turned forward (the sticky-hands posture), on top of whatever the other joints hold.
#pragma once

#include <Eigen/Core>

#include "sticky/robot/robot_model.h"

namespace sticky::testing {

inline Eigen::VectorXd ArmForward(const robot::RobotModel& m, Eigen::VectorXd q) {
  q(m.DofIndex("l_shoulder_flex")) = 0.6;
  q(m.DofIndex("l_shoulder_abd")) = 0.3;
  q(m.DofIndex("l_humeral_rot")) = 0.2;
  q(m.DofIndex("l_elbow")) = 1.6;
  q(m.DofIndex("l_wrist_rot")) = 0.3;
  q(m.DofIndex("l_wrist_flex")) = -0.8;
  q(m.DofIndex("l_wrist_dev")) = 0.0;
  return q;
}

}  // namespace sticky::testing
