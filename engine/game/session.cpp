#include "sticky/game/session.h"

#include <cmath>
#include <cstdio>

#include "sticky/sim/ik.h"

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
  // stored speed and direction (the learner's own defaults, 0.04 and 0.1, let the loop's
  // speed wander; measured: 2 cm median from the taught loop at about its speed with these)
  p.gs = 0.3;
  p.gd = 0.5;
  return p;
}

Session::Session(const sim::RobotModel& model, const SessionConfig& config)
    : model_(model),
      config_(config),
      palm_link_(model.LinkIndex("l_palm")),
      center_link_(model.LinkIndex("l_palm_center")),
      rng_(config.seed) {
  config_.control.Validate();
  config_.learner.Validate();
  if (!(config_.tremor >= 0 && config_.tremor < 0.05))
    throw learning::ParamError("tremor = " + std::to_string(config_.tremor) +
                               " m is out of range [0, 0.05)");
  if (config_.log_every < 1) throw learning::ParamError("log_every must be at least 1");
  world_ = std::make_unique<sim::World>(model_);
  script_ = std::make_unique<scenarios::PartnerScript>(
      config_.scenario, config_.partner.radius, config_.partner.stiffness, config_.partner_csv);

  // the rest posture: the palm at the start point, facing forward, far from the limits
  sim::IkParams ikp;
  ikp.restarts = 0;
  const sim::Ik ik(model_, ikp);
  sim::IkTarget target;
  target.link = center_link_;
  target.p_WT = StartPoint(config_.scenario);
  target.normal_weight = 0.3;
  target.n_WT = config_.control.Forward();
  const sim::IkResult rest = ik.SolveComfortable(target, model_.MidRange(), 64);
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
  command_ = script_->Step(sense, dt);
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

  // totals (the derived ones are worked out in GetSummary)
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
  row_.prototypes = controller_->GetLearner().memory().Size();
  row_.push = st.push;
  window_steps_ = window_contact_ = window_shifts_ = 0;
  window_force_ = 0;
  return true;
}

Summary Session::GetSummary() const {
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
  s.prototypes = controller_->GetLearner().memory().Size();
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
