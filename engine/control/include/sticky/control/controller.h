// The robot's motor controller (the paper's section 1.2), one call per cycle of the world:
//
//  - the learner runs at learn_rate Hz on the hand positions averaged over each period; its
//    predictions are the knots of a piecewise-linear spline, the suggested point;
//  - the hand aims forward of the suggested point by the partner's press over its stiffness
//    (at first `offset`): the press holds it back there; displaced sideways more than
//    shift_threshold, the knots are translated (KnotPath);
//  - along the palm's normal the controller tells a press from a move (docs/game.md): while
//    the partner moves the hand, the learner sees the hand; while the robot leads, it sees the
//    suggestion's depth, the press is taken as force and the hand holds the taught depth;
//  - the hand is a Cartesian impedance (K, D) on that target, the palm normal is turned
//    forward, a weak null-space pull keeps the arm near its rest posture, soft springs keep
//    the joints off their limits, gravity is compensated (the inverse-dynamics hold torque);
//  - the neck and eyes point at the hand, with a saccade to the partner's face when the
//    knots are translated;
//  - the four safety limits freeze the robot (it holds its posture) until Resume();
//  - a hand that nobody pushes back (the push estimated from the offset falls well below the
//    press) is not chased: the hand holds where the game was until the push returns.
//
// The controller sees only the robot's own state (joint angles, rates, link frames) and
// where the partner's face is; the partner's force is estimated from the position offset.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "sticky/control/gaze.h"
#include "sticky/control/knots.h"
#include "sticky/control/params.h"
#include "sticky/learning/learner.h"
#include "sticky/robot/kinematics.h"
#include "sticky/robot/robot_model.h"

namespace sticky::control {

enum class Mode {
  kPlaying,  ///< following the suggested point
  kLost,     ///< nobody pushes: holding where the game was until the push returns
  kFrozen,   ///< a safety limit tripped: holding the posture until Resume()
};
std::string_view ModeName(Mode m);

enum class SafetyLimit { kNone, kJointError, kHandError, kJointSpeed, kHandSpeed };
std::string_view LimitName(SafetyLimit l);

/// Which safety limit froze the robot, when and by how much.
struct FreezeEvent {
  SafetyLimit limit = SafetyLimit::kNone;
  double t = 0.0;          ///< s
  double value = 0.0;      ///< the measured quantity (rad, m, rad/s or m/s)
  double threshold = 0.0;  ///< its limit
  int dof = -1;            ///< the joint, for the joint limits
  std::string joint;       ///< its name
  std::string Describe() const;
  /// In plain words for a window or a class: the body part, what it did, the value and the
  /// limit with their unit (FreezeWords.EachLimitInPlainWordsWithItsNumbers); a freeze by
  /// hand says so.
  std::string Plain() const;
};

enum class GazeTarget { kHand, kFace };

/// What the controller did in the last cycle, for logs, tests and display.
struct ControlStatus {
  double t = 0.0;
  Mode mode = Mode::kPlaying;
  Eigen::Vector3d hand = Eigen::Vector3d::Zero();       ///< palm centre (m, W)
  Eigen::Vector3d hand_v = Eigen::Vector3d::Zero();     ///< its velocity
  Eigen::Vector3d suggested = Eigen::Vector3d::Zero();  ///< the suggested point
  Eigen::Vector3d target = Eigen::Vector3d::Zero();     ///< suggested + offset (clamped)
  double push = 0.0;   ///< the partner's push estimated from the offset (N)
  double press = 0.0;  ///< the steady press the hand's target is set for (N)
  /// Who moves the pair, 0..1: 1 the partner (the learner sees the hand's depth), 0 the robot
  /// (the press is force, the hand keeps the taught depth).
  double partner_leads = 1.0;
  /// The depth is kept: a partner that agreed with the robot's loop pressed otherwise (the
  /// press is force, not a move).
  bool depth_held = false;
  int taken_back = 0;     ///< times the robot took the lead and undid what the new press moved
  bool shifted = false;   ///< the knots were translated this cycle
  int shifts = 0;         ///< translations so far
  bool learned = false;   ///< the learner ran this cycle
  bool matched = false;   ///< the latest learner prediction came from memory
  int learner_steps = 0;  ///< learner steps so far
  int matched_steps = 0;  ///< of which matched
  /// The latest one-step prediction error (m): the distance between the sample the learner
  /// predicted one period ahead and the sample it then observed; -1 before the first (each
  /// (re)start or new learner waits for a new prediction).
  double prediction_error = -1.0;
  /// The wall time of the latest learner step (observe, search, predict the horizon), us: for
  /// display only (nothing depends on it, so a game stays deterministic).
  double learner_us = 0.0;
  GazeTarget gaze = GazeTarget::kHand;
  Eigen::Vector3d gaze_point = Eigen::Vector3d::Zero();
  int freezes = 0;
  int losses = 0;      ///< times the partner was lost
  FreezeEvent freeze;  ///< the latest freeze
  // the safety quantities of this cycle (the largest over the arm's joints)
  double joint_error = 0.0, hand_error = 0.0, joint_speed = 0.0, hand_speed = 0.0;
};

class Controller {
 public:
  /// q_rest: the arm's rest posture (the null-space pull's target; from the posture IK).
  /// The model must outlive the controller. Throws ParamError for bad parameters.
  Controller(const robot::RobotModel& model, const ControlParams& params,
             const learning::LearnerParams& learner_params, const Eigen::VectorXd& q_rest,
             double dt, const Eigen::Vector3d& gravity_W = Eigen::Vector3d(0, -9.81, 0));

