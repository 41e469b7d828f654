// Motor controller parameters (the paper's section 1.2), every one settable by name like the
// learner's: `--set offset=0.04`, the scenario files' [set] tables, the app's panels.
//
// Units: metres, seconds, newtons, radians. The controller runs at the world's rate, the
// learner at learn_rate on the hand positions averaged over each learner period.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "sticky/core/error.h"
#include "sticky/core/param_table.h"

namespace sticky::control {

using core::ParamError;
using core::ParamInfo;

/// Each field's meaning, unit and range: its row in ControlFields() below.
struct ControlParams {
  // the hand's Cartesian impedance; decoupled from the null space, the hand needs its own
  // damping or it rings past its target when a partner lets go
  // (SessionTest.APartnerThatLetsGoIsNotChasedAndTheGameResumes)
  double stiffness = 100.0;
  double damping = 15.0;
  double integral_gain = 200.0;
  double integral_leak = 2.0;
  double integral_max = 3.0;
  // the palm's orientation, the posture and the joint limits, in the null space; a stiffer
  // posture pull holds the hand a static force off in contact, which the learner carries away
  double palm_stiffness = 20.0;
  double palm_damping = 0.1;
  double posture_stiffness = 1.0;
  double posture_damping = 0.3;
  double limit_stiffness = 20.0;
  double limit_zone = 0.12;
  bool decouple = true;
  // forward = (sin yaw cos pitch, sin pitch, cos yaw cos pitch), toward the partner; turned in
  // toward the midline, where the wrist's limits leave room all over the circle
  double palm_yaw = -0.7;
  double palm_pitch = 0.0;
  double max_reach = 0.50;
  // the paper's compliance by position offset
  double offset = 0.05;
  double offset_ramp = 0.5;
  double shift_threshold = 0.02;
  double shift_decay = 0.99;
  // the contact along the palm's normal (docs/game.md: the press and the lead)
  double press_tau = 1.5;
  double press_min = 1.5;
  double press_max = 12.0;
  double depth_max = 0.015;
  double lead_error = 0.004;
  double lead_rise = 0.3;
  double lead_fall = 4.0;
  double press_step = 0.4;
  double own_share = 0.3;
  double lead_stiffness = 200.0;
  // the paper chases a partner that let go until the arm runs out; off by default
  // (PartnerZooTest.AFollowerWhoLetsGoWhileTheRobotLeadsIsNotChased)
  bool chase_outward = false;
  // the learner loop
  double learn_rate = 10.0;
  int horizon = 3;
  // gaze
  double gaze_head_share = 0.5;
  double saccade_dwell = 0.4;
  double neck_kp = 30.0;
  double neck_kd = 2.0;
  double eye_kp = 0.4;
  double eye_kd = 0.025;
  // the four safety limits of the paper; a violation freezes the robot
  bool safety = true;
  double max_joint_error = 0.5;
  double max_hand_error = 0.15;
  double max_joint_speed = 2.5;
  double max_hand_speed = 0.6;
  // losing the partner; lost_push and weak_push are for the press K x offset and scale with
  // the press the target is set for
  bool lost_detection = true;
  double lost_push = 1.0;
  double weak_push = 3.5;
  double lost_seconds = 0.25;
  double resume_push = 2.0;
  double resume_seconds = 0.1;

