#include "sticky/control/controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <utility>

#include <Eigen/Cholesky>

namespace sticky::control {
namespace {

double Smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

// damping of the pseudo-inverses: the null-space projector (nearly exact) and the joint
// step that the first safety limit measures (damped, so it stays finite near singularities)
constexpr double kProjectorDamping = 1e-3;
constexpr double kStepDamping = 0.1;
// m/s: a hand slower than this has settled (for resuming after a lost partner)
constexpr double kSettledSpeed = 0.03;
// s after resuming during which the depth filter follows the hand's depth at once
constexpr double kResumeSettle = 1.0;

}  // namespace

std::string_view ModeName(Mode m) {
  switch (m) {
    case Mode::kPlaying:
      return "playing";
    case Mode::kLost:
      return "lost";
    case Mode::kFrozen:
      return "frozen";
  }
  return "?";
}

std::string_view LimitName(SafetyLimit l) {
  switch (l) {
    case SafetyLimit::kNone:
      return "none";
    case SafetyLimit::kJointError:
      return "joint_error";
    case SafetyLimit::kHandError:
      return "hand_error";
    case SafetyLimit::kJointSpeed:
      return "joint_speed";
    case SafetyLimit::kHandSpeed:
      return "hand_speed";
  }
  return "?";
}

std::string FreezeEvent::Describe() const {
  std::ostringstream os;
  os << "t=" << t << " s: " << LimitName(limit) << " " << value << " > " << threshold;
  if (!joint.empty()) os << " (" << joint << ")";
  return os.str();
}

Controller::Controller(const sim::RobotModel& model, const ControlParams& params,
                       const learning::LearnerParams& learner_params, const Eigen::VectorXd& q_rest,
                       double dt, const Eigen::Vector3d& gravity_W)
    : model_(model),
      kin_(model),
      gaze_(model),
      params_((params.Validate(), params)),
      learner_(learner_params),
      knots_(params.shift_threshold, params.shift_decay, dt),
      dt_(dt),
      gravity_(gravity_W),
      center_link_(model.LinkIndex("l_palm_center")),
      shoulder_link_(model.DofLinkIndex(model.DofIndex("l_shoulder_flex"))),
      arm_(model.ChainDofs(model.LinkIndex("l_palm_center"))),
      q_rest_(q_rest),
      q_hold_(q_rest),
      gaze_q_(Eigen::VectorXd::Zero(model.NumDofs())),
      tau_(Eigen::VectorXd::Zero(model.NumDofs())),
      lower_(model.LowerLimits()),
      upper_(model.UpperLimits()) {
  if (q_rest.size() != model.NumDofs())
    throw ParamError("the rest posture has " + std::to_string(q_rest.size()) +
                     " joint angles, the robot " + std::to_string(model.NumDofs()));
  period_cycles_ = std::max(1, static_cast<int>(std::lround(1.0 / (params_.learn_rate * dt_))));
  knots_.SetOutward(Forward(), params_.chase_outward);
  const Eigen::Index na = static_cast<Eigen::Index>(arm_.size());
  Jv_.resize(3, na);
  qa_.resize(na);
  qda_.resize(na);
  qr_.resize(na);
  dq_.resize(na);
  posture_.resize(na);
  pull_.resize(na);
  Jpinv_.resize(na, 3);
  JpinvJ_.resize(na, na);
  Nt_.resize(na, na);
  M_.resize(na, na);
  MinvJt_.resize(na, 3);
  secondary_.resize(na);
  // sized by a first factorisation, which also sets its status (the sized constructor
  // leaves it unset, and copying it then reads an indeterminate value: UBSan)
  ldlt_.compute(Eigen::MatrixXd::Identity(na, na));
}

void Controller::SetParams(const ControlParams& p) {
  p.Validate();
  params_ = p;
  knots_.SetThreshold(p.shift_threshold);
  knots_.SetDecay(p.shift_decay);
  knots_.SetOutward(Forward(), p.chase_outward);
  period_cycles_ = std::max(1, static_cast<int>(std::lround(1.0 / (params_.learn_rate * dt_))));
}

void Controller::Start(double t, const Eigen::Vector3d& hand) {
  started_ = true;
  t_start_ = t;
  status_.mode = Mode::kPlaying;
  knots_.Reset(hand);
  learner_.Restart();
  has_next_ = false;
  cycle_ = 0;
  sum_.setZero();
  unpushed_ = pushed_ = 0.0;
  depth_ = 0.0;
  // while the offset grows in, the hand moves out by itself: not the partner's motion
  settle_until_ = t + params_.offset_ramp;
}

void Controller::ReplaceLearner(learning::Learner learner) {
  learner.SetParams(learner_.params());  // throws, changing nothing
  learner_ = std::move(learner);
  learner_.Restart();
  has_next_ = false;
}

void Controller::Resume() {
  if (status_.mode != Mode::kFrozen) return;
  started_ = false;  // the next Update starts from the hand where it is
}

void Controller::Freeze(double t) {
  if (status_.mode == Mode::kFrozen) return;
  FreezeEvent e;
  e.t = t;
  EnterFreeze(t, e);
}

void Controller::EnterFreeze(double t, const FreezeEvent& e) {
  status_.mode = Mode::kFrozen;
  status_.freeze = e;
  status_.freeze.t = t;
  ++status_.freezes;
  hold_ = status_.hand;
  hold_posture_pending_ = true;  // a freeze by hand comes between cycles: Update takes q
  knots_.Reset(hold_);           // the knots are cleared
  saccade_until_ = -1.0;
}

void Controller::Learn(double t) {
  // the hand's mean over the period, less the depth the partner's steady push holds it at
  const Eigen::Vector3d mean = sum_ / static_cast<double>(period_cycles_) -
                               (params_.depth_tau > 0 ? depth_ : 0.0) * Forward();
  sum_.setZero();
  cycle_ = 0;
  if (status_.mode != Mode::kPlaying) return;
  // the wall time of the learner's step (shown, never used: the game stays deterministic)
  const auto learn0 = std::chrono::steady_clock::now();
  if (!learner_.Observe(mean)) return;
  // how far the last one-step prediction was from the sample it predicted
  if (has_next_) status_.prediction_error = (mean - next_).norm();
  const std::vector<learning::Prediction> pred = learner_.Predict(params_.horizon);
  status_.learner_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - learn0).count();
  has_next_ = !pred.empty();
  if (has_next_) next_ = pred.front().p;
  status_.learned = true;
  ++status_.learner_steps;
  // the mean stands for the middle of its period; the knots follow one period apart
  const double period = period_cycles_ * dt_;
  const double t_mean = t - 0.5 * (period_cycles_ - 1) * dt_;
  // the spline starts where the suggestion is now, not at the hand's mean: anchored at the
  // hand, every lag of the hand behind the suggestion would be fed back into it, and a loop
  // the robot leads alone would slow down lap after lap (measured: to a third of its speed
  // within 20 s of following); the learner sees the hand, so its knots still go where the
  // partner takes the hand
  std::vector<double> kt{t};
  std::vector<Eigen::Vector3d> kp{knots_.Spline(t) + knots_.Smoothing()};
  for (size_t h = 0; h < pred.size(); ++h) {
    kt.push_back(t_mean + static_cast<double>(h + 1) * period);
    kp.push_back(pred[h].p);
  }
  knots_.SetKnots(kt, kp, t);
  status_.matched = !pred.empty() && pred.front().matched;
  if (status_.matched) ++status_.matched_steps;
}