  /// One cycle at time t from the robot's state (q, qd: NumDofs; X_WL: its link frames):
  /// the joint torques for the next step. face_W: where the partner's face is (saccades).
  /// The first call (re)starts the game from the hand where it is.
  const Eigen::VectorXd& Update(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const robot::LinkFrames& X_WL, const Eigen::Vector3d& face_W);

  /// Leaves a freeze: the game starts again from the hand where it is (offset ramped in).
  void Resume();
  /// Freezes by hand (the app's stop button): holds the posture like a safety freeze.
  void Freeze(double t);

  const ControlStatus& Status() const { return status_; }
  const ControlParams& Params() const { return params_; }
  /// Live tuning; throws ParamError (and changes nothing) for bad values.
  void SetParams(const ControlParams& p);
  learning::Learner& Learner() { return learner_; }
  /// Replaces the learner (a loaded or a fresh memory) keeping the running learner
  /// parameters: the new one takes them, and its trajectory starts again from the next
  /// sample. A learner whose memory those parameters cannot shape (voxel, grid, ...) throws
  /// ParamError and changes nothing.
  void ReplaceLearner(learning::Learner learner);
  const learning::Learner& Learner() const { return learner_; }
  const KnotPath& Knots() const { return knots_; }
  /// The degrees of freedom of the arm (those that move the palm), in q's order.
  const std::vector<int>& ArmDofs() const { return arm_; }
  /// The forward direction (toward the partner) in W: ControlParams::Forward().
  Eigen::Vector3d Forward() const { return params_.Forward(); }
  /// The arm's shoulder this cycle (W): targets are kept within max_reach of it.
  const Eigen::Vector3d& Shoulder() const { return shoulder_; }

