// The humanoid loaded once per test program (tests that link the robot's model).
#pragma once

#include "sticky/robot/robot_model.h"
#include "test_support.h"

namespace sticky::testing {

/// assets/robots/humanoid.urdf as a model, loaded on first use.
inline const robot::RobotModel& Humanoid() {
  static const robot::RobotModel model = robot::RobotModel::Load(HumanoidUrdf());
  return model;
}

}  // namespace sticky::testing