bool Controller::CheckSafety(double t) {
  if (!params_.safety) return false;
  FreezeEvent e;
  // !(value <= limit) also trips on NaN
  auto trip = [&](SafetyLimit l, double value, double limit, int dof) {
    if (value <= limit) return false;
    e.limit = l;
    e.value = value;
    e.threshold = limit;
    e.dof = dof;
    if (dof >= 0) e.joint = model_.DofLink(dof).joint;
    EnterFreeze(t, e);
    return true;
  };
  return trip(SafetyLimit::kJointError, status_.joint_error, params_.max_joint_error,
              joint_error_dof_) ||
         trip(SafetyLimit::kHandError, status_.hand_error, params_.max_hand_error, -1) ||
         trip(SafetyLimit::kJointSpeed, status_.joint_speed, params_.max_joint_speed,
              joint_speed_dof_) ||
         trip(SafetyLimit::kHandSpeed, status_.hand_speed, params_.max_hand_speed, -1);
}

const Eigen::VectorXd& Controller::Update(double t, const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& qd, const sim::LinkFrames& X_WL,
                                          const Eigen::Vector3d& face_W) {
  const Eigen::Vector3d f = Forward();
  const Eigen::Isometry3d& X_WC = X_WL[static_cast<size_t>(center_link_)];
  kin_.PointJacobian(X_WL, center_link_, Eigen::Vector3d::Zero(), &J_);
  const Eigen::Vector3d x = X_WC.translation();
  const Eigen::Vector3d v = J_.topRows<3>() * qd;
  const Eigen::Vector3d w = J_.bottomRows<3>() * qd;
  const Eigen::Vector3d n_W = X_WC.linear().col(2);

  status_.t = t;
  status_.hand = x;
  status_.hand_v = v;
  status_.shifted = false;
  status_.learned = false;
  if (!started_) Start(t, x);

  // the learner's period: the mean of the hand over it
  sum_ += x;
  if (++cycle_ >= period_cycles_) Learn(t);

  // the suggested point and the hand's target
  Suggestion s;
  double ramp = 0.0;
  if (status_.mode == Mode::kFrozen) {
    s.p = hold_;
  } else {
    s = knots_.Update(t, x, status_.mode == Mode::kPlaying);
    ramp = params_.offset_ramp > 0 ? Smoothstep((t - t_start_) / params_.offset_ramp) : 1.0;
  }
  if (status_.mode == Mode::kPlaying && params_.depth_tau > 0) {
    // the depth follows at once while the offset grows in after a start and while nobody
    // pushes (the hand moves out by itself: a learner seeing it would carry it on, out of
    // reach), and just after the game resumed (the partner is still pushing the hand back
    // into the game, all depth, and a restarted learner would extrapolate that into a
    // runaway: measured, a joint-speed freeze 0.6 s on)
    const double d = (x - s.p).dot(f);
    const double held = std::clamp(d, -params_.depth_max, params_.depth_max);
    depth_ = t < settle_until_ || unpushed_ > 0
                 ? d
                 : depth_ + std::min(dt_ / params_.depth_tau, 1.0) * (held - depth_);
  }
  Eigen::Vector3d target = s.p + ramp * params_.offset * f;
  const Eigen::Vector3d shoulder = X_WL[static_cast<size_t>(shoulder_link_)].translation();
  const Eigen::Vector3d reach = target - shoulder;
  const bool beyond = reach.norm() > params_.max_reach;
  if (beyond) target = shoulder + reach * (params_.max_reach / reach.norm());
  status_.suggested = s.p;
  status_.target = target;
  status_.push = params_.stiffness * (target - x).dot(f);
  if (s.shifted) {
    status_.shifted = true;
    ++status_.shifts;
    saccade_until_ = t + params_.saccade_dwell;
  }

  // losing the partner, finding it again
  if (status_.mode == Mode::kPlaying && params_.lost_detection && ramp >= 1.0) {
    // the push weakens: remember where the game was, and watch the hand
    if (status_.push < params_.weak_push) {
      if (!weak_) {
        weak_ = true;
        weak_from_ = s.p;
      }
    } else {
      weak_ = false;
    }
    // nobody pushes back: the hand near its full offset for lost_seconds; or the knots have
    // run out of reach (the push estimated there is the arm's shortfall, not a partner's)
    const bool unpushed = status_.push < params_.lost_push || beyond;
    unpushed_ = unpushed ? unpushed_ + dt_ : 0.0;
    if (unpushed_ >= params_.lost_seconds) {
      status_.mode = Mode::kLost;
      ++status_.losses;
      // where the game was, kept within reach with the offset
      hold_ = weak_ ? weak_from_ : s.p;
      const Eigen::Vector3d r = hold_ + params_.offset * f - shoulder;
      if (r.norm() > params_.max_reach)
        hold_ = shoulder + r * (params_.max_reach / r.norm()) - params_.offset * f;
      knots_.SetKnots({t}, {hold_}, t);  // glide back to where the game was
      pushed_ = 0.0;
      weak_ = false;
      has_settled_ = false;
    }
  } else if (status_.mode == Mode::kLost) {
    // the push must come back once the hand has settled where it holds (while it glides
    // there, lagging its target reads as a push): someone pushes the settled hand back by
    // resume_push / K, as long as resume_seconds
    const bool settled =
        knots_.Smoothing().norm() < 0.1 * params_.offset + 1e-3 && v.norm() < kSettledSpeed;
    if (!has_settled_ && settled) {
      has_settled_ = true;
      settled_at_ = x;
    }
    const double back = has_settled_ ? (settled_at_ - x).dot(f) : 0.0;
    if (has_settled_ && back > params_.resume_push / params_.stiffness) {
      pushed_ += dt_;
      if (pushed_ >= params_.resume_seconds) {
        status_.mode = Mode::kPlaying;
        settle_until_ = t + kResumeSettle;
        learner_.Restart();
        has_next_ = false;
        knots_.SetKnots({t}, {x}, t);
        cycle_ = 0;
        sum_.setZero();
        unpushed_ = 0.0;
        weak_ = false;
      }
    } else {
      pushed_ = 0.0;
    }
  }

  // the arm's part of the Jacobian, and the damped pseudo-inverses
  const int na = static_cast<int>(arm_.size());
  // kept between cycles (sized in the constructor): no allocation per cycle
  Eigen::Matrix<double, 3, Eigen::Dynamic>& Jv = Jv_;
  Eigen::VectorXd &qa = qa_, &qda = qda_, &qr = qr_;
  const Eigen::VectorXd& q_ref = status_.mode == Mode::kFrozen ? q_hold_ : q_rest_;
  for (int i = 0; i < na; ++i) {
    const int k = arm_[static_cast<size_t>(i)];
    Jv.col(i) = J_.col(k).head<3>();
    qa(i) = q(k);
    qda(i) = qd(k);
    qr(i) = q_ref(k);
  }
  const Eigen::Matrix3d JJt = Jv * Jv.transpose();

  // the safety quantities
  if (status_.mode != Mode::kFrozen) {
    Eigen::VectorXd& dq = dq_;
    dq.noalias() =
        Jv.transpose() *
        (JJt + kStepDamping * kStepDamping * Eigen::Matrix3d::Identity()).ldlt().solve(target - x);
    status_.joint_error = 0.0;
    status_.joint_speed = 0.0;
    joint_error_dof_ = joint_speed_dof_ = arm_.front();
    for (int i = 0; i < na; ++i) {
      const int k = arm_[static_cast<size_t>(i)];
      if (!(std::abs(dq(i)) <= status_.joint_error)) {
        status_.joint_error = std::abs(dq(i));
        joint_error_dof_ = k;
      }
      if (!(std::abs(qda(i)) <= status_.joint_speed)) {
        status_.joint_speed = std::abs(qda(i));
        joint_speed_dof_ = k;
      }
    }
    status_.hand_error = (target - x).norm();
    status_.hand_speed = v.norm();
    if (CheckSafety(t)) {
      target = hold_;
      s.v.setZero();
      status_.target = target;
    }
  }
  // a freeze holds the posture it came in: this cycle's
  if (status_.mode == Mode::kFrozen && hold_posture_pending_) {
    q_hold_ = q;
    qr = qa;
    hold_posture_pending_ = false;
  }
  const bool frozen = status_.mode == Mode::kFrozen;

  // the torques: gravity, the hand's impedance, the palm's orientation
  kin_.GravityCompensation(X_WL, gravity_, &tau_);
  // integral action on the sideways tracking error: the palm's orientation servo and the
  // arm's dynamics leave the hand a few millimetres behind a suggestion it leads alone, and
  // the learner, seeing that hand, would slow down lap after lap
  if (status_.mode == Mode::kPlaying && params_.integral_gain > 0) {
    Eigen::Vector3d e = s.p - x;
    e -= e.dot(f) * f;
    integral_ = (1.0 - dt_ / params_.integral_leak) * integral_ + dt_ * e;
    const double cap = params_.integral_max / (params_.integral_gain);
    if (integral_.norm() > cap) integral_ *= cap / integral_.norm();
  } else {
    integral_.setZero();
  }
  const Eigen::Vector3d F = params_.stiffness * (target - x) + params_.damping * (s.v - v) +
                            params_.integral_gain * integral_;
  const Eigen::Vector3d M = params_.palm_stiffness * n_W.cross(f) - params_.palm_damping * w;
  tau_ += J_.topRows<3>().transpose() * F;

  // the secondary torques act in the null space of the hand's position: the palm's orientation, the
  // pull toward the rest (or frozen) posture, damped, and the soft springs near the joint limits
  posture_ = params_.posture_stiffness * (qr - qa) - params_.posture_damping * qda;
  Eigen::VectorXd& secondary = secondary_;
  for (int i = 0; i < na; ++i) {
    const int k = arm_[static_cast<size_t>(i)];
    double t_k = J_.col(k).tail<3>().dot(M);
    const double lo = lower_(k) + params_.limit_zone, hi = upper_(k) - params_.limit_zone;
    if (qa(i) < lo) t_k += params_.limit_stiffness * (lo - qa(i));
    if (qa(i) > hi) t_k -= params_.limit_stiffness * (qa(i) - hi);
    secondary(i) = t_k;
  }
  if (params_.decouple) {
    // dynamically consistent (Khatib): N^T = I - J^T Lambda J M^-1, Lambda = (J M^-1 J^T)^-1
    // the hand's operational mass; a torque N^T tau gives the hand no acceleration. Projected
    // only kinematically, the posture and the orientation servo pushed the hand 1-2 N off
    // its suggestion: 25 mm mean error on a 10 cm circle, 1.2 mm decoupled (measured)
    secondary += posture_;
    kin_.MassMatrix(X_WL, arm_, &M_);
    ldlt_.compute(M_);
    MinvJt_.noalias() = ldlt_.solve(Jv.transpose());
    const Eigen::Matrix3d Lambda =
        (Jv * MinvJt_ + kProjectorDamping * kProjectorDamping * Eigen::Matrix3d::Identity())
            .inverse();
    const Eigen::Vector3d f_hand = Lambda * (MinvJt_.transpose() * secondary);
    pull_.noalias() = secondary - Jv.transpose() * f_hand;
  } else {
    // kinematic: the posture through I - J+ J, the orientation and the limits unprojected
    Jpinv_.noalias() =
        Jv.transpose() *
        (JJt + kProjectorDamping * kProjectorDamping * Eigen::Matrix3d::Identity()).inverse();
    JpinvJ_.noalias() = Jpinv_ * Jv;
    Nt_ = Eigen::MatrixXd::Identity(na, na) - JpinvJ_.transpose();
    pull_.noalias() = Nt_ * posture_;
    pull_ += secondary;
  }
  for (int i = 0; i < na; ++i) tau_(arm_[static_cast<size_t>(i)]) += pull_(i);

  // gaze: the hand, or the partner's face during a saccade and while the partner is lost
  if (!frozen) {
    const bool face = t < saccade_until_ || status_.mode == Mode::kLost;
    status_.gaze = face ? GazeTarget::kFace : GazeTarget::kHand;
    status_.gaze_point = face ? face_W : x;
    gaze_.Targets(X_WL, status_.gaze_point, params_.gaze_head_share, &gaze_q_);
  }
  auto pd = [&](int k, double kp, double kd) { tau_(k) += kp * (gaze_q_(k) - q(k)) - kd * qd(k); };
  pd(gaze_.Neck().pan_dof, params_.neck_kp, params_.neck_kd);
  pd(gaze_.Neck().tilt_dof, params_.neck_kp, params_.neck_kd);
  for (const PanTilt& e : {gaze_.LeftEye(), gaze_.RightEye()}) {
    pd(e.pan_dof, params_.eye_kp, params_.eye_kd);
    pd(e.tilt_dof, params_.eye_kp, params_.eye_kd);
  }
  if (!tau_.allFinite()) tau_.setZero();  // never hand Bullet a NaN (the state was bad)
  return tau_;
}

}  // namespace sticky::control