 private:
  // the stages of Update, in order
  void Sense(double t, const Eigen::VectorXd& qd, const robot::LinkFrames& X_WL);
  void Accumulate(double t);
  Suggestion Suggest(double t);
  void EstimateContact(double t, const Suggestion& s);
  void AimHand(const Suggestion& s, const robot::LinkFrames& X_WL);
  void WatchPartner(double t, const Suggestion& s);
  void ArmColumns(const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
  void CheckLimits(double t, const Eigen::VectorXd& q, Suggestion* s);
  void HandTorques(const robot::LinkFrames& X_WL, const Suggestion& s);
  void NullSpaceTorques(const robot::LinkFrames& X_WL);
  void GazeTorques(const robot::LinkFrames& X_WL, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& qd, const Eigen::Vector3d& face_W);
  // helpers
  void Start(double t, const Eigen::Vector3d& hand);
  void Learn(double t);
  void LoseTrack(double t, const Suggestion& s);
  void TakeUpAgain(double t);
  bool TripLimit(double t);
  void EnterFreeze(double t, const FreezeEvent& e);
  double Ramp(double t) const;
  double PressScale() const;
  // how much of the depth is kept as press (0-1), and the spring along the normal for it
  double Kept() const;
  double NormalStiffness() const;
  void TakeBack();

  const robot::RobotModel& model_;
  robot::Kinematics kin_;
  Gaze gaze_;
  ControlParams params_;
  learning::Learner learner_;
  KnotPath knots_;
  double dt_;
  Eigen::Vector3d gravity_;
  int center_link_, shoulder_link_;
  std::vector<int> arm_;
  Eigen::VectorXd q_rest_, q_hold_, gaze_q_, tau_;
  Eigen::VectorXd lower_, upper_;

  bool started_ = false;
  double t_start_ = 0.0;    // when the offset ramp began
  int cycle_ = 0;           // cycles since the start of the current learner period
  int period_cycles_ = 50;  // cycles per learner period
  Eigen::Vector3d sum_ = Eigen::Vector3d::Zero();
  bool has_next_ = false;  // next_: the learner's one-step prediction of its next sample
  Eigen::Vector3d next_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d hold_ = Eigen::Vector3d::Zero();  // where a lost or frozen hand holds
  bool hold_posture_pending_ = false;  // frozen: take the posture of the next cycle as q_hold_
  double unpushed_ = 0.0, pushed_ = 0.0, unread_ = 0.0;  // lost detection timers
  double normal_stiffness_ = 0.0;  // N/m, NormalStiffness() of this cycle (set by AimHand)
  double vn_late_ = 0.0;           // the suggestion's speed along the normal, low-passed (m/s)
  bool drawn_back_ = false;        // the loop draws the palm back (a late follower's press lapses)
  bool has_settled_ = false;       // lost: the hand has come to rest where it holds, at settled_at_
  Eigen::Vector3d settled_at_ = Eigen::Vector3d::Zero();
  bool weak_ = false;  // the push has been weak since the suggestion was weak_from_
  Eigen::Vector3d weak_from_ = Eigen::Vector3d::Zero();
  double saccade_until_ = -1.0;
  // the contact along the normal: the press the target is set for, who leads, the sideways
  // tracking error that tells, and how much of the hand's depth the learner must not see
  double press_ = 0.0;
  double lead_ = 1.0;
  double side_error_ = 0.0;
  double push_fast_ = 0.0, push_slow_ = 0.0;  // the push, low-passed fast and slow (N)
  bool depth_held_ = false;  // a partner agreeing with the robot's loop pressed otherwise
  // the normal motion the learner took in over the last learner steps (a ring), for TakeBack
  std::array<double, 15> taken_{};
  size_t taken_next_ = 0;
  double own_normal_ = 0.0, own_side_ = 0.0;
  double start_push_ = 0.0;     // N, the push a start resumed from a freeze bore
  double resume_push_ = 0.0;    // N, the push the frozen hand bore when resumed
  double settle_until_ = -1.0;  // the press is held and the depth kept from the learner until then
  Eigen::Vector3d integral_ = Eigen::Vector3d::Zero();
  // this cycle: the palm centre's position, velocity, angular velocity, normal; the shoulder;
  // the target is beyond reach
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_ = Eigen::Vector3d::Zero(), n_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d shoulder_ = Eigen::Vector3d::Zero();
  bool beyond_ = false, loop_beyond_ = false;
  int joint_error_dof_ = -1, joint_speed_dof_ = -1;  // where this cycle's largest values are
  ControlStatus status_;

  // scratch, reused every cycle (the arm's columns, the pseudo-inverse, the null space)
  robot::Jacobian J_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jv_;
  Eigen::VectorXd qa_, qda_, qr_, dq_, posture_, pull_, secondary_;
  Eigen::Matrix3d JJt_;
  Eigen::MatrixXd Jpinv_, JpinvJ_, Nt_, M_, MinvJt_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace sticky::control
