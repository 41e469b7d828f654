#include "sticky/game/session.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sticky/core/error.h"
#include "sticky/core/math.h"
#include "sticky/robot/ik.h"

namespace sticky::game {
namespace {

// the tremor's low-pass time constant (s)
constexpr double kTremorTau = 0.2;

// where the palm starts: the first lead segment's centre, else the default circle's
Eigen::Vector3d StartPoint(const scenarios::Scenario& s) {
  for (const auto& seg : s.segments)
    if (seg.mode == scenarios::PartnerMode::kLead) return seg.CenterAt(seg.at);
  return scenarios::PathSpec{}.center;
}

}  // namespace

learning::LearnerParams SessionConfig::GameLearnerParams() {
  learning::LearnerParams p;
  p.arbiter = false;
  // the robot leads on what it learnt once the partner follows: firmer pulls toward the
  // stored speed and direction than the learner's own defaults, which let the loop's speed
  // wander (SessionTest.WhenThePartnerFollowsTheRobotCarriesTheLoopOn)
  p.gs = 0.3;
  p.gd = 0.5;
  return p;
}

Session::Session(const robot::RobotModel& model, const SessionConfig& config)
    : model_(model),
      config_(config),
      palm_link_(model.LinkIndex("l_palm")),
      center_link_(model.LinkIndex("l_palm_center")),
      rng_(config.seed) {
  // the scenario's partner may have a tremor of its own
  if (config_.scenario.tremor >= 0) config_.tremor = config_.scenario.tremor;
  config_.control.Validate();
  config_.learner.Validate();
  if (!(config_.tremor >= 0 && config_.tremor < 0.05))
    throw core::ParamError("tremor = " + std::to_string(config_.tremor) +
                           " m is out of range [0, 0.05)");
  if (config_.log_every < 1) throw core::ParamError("log_every must be at least 1");
  world_ = std::make_unique<sim::World>(model_, config_.world);
  script_ = std::make_unique<scenarios::PartnerScript>(
      config_.scenario, config_.partner.radius, config_.partner.stiffness, config_.partner_csv);

  // the rest posture: the palm at the start point, facing forward, far from the limits
  robot::IkParams ikp;
  ikp.restarts = 0;
  const robot::Ik ik(model_, ikp);
  robot::IkTarget target;
  target.link = center_link_;
  target.p_WT = StartPoint(config_.scenario);
  target.normal_weight = 0.3;
  target.n_WT = config_.control.Forward();
  const robot::IkResult rest = ik.SolveComfortable(target, model_.MidRange(), 64);
  q_rest_ = rest.q;
  world_->SetJointState(q_rest_, Eigen::VectorXd::Zero(model_.NumDofs()));
  world_->Frames(&X_);
  const Eigen::Isometry3d& X_WC = X_[static_cast<size_t>(center_link_)];
  hand_ = std::make_unique<sim::PartnerHand>(
      *world_, X_WC.translation() + (config_.partner.radius + 1e-4) * X_WC.linear().col(2),
      config_.partner);
  controller_ =
      std::make_unique<control::Controller>(model_, config_.control, config_.learner, q_rest_,
                                            world_->Params().dt, world_->Params().gravity);
}

Session::~Session() = default;

double Session::Time() const {
  return world_->Time();
}

bool Session::Step() {
  const double t = world_->Time(), dt = world_->Params().dt;
  world_->Frames(&X_);
  world_->JointPositions(&q_);
  world_->JointVelocities(&qd_);
  const Eigen::VectorXd &q = q_, &qd = qd_;
  const Eigen::VectorXd& tau = controller_->Update(t, q, qd, X_, config_.scenario.stance.face);
  const control::ControlStatus& st = controller_->Status();

  // the partner: what it sees and feels, then where it pulls its hand
  const Eigen::Isometry3d& X_WC = X_[static_cast<size_t>(center_link_)];
  scenarios::PartnerSense sense;
  sense.t = t;
  sense.palm_W = X_WC.translation();
  sense.normal_W = X_WC.linear().col(2);
  sense.palm_v_W = st.hand_v;
  sense.hand_W = hand_->Position();
  sense.hand_v_W = hand_->Velocity();
  sense.in_contact = contact_.in_contact;
  // the script runs all the time, on the scenario's clock, so that it goes on from where it
  // is when a user hands the partner back
  if (scenario_speed_ == 1.0) {
    script_command_ = script_->Step(sense, dt);
  } else {
    scenarios::PartnerSense scripted = sense;
    scripted.t = t + scenario_offset_;
    script_command_ = script_->Step(scripted, dt * scenario_speed_);
    // a lead path's velocity is per second of the scenario's clock
    if (script_command_.mode == scenarios::PartnerMode::kLead)
      script_command_.v_WT *= scenario_speed_;
    scenario_offset_ += (scenario_speed_ - 1.0) * dt;
  }
  command_ = driver_ == PartnerDriver::kScript ? script_command_ : UserCommand(sense, dt);
  if (handover_t0_ >= 0) {
    const double x = (t - handover_t0_) / handover_seconds_;
    if (x >= 1.0) {
      handover_t0_ = -1;
    } else {
      // smoothstep from the command held at the handover
      const double w = core::Smoothstep(x), dw = core::SmoothstepSlope(x) / handover_seconds_;
      const Eigen::Vector3d gap = command_.p_WT - handover_from_.p_WT;
      command_.p_WT = handover_from_.p_WT + w * gap;
      command_.v_WT = w * command_.v_WT + dw * gap;
    }
  }
  if (config_.tremor > 0) {
    const double a = dt / kTremorTau;
    // stationary standard deviation `tremor`: the drive's scale is sqrt(2a - a^2)
    const double drive = config_.tremor * std::sqrt(a * (2.0 - a));
    for (int i = 0; i < 3; ++i) tremor_(i) += -a * tremor_(i) + drive * gauss_(rng_);
  }
  hand_->SetTarget(command_.p_WT + tremor_, command_.v_WT);

  world_->SetJointTorques(tau);
  hand_->ApplyCoupling();
  world_->Step();
  contact_ = sim::MeasureContact(*world_, palm_link_, *hand_);

  // totals (the derived ones are worked out in Summarize)
  Summary& s = summary_;
  ++s.steps;
  if (!q.allFinite() || !qd.allFinite() || !hand_->Position().allFinite() ||
      !std::isfinite(contact_.normal_force))
    s.finite = false;
  if (contact_.in_contact) {
    ++contact_steps_;
    force_sum_ += contact_.normal_force;
    force_sq_ += contact_.normal_force * contact_.normal_force;
  }
  s.force_max_n = std::max(s.force_max_n, contact_.normal_force);
  if (st.mode != control::Mode::kFrozen) {
    s.peak_joint_error = std::max(s.peak_joint_error, st.joint_error);
    s.peak_hand_error = std::max(s.peak_hand_error, st.hand_error);
    s.peak_joint_speed = std::max(s.peak_joint_speed, st.joint_speed);
    s.peak_hand_speed = std::max(s.peak_hand_speed, st.hand_speed);
  }
  if (st.freezes > static_cast<int>(s.freeze_events.size())) s.freeze_events.push_back(st.freeze);

  // the log window
  ++window_steps_;
  window_contact_ += contact_.in_contact ? 1 : 0;
  window_force_ += contact_.normal_force;
  window_shifts_ += st.shifted ? 1 : 0;
  if (window_steps_ < config_.log_every) return false;
  row_.t = world_->Time();
  row_.hand = st.hand;
  row_.partner = hand_->Position();
  row_.suggested = st.suggested;
  row_.force_n = window_force_ / window_steps_;
  row_.contact = static_cast<double>(window_contact_) / window_steps_;
  row_.partner_mode = command_.mode;
  row_.matched = st.matched;
  row_.knot_shift = window_shifts_;
  row_.gaze = st.gaze;
  row_.mode = st.mode;
  row_.prototypes = controller_->Learner().Memory().Size();
  row_.push = st.push;
  window_steps_ = window_contact_ = window_shifts_ = 0;
  window_force_ = 0;
  return true;
}

scenarios::PartnerCommand Session::UserCommand(const scenarios::PartnerSense& sense, double dt) {
  const bool normal_ok = sense.normal_W.allFinite() && sense.normal_W.norm() > 1e-9;
  const Eigen::Vector3d n = normal_ok ? sense.normal_W.normalized() : config_.control.Forward();
  const double k = config_.partner.stiffness;
  // a broken state (NaN) keeps the last command, as the script does
  if (!sense.palm_W.allFinite() || !sense.hand_W.allFinite()) return command_;
  if (!user_lead_) {
    scenarios::PartnerSense own = sense;
    own.t = std::max(sense.t - follow_t0_, 0.0);
    return user_follow_->Step(own, dt);
  }
  const double push = PartnerPush();
  if (!user_started_) {
    // from the centre the last command held the hand at
    user_filtered_ = command_.p_WT + n * (push / k);
    user_v_.setZero();
    user_started_ = true;
  }
  const Eigen::Vector3d before = user_filtered_;
  // the user's hand sticks: drawn back from the palm (a screen plane seen from the side runs
  // along the normal) it eases its press by kUserEase, never leaves the palm
  // (UserPartnerTest.AUserWhoDrawsBackEasesOffButKeepsTheContact)
  Eigen::Vector3d goal = user_point_;
  const double off = n.dot(goal - sense.palm_W) - config_.partner.radius;
  const double ease = kUserEase * push / k;
  if (off > ease) goal -= n * (off - ease);
  // nor draws the robot's palm beyond its arm's reach, where it is lost, not led
  // (UserPartnerTest.AUserCannotDrawThePalmBeyondTheArmsReach)
  const control::ControlParams& cp = config_.control;
  const double reach = cp.max_reach - cp.offset - kUserReachMargin;
  const Eigen::Vector3d palm = goal - n * config_.partner.radius;
  const Eigen::Vector3d arm = palm - controller_->Shoulder();
  if (reach > 0 && arm.norm() > reach)
    goal = controller_->Shoulder() + arm * (reach / arm.norm()) + n * config_.partner.radius;
  TrackUserPoint(goal, dt);
  // a person keeps its hand on the middle of the palm: the scripted lead's recentring, its
  // gain and its slow integral, so that the user's partner presses as the script's does
  const Eigen::Vector3d d = sense.palm_W - sense.hand_W;
  const Eigen::Vector3d tangential = d - n * n.dot(d);
  scenarios::PartnerScript::Recentre(sense, n, dt, sense.in_contact, &user_recentre_);
  scenarios::PartnerCommand c;
  c.p_WT = user_filtered_ - n * (push / k) + user_recentre_ +
           config_.scenario.recenter_gain * tangential;
  c.v_WT = dt > 0 ? Eigen::Vector3d((user_filtered_ - before) / dt) : Eigen::Vector3d::Zero();
  c.mode = scenarios::PartnerMode::kLead;
  c.segment = -1;
  c.path_point = user_filtered_ - n * config_.partner.radius;
  return c;
}

void Session::TrackUserPoint(const Eigen::Vector3d& goal, double dt) {
  if (!(dt > 0)) return;
  // toward the user's point over kUserTau, no faster than kUserMaxSpeed, and slowing in time
  // to stop there at kUserMaxAccel; the velocity changes by kUserMaxAccel at most
  const Eigen::Vector3d gap = goal - user_filtered_;
  const double dist = gap.norm();
  Eigen::Vector3d want = Eigen::Vector3d::Zero();
  if (dist > 0) {
    const double speed = std::min(
        {dist / std::max(kUserTau, dt), kUserMaxSpeed, std::sqrt(2.0 * kUserMaxAccel * dist)});
    want = gap * (speed / dist);
  }
  Eigen::Vector3d dv = want - user_v_;
  const double max_dv = kUserMaxAccel * dt;
  if (dv.norm() > max_dv) dv *= max_dv / dv.norm();
  user_v_ += dv;
  user_filtered_ += user_v_ * dt;
}

void Session::UserLead(const Eigen::Vector3d& centre_W) {
  if (!centre_W.allFinite()) return;
  if (!UserLeading()) {
    // the low-pass starts at the centre the running command holds (next step)
    user_started_ = false;
    user_recentre_.setZero();
    handover_t0_ = -1;
  }
  driver_ = PartnerDriver::kUser;
  user_lead_ = true;
  user_point_ = centre_W;
}

void Session::UserFollow() {
  if (driver_ == PartnerDriver::kUser && !user_lead_) return;
  // a follow segment of its own from now, the scenario's manner (its recentring, its stance)
  scenarios::Scenario follow;
  follow.name = "user-follow";
  follow.push = config_.scenario.push;
  follow.recenter_gain = config_.scenario.recenter_gain;
  follow.stance_stiffness = config_.scenario.stance_stiffness;
  follow.stance = config_.scenario.stance;
  scenarios::Segment seg;
  seg.at = 0;
  seg.mode = scenarios::PartnerMode::kFollow;
  seg.blend = 0;  // the handover blends
  follow.segments.push_back(seg);
  user_follow_ = std::make_unique<scenarios::PartnerScript>(follow, config_.partner.radius,
                                                            config_.partner.stiffness);
  user_follow_->SetPushOverride(script_->PushOverride());
  follow_t0_ = world_->Time();
  driver_ = PartnerDriver::kUser;
  user_lead_ = false;
  // no blend: the follower's target is where the hand is, pressing as the lead pressed; a
  // blend from the released point would hold the hand back there while the robot goes on
  handover_t0_ = -1;
}

void Session::ReturnToScript() {
  if (driver_ == PartnerDriver::kScript) return;
  driver_ = PartnerDriver::kScript;
  user_lead_ = false;
  user_follow_.reset();
  handover_from_ = command_;
  handover_t0_ = world_->Time();
  // the script may be far on (the user held the hand while its path went round): no faster
  // than kHandoverSpeed across the gap
  handover_seconds_ =
      std::max(kUserBlend, (script_command_.p_WT - command_.p_WT).norm() / kHandoverSpeed);
}

void Session::SetPartnerPush(double push_n) {
  script_->SetPushOverride(push_n);  // throws for a bad value
  if (user_follow_) user_follow_->SetPushOverride(push_n);
}

double Session::PartnerPush() const {
  if (driver_ == PartnerDriver::kUser)
    return script_->PushOverride() >= 0 ? script_->PushOverride() : config_.scenario.push;
  return script_->Push(config_.scenario.SegmentAt(ScenarioTime()));
}

void Session::SetScenarioSpeed(double speed) {
  if (!(speed > 0 && speed <= kMaxScenarioSpeed))
    throw core::ArgumentError("scenario speed " + std::to_string(speed) + " is out of range (0, " +
                              std::to_string(kMaxScenarioSpeed) + "]");
  scenario_speed_ = speed;
}

double Session::ScenarioTime() const {
  return world_->Time() + scenario_offset_;
}

Summary Session::Summarize() const {
  Summary s = summary_;
  const control::ControlStatus& st = controller_->Status();
  s.seconds = world_->Time();
  if (s.steps > 0) s.contact_fraction = static_cast<double>(contact_steps_) / s.steps;
  if (contact_steps_ > 0) {
    s.force_mean_n = force_sum_ / static_cast<double>(contact_steps_);
    s.force_rms_n = std::sqrt(force_sq_ / static_cast<double>(contact_steps_));
  }
  s.knot_shifts = st.shifts;
  s.freezes = st.freezes;
  s.losses = st.losses;
  s.prototypes = controller_->Learner().Memory().Size();
  s.matched_fraction =
      st.learner_steps > 0 ? static_cast<double>(st.matched_steps) / st.learner_steps : 0.0;
  return s;
}

std::string Session::CsvHeader() {
  return "t,hand_x,hand_y,hand_z,partner_x,partner_y,partner_z,suggested_x,suggested_y,"
         "suggested_z,force_n,contact,partner_mode,matched,knot_shift,gaze,frozen,prototypes,"
         "mode,push_n\n";
}

std::string Session::CsvRow(const LogRow& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%.3f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.4f,%.3f,%s,%d,%d,%s,%d,%zu,%s,"
                "%.4f\n",
                r.t, r.hand.x(), r.hand.y(), r.hand.z(), r.partner.x(), r.partner.y(),
                r.partner.z(), r.suggested.x(), r.suggested.y(), r.suggested.z(), r.force_n,
                r.contact, std::string(scenarios::ModeName(r.partner_mode)).c_str(),
                r.matched ? 1 : 0, r.knot_shift,
                r.gaze == control::GazeTarget::kFace ? "face" : "hand",
                r.mode == control::Mode::kFrozen ? 1 : 0, r.prototypes,
                std::string(control::ModeName(r.mode)).c_str(), r.push);
  return buf;
}

}  // namespace sticky::game
