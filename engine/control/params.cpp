#include "sticky/control/params.h"

#include <cmath>

#include "sticky/learning/param_fields.h"

namespace sticky::control {
namespace {

using Field = learning::ParamField<ControlParams>;
namespace pf = learning::param_fields;

const std::vector<Field>& Fields() {
  using P = ControlParams;
  static const std::vector<Field> fields = {
      {"stiffness", "real", 0, 2000, true, "hand impedance K, N/m", &P::stiffness},
      {"damping", "real", 0, 200, false, "hand impedance D, N s/m", &P::damping},
      {"integral_gain", "real", 0, 5000, false,
       "integral action on the sideways error to the suggestion, N/(m s)", &P::integral_gain},
      {"integral_leak", "real", 0.01, 100, false, "the integral's forgetting time, s",
       &P::integral_leak},
      {"integral_max", "real", 0, 50, false, "the most the integral pushes, N", &P::integral_max},
      {"palm_stiffness", "real", 0, 200, false, "palm normal toward forward, N m/rad",
       &P::palm_stiffness},
      {"palm_damping", "real", 0, 5, false, "palm angular damping, N m s/rad", &P::palm_damping},
      {"posture_stiffness", "real", 0, 100, false, "null-space pull to the rest posture, N m/rad",
       &P::posture_stiffness},
      {"posture_damping", "real", 0, 5, false, "null-space joint damping, N m s/rad",
       &P::posture_damping},
      {"limit_stiffness", "real", 0, 500, false, "springs near the joint limits, N m/rad",
       &P::limit_stiffness},
      {"decouple", "bool", 0, 1, false,
       "orientation, posture and limit torques in the hand's dynamically consistent null space",
       nullptr, nullptr, &P::decouple},
      {"limit_zone", "real", 0, 0.5, false, "width of the limit springs' zone, rad",
       &P::limit_zone},
      {"palm_yaw", "real", -1.6, 1.6, false, "palm normal (forward) yaw, + to the left, rad",
       &P::palm_yaw},
      {"palm_pitch", "real", -1.0, 1.0, false, "palm normal (forward) pitch, + up, rad",
       &P::palm_pitch},
      {"max_reach", "real", 0.1, 1.0, false, "targets kept this near the shoulder, m",
       &P::max_reach},
      {"offset", "real", 0, 0.2, false, "the hand aims this far forward of the suggestion, m",
       &P::offset},
      {"offset_ramp", "real", 0, 10, false, "s for the offset to grow in after a (re)start",
       &P::offset_ramp},
      {"shift_threshold", "real", 0.001, 0.5, false,
       "displacement from the suggested point that translates the knots, m", &P::shift_threshold},
      {"shift_decay", "real", 0, 1, false, "smoothing vector decay per control cycle",
       &P::shift_decay},
      {"press_tau", "real", 0, 60, false,
       "s, low-pass of the press the target is set for (0: the paper's fixed offset)",
       &P::press_tau},
      {"press_min", "real", 0, 30, false, "N, the lightest press adopted while the robot leads",
       &P::press_min},
      {"press_max", "real", 0, 30, false, "N, the firmest press adopted while the robot leads",
       &P::press_max},
      {"depth_max", "real", 0, 0.2, false,
       "m, while the partner leads the press stays within K x this of K x offset", &P::depth_max},
      {"lead_error", "real", 0.0005, 0.1, false,
       "m, sideways tracking error beyond which the partner moves the hand", &P::lead_error},
      {"lead_rise", "real", 0.01, 60, false, "s, how fast the partner's lead is taken up",
       &P::lead_rise},
      {"lead_fall", "real", 0.01, 600, false, "s, how fast it fades once the hand follows",
       &P::lead_fall},
      {"press_step", "real", 0, 30, false,
       "N, a change of the press that says an agreeing partner stopped leading", &P::press_step},
      {"own_share", "real", 0, 1, false,
       "while the robot leads, the share of its suggestion in what the learner sees sideways",
       &P::own_share},
      {"lead_stiffness", "real", 1, 2000, false,
       "N/m along the normal while the robot leads with the depth kept", &P::lead_stiffness},

      {"chase_outward", "bool", 0, 1, false,
       "outward displacements translate the knots too (the paper; chases a lost partner)", nullptr,
       nullptr, &P::chase_outward},
      {"learn_rate", "real", 1, 100, false, "learner rate, Hz (it sees each period's mean)",
       &P::learn_rate},
      {"horizon", "int", 2, 50, false, "knots predicted ahead at each learner step", nullptr,
       &P::horizon},
      {"gaze_head_share", "real", 0, 1, false, "share of the gaze angle turned by the neck",
       &P::gaze_head_share},
      {"saccade_dwell", "real", 0, 5, false, "s looking at the partner's face after a shift",
       &P::saccade_dwell},
      {"neck_kp", "real", 0, 500, false, "neck PD stiffness, N m/rad", &P::neck_kp},
      {"neck_kd", "real", 0, 50, false, "neck PD damping, N m s/rad", &P::neck_kd},
      {"eye_kp", "real", 0, 10, false, "eye PD stiffness, N m/rad", &P::eye_kp},
      {"eye_kd", "real", 0, 1, false, "eye PD damping, N m s/rad", &P::eye_kd},
      {"safety", "bool", 0, 1, false, "the four safety limits freeze the robot", nullptr, nullptr,
       &P::safety},
      {"max_joint_error", "real", 0, 10, true, "safety: arm joint target to actual, rad",
       &P::max_joint_error},
      {"max_hand_error", "real", 0, 2, true, "safety: hand target to actual, m",
       &P::max_hand_error},
      {"max_joint_speed", "real", 0, 100, true, "safety: arm joint speed, rad/s",
       &P::max_joint_speed},
      {"max_hand_speed", "real", 0, 20, true, "safety: hand speed, m/s", &P::max_hand_speed},
      {"lost_detection", "bool", 0, 1, false, "stop chasing a hand that nobody pushes", nullptr,
       nullptr, &P::lost_detection},
      {"lost_push", "real", 0, 50, false, "push (from the offset) below which nobody pushes, N",
       &P::lost_push},
      {"weak_push", "real", 0, 50, false,
       "the suggestion where the push fell below this is held when the partner is lost, N",
       &P::weak_push},
      {"lost_seconds", "real", 0, 10, true, "s without a push before the partner is lost",
       &P::lost_seconds},
      {"resume_push", "real", 0, 50, true,
       "push back on the held hand (as resume_push / K) that takes the game up again, N",
       &P::resume_push},
      {"resume_seconds", "real", 0, 10, false, "s the push must last to resume",
       &P::resume_seconds},
  };
  return fields;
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