  /// Sets one parameter by name from text; throws ParamError naming the parameter and range.
  void Set(std::string_view name, std::string_view value);
  std::string Get(std::string_view name) const;
  /// Throws ParamError if a value is out of range.
  void Validate() const;
  /// The unit direction toward the partner: the palm's normal and the offset's direction.
  Eigen::Vector3d Forward() const;
  bool operator==(const ControlParams&) const = default;
};

/// Every field of ControlParams, once: name, unit, range, meaning, member.
inline const std::vector<core::ParamField<ControlParams>>& ControlFields() {
  using P = ControlParams;
  static const std::vector<core::ParamField<P>> fields = {
      {.name = "stiffness",
       .unit = "N/m",
       .lo = 0,
       .hi = 2000,
       .lo_open = true,
       .doc = "hand impedance K",
       .real = &P::stiffness},
      {.name = "damping",
       .unit = "N s/m",
       .lo = 0,
       .hi = 200,
       .doc = "hand impedance D",
       .real = &P::damping},
      {.name = "integral_gain",
       .unit = "N/(m s)",
       .lo = 0,
       .hi = 5000,
       .doc = "integral action on the sideways error to the suggestion",
       .real = &P::integral_gain},
      {.name = "integral_leak",
       .unit = "s",
       .lo = 0.01,
       .hi = 100,
       .doc = "the integral's forgetting time",
       .real = &P::integral_leak},
      {.name = "integral_max",
       .unit = "N",
       .lo = 0,
       .hi = 50,
       .doc = "the most the integral pushes",
       .real = &P::integral_max},
      {.name = "palm_stiffness",
       .unit = "N m/rad",
       .lo = 0,
       .hi = 200,
       .doc = "palm normal toward forward",
       .real = &P::palm_stiffness},
      {.name = "palm_damping",
       .unit = "N m s/rad",
       .lo = 0,
       .hi = 5,
       .doc = "palm angular damping",
       .real = &P::palm_damping},
      {.name = "posture_stiffness",
       .unit = "N m/rad",
       .lo = 0,
       .hi = 100,
       .doc = "null-space pull to the rest posture",
       .real = &P::posture_stiffness},
      {.name = "posture_damping",
       .unit = "N m s/rad",
       .lo = 0,
       .hi = 5,
       .doc = "null-space joint damping",
       .real = &P::posture_damping},
      {.name = "limit_stiffness",
       .unit = "N m/rad",
       .lo = 0,
       .hi = 500,
       .doc = "springs near the joint limits",
       .real = &P::limit_stiffness},
      {.name = "decouple",
       .doc =
           "orientation, posture and limit torques in the hand's dynamically consistent null space",
       .flag = &P::decouple},
      {.name = "limit_zone",
       .unit = "rad",
       .lo = 0,
       .hi = 0.5,
       .doc = "width of the limit springs' zone",
       .real = &P::limit_zone},
      {.name = "palm_yaw",
       .unit = "rad",
       .lo = -1.6,
       .hi = 1.6,
       .doc = "palm normal (forward) yaw, + to the left",
       .real = &P::palm_yaw},
      {.name = "palm_pitch",
       .unit = "rad",
       .lo = -1.0,
       .hi = 1.0,
       .doc = "palm normal (forward) pitch, + up",
       .real = &P::palm_pitch},
      {.name = "max_reach",
       .unit = "m",
       .lo = 0.1,
       .hi = 1.0,
       .doc = "targets kept this near the shoulder",
       .real = &P::max_reach},
      {.name = "offset",
       .unit = "m",
       .lo = 0,
       .hi = 0.2,
       .doc = "the hand aims this far forward of the suggestion",
       .real = &P::offset},
      {.name = "offset_ramp",
       .unit = "s",
       .lo = 0,
       .hi = 10,
       .doc = "the time the offset grows in over after a (re)start",
       .real = &P::offset_ramp},
      {.name = "shift_threshold",
       .unit = "m",
       .lo = 0.001,
       .hi = 0.5,
       .doc = "displacement from the suggested point that translates the knots",
       .real = &P::shift_threshold},
      {.name = "shift_decay",
       .unit = "1/cycle",
       .lo = 0,
       .hi = 1,
       .doc = "the smoothing vector's decay per control cycle",
       .real = &P::shift_decay},
      {.name = "press_tau",
       .unit = "s",
       .lo = 0,
       .hi = 60,
       .doc = "low-pass of the press the target is set for, or 0 for the paper's fixed offset",
       .real = &P::press_tau},
      {.name = "press_min",
       .unit = "N",
       .lo = 0,
       .hi = 30,
       .doc = "the lightest press adopted while the robot leads",
       .real = &P::press_min},
      {.name = "press_max",
       .unit = "N",
       .lo = 0,
       .hi = 30,
       .doc = "the firmest press adopted while the robot leads",
       .real = &P::press_max},
      {.name = "depth_max",
       .unit = "m",
       .lo = 0,
       .hi = 0.2,
       .doc = "while the partner leads the press stays within K x this of K x offset",
       .real = &P::depth_max},
      {.name = "lead_error",
       .unit = "m",
       .lo = 0.0005,
       .hi = 0.1,
       .doc = "sideways tracking error beyond which the partner moves the hand",
       .real = &P::lead_error},
      {.name = "lead_rise",
       .unit = "s",
       .lo = 0.01,
       .hi = 60,
       .doc = "how fast the partner's lead is taken up",
       .real = &P::lead_rise},
      {.name = "lead_fall",
       .unit = "s",
       .lo = 0.01,
       .hi = 600,
       .doc = "how fast it fades once the hand follows",
       .real = &P::lead_fall},
      {.name = "press_step",
       .unit = "N",
       .lo = 0,
       .hi = 30,
       .doc = "a change of the press that says an agreeing partner stopped leading",
       .real = &P::press_step},
      {.name = "own_share",
       .lo = 0,
       .hi = 1,
       .doc =
           "while the robot leads, the share of its suggestion in what the learner sees sideways",
       .real = &P::own_share},
      {.name = "lead_stiffness",
       .unit = "N/m",
       .lo = 1,
       .hi = 2000,
       .doc = "the hand's stiffness along the normal while the robot leads with the depth kept",
       .real = &P::lead_stiffness},
      {.name = "chase_outward",
       .doc = "outward displacements translate the knots too (the paper; chases a lost partner)",
       .flag = &P::chase_outward},
      {.name = "learn_rate",
       .unit = "Hz",
       .lo = 1,
       .hi = 100,
       .doc = "the learner's rate, at which it sees the mean hand position",
       .real = &P::learn_rate},
      {.name = "horizon",
       .lo = 2,
       .hi = 50,
       .doc = "knots predicted ahead at each learner step",
       .integer = &P::horizon},
      {.name = "gaze_head_share",
       .lo = 0,
       .hi = 1,
       .doc = "share of the gaze angle turned by the neck",
       .real = &P::gaze_head_share},
      {.name = "saccade_dwell",
       .unit = "s",
       .lo = 0,
       .hi = 5,
       .doc = "the look at the partner's face after a knot translation",
       .real = &P::saccade_dwell},
      {.name = "neck_kp",
       .unit = "N m/rad",
       .lo = 0,
       .hi = 500,
       .doc = "neck PD stiffness",
       .real = &P::neck_kp},
      {.name = "neck_kd",
       .unit = "N m s/rad",
       .lo = 0,
       .hi = 50,
       .doc = "neck PD damping",
       .real = &P::neck_kd},
      {.name = "eye_kp",
       .unit = "N m/rad",
       .lo = 0,
       .hi = 10,
       .doc = "eye PD stiffness",
       .real = &P::eye_kp},
      {.name = "eye_kd",
       .unit = "N m s/rad",
       .lo = 0,
       .hi = 1,
       .doc = "eye PD damping",
       .real = &P::eye_kd},
      {.name = "safety", .doc = "the four safety limits freeze the robot", .flag = &P::safety},
      {.name = "max_joint_error",
       .unit = "rad",
       .lo = 0,
       .hi = 10,
       .lo_open = true,
       .doc = "safety: arm joint target to actual",
       .real = &P::max_joint_error},
      {.name = "max_hand_error",
       .unit = "m",
       .lo = 0,
       .hi = 2,
       .lo_open = true,
       .doc = "safety: hand target to actual",
       .real = &P::max_hand_error},
      {.name = "max_joint_speed",
       .unit = "rad/s",
       .lo = 0,
       .hi = 100,
       .lo_open = true,
       .doc = "safety: arm joint speed",
       .real = &P::max_joint_speed},
      {.name = "max_hand_speed",
       .unit = "m/s",
       .lo = 0,
       .hi = 20,
       .lo_open = true,
       .doc = "safety: hand speed",
       .real = &P::max_hand_speed},
      {.name = "lost_detection",
       .doc = "stop chasing a hand that nobody pushes",
       .flag = &P::lost_detection},
      {.name = "lost_push",
       .unit = "N",
       .lo = 0,
       .hi = 50,
       .doc = "push (from the offset) below which nobody pushes",
       .real = &P::lost_push},
      {.name = "weak_push",
       .unit = "N",
       .lo = 0,
       .hi = 50,
       .doc = "the suggestion where the push fell below this is held when the partner is lost",
       .real = &P::weak_push},
      {.name = "lost_seconds",
       .unit = "s",
       .lo = 0,
       .hi = 10,
       .lo_open = true,
       .doc = "the time without a push before the partner is lost",
       .real = &P::lost_seconds},
      {.name = "resume_push",
       .unit = "N",
       .lo = 0,
       .hi = 50,
       .lo_open = true,
       .doc = "push back on the held hand (as resume_push / K) that takes the game up again",
       .real = &P::resume_push},
      {.name = "resume_seconds",
       .unit = "s",
       .lo = 0,
       .hi = 10,
       .doc = "the time the push back must last to resume",
       .real = &P::resume_seconds},
  };
  return fields;
}

/// Every controller parameter as text, in a stable order (the help, the app's panels).
const std::vector<ParamInfo>& ControlParamTable();
/// True when `name` is a controller parameter.
bool IsControlParam(std::string_view name);

}  // namespace sticky::control
