#include "sticky/control/controller.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <utility>

#include <Eigen/Cholesky>

#include "sticky/core/math.h"

namespace sticky::control {
namespace {

// damping of the pseudo-inverses: the null-space projector (nearly exact) and the joint
// step that the first safety limit measures (damped, so it stays finite near singularities)
constexpr double kProjectorDamping = 1e-3;
constexpr double kStepDamping = 0.1;
// m/s: a hand slower than this has settled (for resuming after a lost partner)
constexpr double kSettledSpeed = 0.03;
// s after resuming during which the press is held and the depth kept from the learner
constexpr double kResumeSettle = 1.0;
// s, the low-pass of the sideways tracking error that tells who leads
constexpr double kLeadWindow = 0.5;
// m/s: the robot's loop draws the palm back this fast (now, or within kLateWindow s, a late
// follower's delay); s: the push is left unread so long
constexpr double kDrawnBack = 0.01, kLateWindow = 0.3, kDrawnBackMax = 2.0;
// s, the fast and the slow low-pass of the push: a press that changes shows between them
constexpr double kPushFast = 0.2, kPushSlow = 3.0;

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

namespace {
// "l_wrist_dev" -> "left wrist"; the URDF's joint names are side_part_motion
std::string BodyPart(const std::string& joint) {
  std::string side, rest = joint;
  if (rest.rfind("l_", 0) == 0) side = "left ";
  if (rest.rfind("r_", 0) == 0) side = "right ";
  if (!side.empty()) rest = rest.substr(2);
  const std::string part = rest.substr(0, rest.find('_'));
  if (part == "humeral") return side + "upper arm";
  if (part.empty()) return "arm";
  return side + part;
}

// enough significant digits that a value just over its limit is told apart from it
// (FreezeWords.EachLimitInPlainWordsWithItsNumbers)
std::string Num(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", x);
  return b;
}
}  // namespace

std::string FreezeEvent::Plain() const {
  const std::string part = joint.empty() ? "arm" : BodyPart(joint);
  const std::string of = " (" + Num(value);
  const std::string bound = "; the limit is " + Num(threshold) + ").";
  switch (limit) {
    case SafetyLimit::kNone:
      return "The robot was stopped by hand.";
    case SafetyLimit::kJointError:
      return "The robot stopped: its " + part + " was held too far from where it aimed" + of +
             " rad" + bound;
    case SafetyLimit::kHandError:
      return "The robot stopped: its hand was pushed too far from where it aimed (" +
             Num(100 * value) + " cm; the limit is " + Num(100 * threshold) + ").";
    case SafetyLimit::kJointSpeed:
      return "The robot stopped: its " + part + " turned too fast" + of + " rad/s" + bound;
    case SafetyLimit::kHandSpeed:
      return "The robot stopped: its hand moved too fast" + of + " m/s" + bound;
  }
  return "The robot stopped.";
}

Controller::Controller(const robot::RobotModel& model, const ControlParams& params,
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
  unpushed_ = pushed_ = unread_ = vn_late_ = 0.0;
  drawn_back_ = false;
  // a new game: the press the offset sets, the partner leading
  press_ = params_.stiffness * params_.offset;
  // resumed from a freeze while pushed: the target set for the push the frozen hand bore,
  // not grown in from nothing (SessionTest.AResumeWhilePushedDoesNotFreezeAgainAtOnce)
  start_push_ = resume_push_;
  resume_push_ = 0.0;
  if (start_push_ > 0) press_ = std::clamp(start_push_, params_.press_min, params_.press_max);
  lead_ = 1.0;
  side_error_ = 0.0;
  push_fast_ = push_slow_ = press_;
  depth_held_ = false;
  taken_.fill(0.0);
  // while the offset grows in, the hand moves out by itself: not the partner's motion
  settle_until_ = t + params_.offset_ramp;
}

void Controller::ReplaceLearner(learning::Learner learner) {
  learner.SetParams(learner_.Params());  // throws, changing nothing
  learner_ = std::move(learner);
  learner_.Restart();
  has_next_ = false;
}

void Controller::Resume() {
  if (status_.mode != Mode::kFrozen) return;
  started_ = false;  // the next Update starts from the hand where it is
  resume_push_ = std::clamp(status_.push, 0.0, params_.press_max);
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

double Controller::Ramp(double t) const {
  if (status_.mode == Mode::kFrozen) return 0.0;
  return params_.offset_ramp > 0 ? core::Smoothstep((t - t_start_) / params_.offset_ramp) : 1.0;
}

// a late follower drags on the pair's motion along the normal like a damper: a stiffer spring
// shortens the hand's lag behind the loop at about the same force
// (PartnerZooTest.TheRobotCarriesTheLoopLedBeforeOn/circle_late300ms_seed1)
double Controller::Kept() const {
  return depth_held_ ? 1.0 - lead_ : 0.0;
}

double Controller::NormalStiffness() const {
  return params_.stiffness + Kept() * (params_.lead_stiffness - params_.stiffness);
}

double Controller::PressScale() const {
  const double nominal = params_.stiffness * params_.offset;
  return nominal > 0 ? press_ / nominal : 1.0;
}

void Controller::Learn(double t) {
  // the hand's mean over the period, less the depth that was the partner's press
  const Eigen::Vector3d mean = sum_ / static_cast<double>(period_cycles_);
  sum_.setZero();
  cycle_ = 0;
  if (status_.mode != Mode::kPlaying) return;
  // the wall time of the learner's step (shown, never used: the game stays deterministic)
  const auto learn0 = std::chrono::steady_clock::now();
  if (!learner_.Observe(mean)) return;
  // how far the last one-step prediction was from the sample it predicted
  if (has_next_) {
    status_.prediction_error = (mean - next_).norm();
    // the learner's surprise along the normal, as far as it saw the depth, of late
    taken_[taken_next_] = (1.0 - own_normal_) * (mean - next_).dot(Forward());
    taken_next_ = (taken_next_ + 1) % taken_.size();
  }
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
  // hand, the hand's lag behind a loop it leads alone would be fed back and slow the loop
  // (SessionTest.WhenThePartnerFollowsTheRobotCarriesTheLoopOn)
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

bool Controller::TripLimit(double t) {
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
                                          const Eigen::VectorXd& qd, const robot::LinkFrames& X_WL,
                                          const Eigen::Vector3d& face_W) {
  // the hand as it is; a first cycle (re)starts the game from there
  Sense(t, qd, X_WL);
  if (!started_) Start(t, x_);
  // the suggestion: the learner's period, the knots, the contact along the normal
  Accumulate(t);
  Suggestion s = Suggest(t);
  EstimateContact(t, s);
  AimHand(s, X_WL);
  // the partner: lost when nobody pushes, found again when the held hand is pushed back
  WatchPartner(t, s);
  // the arm, the safety limits, the torques
  ArmColumns(q, qd);
  CheckLimits(t, q, &s);
  HandTorques(X_WL, s);
  NullSpaceTorques(X_WL);
  GazeTorques(X_WL, q, qd, face_W);
  if (!tau_.allFinite()) tau_.setZero();  // never hand Bullet a NaN (the state was bad)
  return tau_;
}

void Controller::Sense(double t, const Eigen::VectorXd& qd, const robot::LinkFrames& X_WL) {
  const Eigen::Isometry3d& X_WC = X_WL[static_cast<size_t>(center_link_)];
  kin_.PointJacobian(X_WL, center_link_, Eigen::Vector3d::Zero(), &J_);
  x_ = X_WC.translation();
  v_ = J_.topRows<3>() * qd;
  w_ = J_.bottomRows<3>() * qd;
  n_ = X_WC.linear().col(2);
  shoulder_ = X_WL[static_cast<size_t>(shoulder_link_)].translation();
  status_.t = t;
  status_.hand = x_;
  status_.hand_v = v_;
  status_.shifted = false;
  status_.learned = false;
}

void Controller::Accumulate(double t) {
  // the hand, the suggestion in what the learner must not take from it
  const Eigen::Vector3d f = Forward();
  const Eigen::Vector3d e = x_ - status_.suggested;
  const double depth = e.dot(f);
  sum_ += x_ - own_normal_ * depth * f - own_side_ * (e - depth * f);
  if (++cycle_ >= period_cycles_) Learn(t);
}

Suggestion Controller::Suggest(double t) {
  Suggestion s;
  if (status_.mode == Mode::kFrozen) {
    s.p = hold_;
  } else {
    // a depth that is the partner's press does not translate the knots
    const double normal_share = params_.press_tau > 0 ? lead_ : 1.0;
    s = knots_.Update(t, x_, status_.mode == Mode::kPlaying, normal_share);
  }
  status_.suggested = s.p;
  if (s.shifted) {
    status_.shifted = true;
    ++status_.shifts;
    saccade_until_ = t + params_.saccade_dwell;
  }
  return s;
}

// Along the palm's normal a change of the hand's depth is either the partner's press or the
// partner moving the pair; the hand alone cannot tell them apart (docs/game.md). Who leads:
// a partner that leads pulls the hand off its suggestion sideways, one that follows lets it
// go where it is led, so the partner's share of the lead rises with the sideways tracking
// error and fades while the hand follows. Along the normal the robot keeps the taught depth
// only once a partner that agrees with its loop presses otherwise: it has stopped leading
// and only presses (PartnerZooTest.TheRobotCarriesTheLoopLedBeforeOn); a leader that keeps its
// press is followed in and out as before
// (SessionTest.ThePaperSessionFollowsTheDriftWithFewTranslations).
void Controller::EstimateContact(double t, const Suggestion& s) {
  const Eigen::Vector3d f = Forward();
  if (params_.press_tau <= 0) {
    // the paper's scheme: a fixed offset, the learner sees the hand
    press_ = params_.stiffness * params_.offset;
    own_normal_ = own_side_ = 0.0;
    return;
  }
  if (status_.mode != Mode::kPlaying) return;
  // who leads: the sideways tracking error, low-passed, against the robot's own
  const Eigen::Vector3d e = x_ - s.p;
  const double side = (e - e.dot(f) * f).norm();
  side_error_ += std::min(dt_ / kLeadWindow, 1.0) * (side - side_error_);
  const double evidence = std::clamp(side_error_ / params_.lead_error - 1.0, 0.0, 1.0);
  // the loop drawing the palm back, now or within a late follower's delay: its press lapses
  const double vn = s.v.dot(f);
  vn_late_ += std::min(dt_ / kLateWindow, 1.0) * (vn - vn_late_);
  drawn_back_ = std::min(vn, vn_late_) < -kDrawnBack;
  const double tau = evidence > lead_ ? params_.lead_rise : params_.lead_fall;
  lead_ += std::min(dt_ / tau, 1.0) * (evidence - lead_);
  if (s.shifted) lead_ = 1.0;
  // a change of the press: the push low-passed fast against slow
  push_fast_ += std::min(dt_ / kPushFast, 1.0) * (status_.push - push_fast_);
  push_slow_ += std::min(dt_ / kPushSlow, 1.0) * (status_.push - push_slow_);
  const bool pressing = std::abs(push_fast_ - push_slow_) > params_.press_step;
  // the depth kept from a change of the press while the robot leads; what the new press
  // moved the pair before it was told from a move goes back
  if (lead_ > 0.5) {
    depth_held_ = false;
  } else if (pressing && !depth_held_) {
    depth_held_ = true;
    TakeBack();
  }
  // the press the target is set for: the push low-passed, within a band about K x offset
  // while the pair follows the hand's depth (a firmer or lighter press then moves the pair,
  // which the learner sees), widening to the partner's own press as the depth is kept
  const double keep = Kept();
  const double nominal = params_.stiffness * params_.offset;
  const double band = params_.stiffness * params_.depth_max;
  const double lo = nominal - band + keep * (params_.press_min - nominal + band);
  const double hi = nominal + band + keep * (params_.press_max - nominal - band);
  // nothing is learnt of the press while the offset grows in, while nobody pushes, or
  // without an offset
  const bool settling = t < settle_until_ || unpushed_ > 0 || nominal <= 0 ||
                        status_.push < params_.lost_push * PressScale();
  if (!settling)
    press_ += std::min(dt_ / params_.press_tau, 1.0) * (std::clamp(status_.push, lo, hi) - press_);
  // what the learner takes from the suggestion instead of the hand: the depth kept (it is
  // press), all of it while the offset grows in and while nobody pushes (the hand moves out
  // by itself); sideways own_share of the lag behind a loop the robot leads
  own_normal_ = settling ? 1.0 : keep;
  own_side_ = params_.own_share * (1.0 - lead_);
  status_.press = press_;
  status_.partner_leads = lead_;
  status_.depth_held = depth_held_;
}

void Controller::TakeBack() {
  double run = 0.0;
  for (const double n : taken_) run += n;
  taken_.fill(0.0);
  const Eigen::Vector3d d = -run * Forward();
  knots_.Translate(d);
  learner_.Shift(d);
  has_next_ = false;
  ++status_.taken_back;
}

void Controller::AimHand(const Suggestion& s, const robot::LinkFrames& X_WL) {
  (void)X_WL;
  const Eigen::Vector3d f = Forward();
  normal_stiffness_ = NormalStiffness();
  // the offset grows in: from nothing, or after a resume from the push the frozen hand bore
  const double r = Ramp(status_.t);
  const double depth = start_push_ > 0 ? ((1.0 - r) * start_push_ + r * press_) / normal_stiffness_
                                       : r * (press_ / normal_stiffness_);
  Eigen::Vector3d target = s.p + depth * f;
  const Eigen::Vector3d reach = target - shoulder_;
  beyond_ = reach.norm() > params_.max_reach;
  // the loop itself out of reach, not only its press's offset at the loop's front
  loop_beyond_ = (s.p - shoulder_).norm() > params_.max_reach;
  if (beyond_) target = shoulder_ + reach * (params_.max_reach / reach.norm());
  status_.target = target;
  status_.push = normal_stiffness_ * (target - x_).dot(f);
}

void Controller::WatchPartner(double t, const Suggestion& s) {
  if (status_.mode == Mode::kPlaying && params_.lost_detection && Ramp(t) >= 1.0) {
    // the push weakens: remember where the game was, and watch the hand
    if (status_.push < params_.weak_push * PressScale()) {
      if (!weak_) {
        weak_ = true;
        weak_from_ = s.p;
      }
    } else {
      weak_ = false;
    }
    // nobody pushes back: the hand near its full offset for lost_seconds; or the knots have
    // run out of reach (the push estimated there is the arm's shortfall, not a partner's);
    // a loop whose front only brings the offset out of reach is pressed there, not lost
    // (GuiDrivenView.GTakesTheHandADragLeadsAndAfterTheReleaseTheRobotCarriesTheLoopOn)
    const bool unpushed = status_.push < params_.lost_push * PressScale() || loop_beyond_;
    // a late follower's press lapses while the robot's loop draws the palm back: the push is
    // not read there, for at most kDrawnBackMax
    // (PartnerZooTest.AFollowerWhoLetsGoWhileTheRobotLeadsIsNotChased)
    const bool drawn_back = depth_held_ && lead_ < 0.5 && drawn_back_;
    unread_ = unpushed && drawn_back ? unread_ + dt_ : 0.0;
    const bool read = !drawn_back || unread_ > kDrawnBackMax;
    unpushed_ = unpushed ? unpushed_ + (read ? dt_ : 0.0) : 0.0;
    if (unpushed_ >= params_.lost_seconds) LoseTrack(t, s);
  } else if (status_.mode == Mode::kLost) {
    // the push must come back once the hand has settled where it holds (while it glides
    // there, lagging its target reads as a push): someone pushes the settled hand back by
    // resume_push / K, as long as resume_seconds
    const bool settled =
        knots_.Smoothing().norm() < 0.1 * params_.offset + 1e-3 && v_.norm() < kSettledSpeed;
    if (!has_settled_ && settled) {
      has_settled_ = true;
      settled_at_ = x_;
    }
    const double back = has_settled_ ? (settled_at_ - x_).dot(Forward()) : 0.0;
    if (has_settled_ && back > params_.resume_push / params_.stiffness) {
      pushed_ += dt_;
      if (pushed_ >= params_.resume_seconds) TakeUpAgain(t);
    } else {
      pushed_ = 0.0;
    }
  }
}

void Controller::LoseTrack(double t, const Suggestion& s) {
  const Eigen::Vector3d f = Forward();
  status_.mode = Mode::kLost;
  ++status_.losses;
  // where the game was, kept within reach with the offset: where the push weakened (the hand
  // has run forward since); where the loop has got while the robot led it with the depth
  // kept (the hand ran nowhere, and a loss told late is far along the loop)
  const double offset = press_ / params_.stiffness;
  hold_ = weak_ && !depth_held_ ? weak_from_ : s.p;
  const Eigen::Vector3d r = hold_ + offset * f - shoulder_;
  if (r.norm() > params_.max_reach)
    hold_ = shoulder_ + r * (params_.max_reach / r.norm()) - offset * f;
  knots_.SetKnots({t}, {hold_}, t);  // glide back to where the game was
  pushed_ = 0.0;
  weak_ = false;
  has_settled_ = false;
}

void Controller::TakeUpAgain(double t) {
  status_.mode = Mode::kPlaying;
  // the partner is still pushing the hand back into the game, all depth: a restarted learner
  // would extrapolate that (SessionTest.APartnerThatLetsGoIsNotChasedAndTheGameResumes)
  settle_until_ = t + kResumeSettle;
  lead_ = 1.0;
  learner_.Restart();
  has_next_ = false;
  knots_.SetKnots({t}, {x_}, t);
  cycle_ = 0;
  sum_.setZero();
  unpushed_ = 0.0;
  weak_ = false;
}

void Controller::ArmColumns(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  // the arm's part of the Jacobian (kept between cycles: no allocation per cycle)
  const int na = static_cast<int>(arm_.size());
  const Eigen::VectorXd& q_ref = status_.mode == Mode::kFrozen ? q_hold_ : q_rest_;
  for (int i = 0; i < na; ++i) {
    const int k = arm_[static_cast<size_t>(i)];
    Jv_.col(i) = J_.col(k).head<3>();
    qa_(i) = q(k);
    qda_(i) = qd(k);
    qr_(i) = q_ref(k);
  }
  JJt_ = Jv_ * Jv_.transpose();
  // a freeze holds the posture it came in: the first cycle's
  if (status_.mode == Mode::kFrozen && hold_posture_pending_) {
    q_hold_ = q;
    qr_ = qa_;
    hold_posture_pending_ = false;
  }
}

void Controller::CheckLimits(double t, const Eigen::VectorXd& q, Suggestion* s) {
  if (status_.mode == Mode::kFrozen) return;
  const Eigen::Vector3d& target = status_.target;
  // the joint step toward the target (damped, so it stays finite near singularities)
  dq_.noalias() =
      Jv_.transpose() *
      (JJt_ + kStepDamping * kStepDamping * Eigen::Matrix3d::Identity()).ldlt().solve(target - x_);
  status_.joint_error = 0.0;
  status_.joint_speed = 0.0;
  joint_error_dof_ = joint_speed_dof_ = arm_.front();
  for (int i = 0; i < static_cast<int>(arm_.size()); ++i) {
    const int k = arm_[static_cast<size_t>(i)];
    if (!(std::abs(dq_(i)) <= status_.joint_error)) {
      status_.joint_error = std::abs(dq_(i));
      joint_error_dof_ = k;
    }
    if (!(std::abs(qda_(i)) <= status_.joint_speed)) {
      status_.joint_speed = std::abs(qda_(i));
      joint_speed_dof_ = k;
    }
  }
  status_.hand_error = (target - x_).norm();
  status_.hand_speed = v_.norm();
  if (!TripLimit(t)) return;
  // frozen this cycle: hold where the hand is, in the posture it came in
  s->p = hold_;
  s->v.setZero();
  status_.target = hold_;
  q_hold_ = q;
  qr_ = qa_;
  hold_posture_pending_ = false;
}

void Controller::HandTorques(const robot::LinkFrames& X_WL, const Suggestion& s) {
  const Eigen::Vector3d f = Forward();
  kin_.GravityCompensation(X_WL, gravity_, &tau_);
  // integral action on the sideways tracking error: the palm's orientation servo and the
  // arm's dynamics leave the hand behind a suggestion it leads alone
  if (status_.mode == Mode::kPlaying && params_.integral_gain > 0) {
    Eigen::Vector3d e = s.p - x_;
    e -= e.dot(f) * f;
    integral_ = (1.0 - dt_ / params_.integral_leak) * integral_ + dt_ * e;
    const double cap = params_.integral_max / (params_.integral_gain);
    if (integral_.norm() > cap) integral_ *= cap / integral_.norm();
  } else {
    integral_.setZero();
  }
  // the spring, stiffer along the normal while the robot leads with the depth kept
  const Eigen::Vector3d e = status_.target - x_;
  const double k_n = normal_stiffness_ - params_.stiffness;
  const Eigen::Vector3d F = params_.stiffness * e + k_n * e.dot(f) * f +
                            params_.damping * (s.v - v_) +
                            (1.0 - lead_) * params_.integral_gain * integral_;
  tau_ += J_.topRows<3>().transpose() * F;
}

void Controller::NullSpaceTorques(const robot::LinkFrames& X_WL) {
  // the palm's orientation, the pull toward the rest (or frozen) posture, damped, and the
  // soft springs near the joint limits, in the null space of the hand's position
  const Eigen::Vector3d M =
      params_.palm_stiffness * n_.cross(Forward()) - params_.palm_damping * w_;
  const int na = static_cast<int>(arm_.size());
  posture_ = params_.posture_stiffness * (qr_ - qa_) - params_.posture_damping * qda_;
  for (int i = 0; i < na; ++i) {
    const int k = arm_[static_cast<size_t>(i)];
    double t_k = J_.col(k).tail<3>().dot(M);
    const double lo = lower_(k) + params_.limit_zone, hi = upper_(k) - params_.limit_zone;
    if (qa_(i) < lo) t_k += params_.limit_stiffness * (lo - qa_(i));
    if (qa_(i) > hi) t_k -= params_.limit_stiffness * (qa_(i) - hi);
    secondary_(i) = t_k;
  }
  if (params_.decouple) {
    // dynamically consistent (Khatib): N^T = I - J^T Lambda J M^-1, Lambda = (J M^-1 J^T)^-1
    // the hand's operational mass; a torque N^T tau gives the hand no acceleration
    // (ControllerTest.TheNullSpaceTorquesLeaveTheHandWhereItIs)
    secondary_ += posture_;
    kin_.MassMatrix(X_WL, arm_, &M_);
    ldlt_.compute(M_);
    MinvJt_.noalias() = ldlt_.solve(Jv_.transpose());
    const Eigen::Matrix3d Lambda =
        (Jv_ * MinvJt_ + kProjectorDamping * kProjectorDamping * Eigen::Matrix3d::Identity())
            .inverse();
    const Eigen::Vector3d f_hand = Lambda * (MinvJt_.transpose() * secondary_);
    pull_.noalias() = secondary_ - Jv_.transpose() * f_hand;
  } else {
    // kinematic: the posture through I - J+ J, the orientation and the limits unprojected
    Jpinv_.noalias() =
        Jv_.transpose() *
        (JJt_ + kProjectorDamping * kProjectorDamping * Eigen::Matrix3d::Identity()).inverse();
    JpinvJ_.noalias() = Jpinv_ * Jv_;
    Nt_ = Eigen::MatrixXd::Identity(na, na) - JpinvJ_.transpose();
    pull_.noalias() = Nt_ * posture_;
    pull_ += secondary_;
  }
  for (int i = 0; i < na; ++i) tau_(arm_[static_cast<size_t>(i)]) += pull_(i);
}

void Controller::GazeTorques(const robot::LinkFrames& X_WL, const Eigen::VectorXd& q,
                             const Eigen::VectorXd& qd, const Eigen::Vector3d& face_W) {
  // the hand, or the partner's face during a saccade and while the partner is lost
  if (status_.mode != Mode::kFrozen) {
    const bool face = status_.t < saccade_until_ || status_.mode == Mode::kLost;
    status_.gaze = face ? GazeTarget::kFace : GazeTarget::kHand;
    status_.gaze_point = face ? face_W : x_;
    gaze_.Targets(X_WL, status_.gaze_point, params_.gaze_head_share, &gaze_q_);
  }
  auto pd = [&](int k, double kp, double kd) { tau_(k) += kp * (gaze_q_(k) - q(k)) - kd * qd(k); };
  pd(gaze_.Neck().pan_dof, params_.neck_kp, params_.neck_kd);
  pd(gaze_.Neck().tilt_dof, params_.neck_kp, params_.neck_kd);
  for (const PanTilt& e : {gaze_.LeftEye(), gaze_.RightEye()}) {
    pd(e.pan_dof, params_.eye_kp, params_.eye_kd);
    pd(e.tilt_dof, params_.eye_kp, params_.eye_kd);
  }
}

}  // namespace sticky::control
