#include "sticky/control/params.h"

#include <cmath>

namespace sticky::control {
namespace {

using Field = core::ParamField<ControlParams>;
namespace pf = core::param_table;

const std::vector<Field>& Fields() {
  return ControlFields();
}

}  // namespace

Eigen::Vector3d ControlParams::Forward() const {
  return {std::sin(palm_yaw) * std::cos(palm_pitch), std::sin(palm_pitch),
          std::cos(palm_yaw) * std::cos(palm_pitch)};
}

void ControlParams::Set(std::string_view name, std::string_view value) {
  const Field* f = pf::Find(Fields(), name);
  if (!f) throw ParamError("unknown parameter '" + std::string(name) + "'");
  pf::Set(*f, *this, value);
}

std::string ControlParams::Get(std::string_view name) const {
  const Field* f = pf::Find(Fields(), name);
  if (!f) throw ParamError("unknown parameter '" + std::string(name) + "'");
  return pf::Get(*f, *this);
}

void ControlParams::Validate() const {
  pf::Validate(Fields(), *this);
  if (press_min > press_max)
    throw ParamError("parameter press_min = " + Get("press_min") +
                     " must not exceed press_max = " + Get("press_max"));
  if (resume_push <= lost_push)
    throw ParamError("parameter resume_push = " + Get("resume_push") +
                     " must exceed lost_push = " + Get("lost_push"));
}

const std::vector<ParamInfo>& ControlParamTable() {
  static const std::vector<ParamInfo> table = [] {
    std::vector<ParamInfo> t;
    pf::AppendInfo(Fields(), &t);
    return t;
  }();
  return table;
}

bool IsControlParam(std::string_view name) {
  return pf::Find(Fields(), name) != nullptr;
}

}  // namespace sticky::control
