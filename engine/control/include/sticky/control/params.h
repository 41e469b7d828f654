// Motor controller parameters (the paper's section 1.2), every one settable by name like the
// learner's: `--set offset=0.04`, the scenario files' [set] tables, the app's panels.
//
// Units: metres, seconds, newtons, radians. The controller runs at the world's rate (500 Hz),
// the learner at learn_rate Hz on the hand positions averaged over each learner period.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "sticky/learning/params.h"

namespace sticky::control {

using ParamError = learning::ParamError;
using ParamInfo = learning::ParamInfo;

struct ControlParams {
  // the hand's Cartesian impedance (PLATFORM.md: K 100 N/m, D 5 N s/m kept a light contact)
  double stiffness = 100.0;  ///< K, N/m, from the hand to its target
  /// D, N s/m, on the velocity relative to the suggested one. Decoupled (below), the null
  /// space's joint damping no longer damps the hand: at PLATFORM.md's 5 the hand rang past its
  /// target when a partner let go (a hand-speed freeze), and a loop it led against a
  /// partner's stance grew until a limit tripped; at 10 and 15 neither (measured)
  double damping = 15.0;
  double integral_gain = 200.0;  ///< N/(m s), on the sideways error to the suggestion
  double integral_leak = 2.0;    ///< s, the integral's forgetting time
  double integral_max = 3.0;     ///< N, the most the integral pushes
  double palm_stiffness = 20.0;  ///< N m/rad, turning the palm normal toward `forward`
  double palm_damping = 0.1;     ///< N m s/rad, on the palm's angular velocity
  /// N m/rad, null-space pull toward the rest posture. Decoupled from the hand's motion, it
  /// still holds the hand a static force off in contact (it is a null-space torque only for
  /// a free hand); the learner then carries the loop away slowly: up about 6 cm a minute at
  /// 4, none measured at 1
  double posture_stiffness = 1.0;
  double posture_damping = 0.3;   ///< N m s/rad, null-space joint damping
  double limit_stiffness = 20.0;  ///< N m/rad, soft springs inside limit_zone of a joint limit
  double limit_zone = 0.12;       ///< rad
  /// The palm's orientation, the posture pull and the limit springs act in the dynamically
  /// consistent null space of the hand's position (Khatib's, from the arm's mass matrix):
  /// they cannot accelerate the hand, which then tracks its suggestion on its own. Off: the
  /// posture in the kinematic null space (I - J+ J), the orientation and limits unprojected.
  bool decouple = true;
  /// The palm's normal is turned toward forward = (sin yaw cos pitch, sin pitch, cos yaw cos
  /// pitch): toward the partner. The default faces the palm forward and 40 degrees in toward
  /// the midline, where the human wrist limits of the URDF leave room all over the circle.
  double palm_yaw = -0.7;   ///< rad, positive turns the palm to the robot's left
  double palm_pitch = 0.0;  ///< rad, positive turns it up
  double max_reach = 0.50;  ///< m, targets are kept this near the shoulder
  // the paper's compliance by position offset
  double offset = 0.05;           ///< m, the hand aims this far forward of the suggested point
  double offset_ramp = 0.5;       ///< s, the offset grows in over this after a (re)start
  double shift_threshold = 0.02;  ///< m, displacement that translates the knots
  double shift_decay = 0.99;      ///< per control cycle, the smoothing vector's decay
  // the contact along the palm's normal (docs/game.md: the press and the lead)
  /// s: the low-pass of the push that sets the press the hand's target is set for (the
  /// target sits press / K forward of the suggestion, so the hand rides on it); 0: the paper's
  /// scheme (the target `offset` forward, the learner sees the hand, no lead estimate).
  double press_tau = 1.5;
  double press_min = 1.5;   ///< N, the lightest press adopted while the robot leads
  double press_max = 12.0;  ///< N, the firmest press adopted while the robot leads
  /// m: while the partner leads, the press stays within K x depth_max of K x offset; a press
  /// beyond moves the pair along the normal, which the learner sees.
  double depth_max = 0.015;
  /// m: the sideways tracking error beyond which the partner moves the hand (the robot's own
  /// is about a third of it); twice it is certain.
  double lead_error = 0.004;
  double lead_rise = 0.3;  ///< s, how fast the partner's lead is taken up
  double lead_fall = 4.0;  ///< s, how fast it fades once the hand follows the suggestion
  /// N: a change of the press (fast against slow) that says a partner agreeing with the
  /// robot's loop has stopped leading it: the depth is kept from then
  double press_step = 0.4;
  /// While the robot leads, the share of its suggestion (against its hand) in what the
  /// learner sees sideways: the hand's lag behind a loop it leads is not the partner's
  /// intention (1: the suggestion alone, the paper's Fig. 5).
  double own_share = 0.3;
  /// N/m along the palm's normal while the robot leads with the depth kept: a follower who
  /// answers late drags on the pair's motion along the normal like a damper, which a soft
  /// spring yields to
  double lead_stiffness = 200.0;

  /// Outward displacements (the hand moving away from the robot, as it does when nobody
  /// pushes it back) translate the knots too: the paper's scheme, which chases a partner that
  /// let go until the arm runs out. Off: only sideways and inward displacements count.
  bool chase_outward = false;
  // the learner loop
  double learn_rate = 10.0;  ///< Hz; the learner sees the mean hand position of each period
  int horizon = 3;           ///< knots predicted ahead at each learner step
  // gaze
  double gaze_head_share = 0.5;  ///< the share of the gaze angle turned by the neck (rest: eyes)
  double saccade_dwell = 0.4;    ///< s, the look at the partner's face after a knot translation
  double neck_kp = 30.0;         ///< N m/rad
  double neck_kd = 2.0;          ///< N m s/rad
  double eye_kp = 0.4;           ///< N m/rad
  double eye_kd = 0.025;         ///< N m s/rad
  // the four safety limits of the paper; a violation freezes the robot
  bool safety = true;
  double max_joint_error =
      0.5;  ///< rad, arm joint target (one DLS step to the hand target) to actual
  double max_hand_error = 0.15;  ///< m, hand target to actual (press / K of it expected)
  double max_joint_speed = 2.5;  ///< rad/s, any arm joint
  double max_hand_speed = 0.6;   ///< m/s, the palm centre
  // losing the partner: the hand near its full forward offset (the push estimated from the
  // offset below lost_push) for lost_seconds. lost_push and weak_push are for the press
  // K x offset; they scale with the press the target is set for.
  bool lost_detection = true;
  double lost_push = 1.0;  ///< N
  /// N: where the push last fell below this is where the game was: a lost partner's hand is
  /// held there (while the push fades, the learner carries the suggestion out with the hand)
  double weak_push = 3.5;
  double lost_seconds = 0.25;  ///< s
  /// N: the game takes up again when the held hand is pushed back by resume_push / K
  double resume_push = 2.0;
  double resume_seconds = 0.1;  ///< s

  /// Sets one parameter by name from text; throws ParamError naming the parameter and range.
  void Set(std::string_view name, std::string_view value);
  std::string Get(std::string_view name) const;
  /// Throws ParamError if a value is out of range.
  void Validate() const;
  /// The unit direction toward the partner: the palm's normal and the offset's direction.
  Eigen::Vector3d Forward() const;
  bool operator==(const ControlParams&) const = default;
};

/// Every controller parameter, in a stable order (for --help and the UI).
const std::vector<ParamInfo>& ControlParamTable();
/// True when `name` is a controller parameter.
bool IsControlParam(std::string_view name);

}  // namespace sticky::control
