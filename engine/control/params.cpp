#include "sticky/control/params.h"

#include <cmath>

namespace sticky::control {
namespace pt = core::param_table;

Eigen::Vector3d ControlParams::Forward() const {
  return {std::sin(palm_yaw) * std::cos(palm_pitch), std::sin(palm_pitch),
          std::cos(palm_yaw) * std::cos(palm_pitch)};
}

void ControlParams::Set(std::string_view name, std::string_view value) {
  pt::Set(pt::Named(ControlFields(), name), *this, value);
}

std::string ControlParams::Get(std::string_view name) const {
  return pt::Get(pt::Named(ControlFields(), name), *this);
}

void ControlParams::Validate() const {
  pt::Validate(ControlFields(), *this);
  if (press_min > press_max)
    throw ParamError("parameter press_min = " + Get("press_min") +
                     " must not exceed press_max = " + Get("press_max"));
  if (resume_push <= lost_push)
    throw ParamError("parameter resume_push = " + Get("resume_push") +
                     " must exceed lost_push = " + Get("lost_push"));
}

const std::vector<ParamInfo>& ControlParamTable() {
  static const std::vector<ParamInfo> table = pt::Info(ControlFields());
  return table;
}

bool IsControlParam(std::string_view name) {
  return pt::Find(ControlFields(), name) != nullptr;
}

}  // namespace sticky::control
