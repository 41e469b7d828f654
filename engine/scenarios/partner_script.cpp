#include "sticky/scenarios/partner_script.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "sticky/core/error.h"
#include "sticky/core/math.h"
#include "sticky/io/trajectory.h"
#include "sticky/scenarios/paths.h"

namespace sticky::scenarios {
namespace {

// the running mean of the palm while leading (s)
constexpr double kStanceSeconds = 6.0;
// the low-pass of how much nearer the palm has come, following (s)
constexpr double kNearerSeconds = 3.0;
// m: following, a hand this near the palm's centre (sideways) is left where it is
constexpr double kBeside = 0.02;

// the part of d sideways to the unit normal n, at most `limit` long
Eigen::Vector3d ClampSideways(const Eigen::Vector3d& d, const Eigen::Vector3d& n, double limit) {
  Eigen::Vector3d side = d - n * n.dot(d);
  const double len = side.norm();
  if (len > limit) side *= limit / len;
  return side;
}

constexpr double kTwoPi = 6.28318530717958647692;
constexpr double kRelease = 0.2;         // s, a shove's release back to following
constexpr double kJoin = 0.5;            // s of a looping recording bent toward its start
constexpr double kDiffStep = 1e-4;       // s, central difference of the path for v_T
constexpr double kReach = 2.0;           // m, no recorded point beyond this in any coordinate
constexpr int kNearestSamples = 720;     // points of a lap searched for the one nearest the palm
constexpr double kNearestMoving = 0.02;  // m/s: a palm this fast has a way to go
constexpr double kNearestTurn = 0.05;    // m: what going against the palm costs, as a distance

using core::Smoothstep;
using core::SmoothstepSlope;

bool Finite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

}  // namespace

PartnerScript::PartnerScript(const Scenario& s, double hand_radius, double stiffness,
                             const std::string& csv_override)
    : scenario_(s), radius_(hand_radius), stiffness_(stiffness) {
  if (!(std::isfinite(hand_radius) && hand_radius > 0))
    throw core::ArgumentError("partner hand radius must be positive and finite");
  if (!(std::isfinite(stiffness) && stiffness > 0))
    throw core::ArgumentError("partner coupling stiffness must be positive and finite");
  // a scenario built in code rather than parsed: what the arithmetic below relies on
  if (scenario_.segments.empty()) throw ScenarioError(scenario_.source + ": no segments");
  for (size_t k = 0; k < scenario_.segments.size(); ++k) {
    const Segment& seg = scenario_.segments[k];
    const bool ordered = k == 0 ? seg.at == 0 : seg.at > scenario_.segments[k - 1].at;
    const bool finite = std::isfinite(seg.at) && std::isfinite(seg.blend) && seg.blend >= 0 &&
                        seg.path.period > 0 && std::isfinite(seg.path.speed) &&
                        Finite(seg.path.center) && (!seg.drift_to || seg.drift_seconds > 0);
    if (!ordered || !finite)
      throw ScenarioError(scenario_.source + ": segment " + std::to_string(k + 1) +
                          " is out of order or has an invalid value (check it with "
                          "ParseScenario's rules)");
  }
  plan_.resize(scenario_.segments.size());

  // the recordings, each file read once
  std::map<std::string, int> loaded;
  for (size_t k = 0; k < scenario_.segments.size(); ++k) {
    Segment& seg = scenario_.segments[k];
    if (seg.mode != PartnerMode::kLead || seg.path.kind != PathKind::kCsv) continue;
    const std::string where = scenario_.source + ":" + std::to_string(seg.line) + ": segment " +
                              std::to_string(k + 1) + ": ";
    if (seg.path.csv.empty()) seg.path.csv = csv_override;
    if (seg.path.csv.empty())
      throw ScenarioError(where +
                          "path = \"csv\" plays a recording but names none: give csv = "
                          "\"file.csv\" in the scenario or --partner-csv on the command line");
    auto found = loaded.find(seg.path.csv);
    if (found == loaded.end()) {
      io::Trajectory tr;
      try {
        tr = io::ReadTrajectoryCsv(seg.path.csv);
      } catch (const io::InputError& e) {
        throw ScenarioError(where + "recording " + e.what());
      }
      if (tr.size() < 2)
        throw ScenarioError(where + "recording " + seg.path.csv +
                            " has a single row: a path needs at least two");
      Recording rec;
      rec.mean = Eigen::Vector3d::Zero();
      for (size_t i = 0; i < tr.size(); ++i) {
        rec.t.push_back(tr.t[i] - tr.t.front());
        rec.p.push_back(tr.p[i]);
        rec.mean += tr.p[i];
      }
      rec.mean /= static_cast<double>(tr.size());
      rec.join = std::min(kJoin, rec.t.back() / 4.0);
      found = loaded.emplace(seg.path.csv, static_cast<int>(recordings_.size())).first;
      recordings_.push_back(std::move(rec));
    }
    plan_[k].recording = found->second;
    // every point of the moved recording, at the drift's start and end, within reach
    const Recording& rec = recordings_[static_cast<size_t>(found->second)];
    const Eigen::Vector3d base = seg.path.recenter ? seg.path.center : rec.mean;
    const Eigen::Vector3d shift = seg.CenterAt(1e300) - seg.path.center;
    double worst = 0;
    for (const auto& p : rec.p) {
      const Eigen::Vector3d q = base + seg.path.scale * (p - rec.mean);
      worst = std::max({worst, q.cwiseAbs().maxCoeff(), (q + shift).cwiseAbs().maxCoeff()});
    }
    if (worst > kReach) {
      char metres[32];
      std::snprintf(metres, sizeof metres, "%.4g", worst);
      throw ScenarioError(where + "recording " + seg.path.csv + " reaches " + metres +
                          " m from the robot after recentring and scaling (at most 2 m; a "
                          "recording in millimetres needs scale = 0.001)");
    }
  }

  // the phase: each segment ramps the rate from where it was to its own over its blend (the
  // last lead rate carried through other modes)
  double rate = 0;
  for (size_t k = 0; k < plan_.size(); ++k) {
    const Segment& seg = scenario_.segments[k];
    Plan& plan = plan_[k];
    if (seg.mode == PartnerMode::kLead) {
      const double period =
          plan.recording >= 0
              ? recordings_[static_cast<size_t>(plan.recording)].t.back() * seg.path.time_scale
              : seg.path.period;
      rate = seg.path.direction * seg.path.speed / period;
    }
    plan.rate = rate;
    if (k == 0) {
      plan.rate0 = rate;
    } else {
      const double end = seg.at - scenario_.segments[k - 1].at;
      plan.rate0 = RateIn(k - 1, end);
      plan.phase0 = PhaseIn(k - 1, end);
    }
  }

  // before any valid sense: the hand pressing on the first path point (or the default palm)
  const Segment& first = scenario_.segments.front();
  const Eigen::Vector3d c =
      first.mode == PartnerMode::kLead ? PathPoint(0, 0.0) : PathSpec{}.center;
  last_.p_WT = c + Eigen::Vector3d::UnitZ() * (radius_ - scenario_.PushOf(0) / stiffness_);
  last_.mode = first.mode;
  last_.path_point = c;
}

double PartnerScript::RateIn(size_t k, double tau) const {
  const Plan& p = plan_[k];
  const double blend = scenario_.segments[k].blend;
  if (!(blend > 0) || tau >= blend) return p.rate;
  return p.rate0 + (p.rate - p.rate0) * Smoothstep(tau / blend);
}

double PartnerScript::PhaseIn(size_t k, double tau) const {
  // the integral of the rate ramp: smoothstep integrates to x^3 - x^4 / 2
  const Plan& p = plan_[k];
  const double blend = scenario_.segments[k].blend;
  if (!(blend > 0)) return p.phase0 + p.rate * tau;
  const double x = std::min(tau / blend, 1.0);
  const double ramp = x * x * x - 0.5 * x * x * x * x;
  return p.phase0 + blend * (p.rate0 * (x - ramp) + p.rate * ramp) +
         p.rate * std::max(tau - blend, 0.0);
}

double PartnerScript::Phase(double t) const {
  t = std::max(t, 0.0);
  const int k = scenario_.SegmentAt(t);
  return PhaseIn(static_cast<size_t>(k), t - scenario_.segments[static_cast<size_t>(k)].at);
}

Eigen::Vector3d PartnerScript::RecordingAt(const Recording& rec, const PathSpec& path,
                                           double phase) const {
  const double length = rec.t.back();
  const double tau =
      path.loop ? (phase - std::floor(phase)) * length : std::clamp(phase, 0.0, 1.0) * length;
  // linear between samples
  const auto it = std::upper_bound(rec.t.begin(), rec.t.end(), tau);
  const size_t j = std::clamp<size_t>(static_cast<size_t>(it - rec.t.begin()), 1, rec.t.size() - 1);
  const double f = std::clamp((tau - rec.t[j - 1]) / (rec.t[j] - rec.t[j - 1]), 0.0, 1.0);
  Eigen::Vector3d p = (1.0 - f) * rec.p[j - 1] + f * rec.p[j];
  // a loop's last moments bend toward the start so that the repeat does not jump
  if (path.loop && tau > length - rec.join)
    p += Smoothstep((tau - (length - rec.join)) / rec.join) * (rec.p.front() - rec.p.back());
  const Eigen::Vector3d base = path.recenter ? path.center : rec.mean;
  return base + path.scale * (p - rec.mean);
}

Eigen::Vector3d PartnerScript::PathPoint(int segment, double t) const {
  if (segment < 0 || segment >= static_cast<int>(plan_.size()))
    throw core::ArgumentError("no segment " + std::to_string(segment));
  const Segment& seg = scenario_.segments[static_cast<size_t>(segment)];
  if (seg.mode != PartnerMode::kLead)
    throw core::ArgumentError("segment " + std::to_string(segment) + " is " +
                              std::string(ModeName(seg.mode)) + ", not lead: it has no path");
  return PathAt(segment, t, Phase(t) + plan_[static_cast<size_t>(segment)].shift);
}

Eigen::Vector3d PartnerScript::PathAt(int segment, double t, double u) const {
  const Segment& seg = scenario_.segments[static_cast<size_t>(segment)];
  const Eigen::Vector3d c = seg.CenterAt(t);
  const PathSpec& p = seg.path;
  // the loop about its centre, then its plane tilted about x (top toward the partner)
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  switch (p.kind) {
    case PathKind::kCircle:
      d = Circle{Eigen::Vector3d::Zero(), p.radius, 1.0}.At(u);
      break;
    case PathKind::kEllipse: {
      const double a = kTwoPi * u;
      d = Eigen::Vector3d(p.radius * std::cos(a), p.radius_y * std::sin(a), 0);
      break;
    }
    case PathKind::kTorsionLoop:
      d = TorsionLoop{Eigen::Vector3d::Zero(), p.radius, p.height, 1.0}.At(u);
      break;
    case PathKind::kFigureEight: {
      // lemniscate of Gerono: through the centre at phase 0 and 1/2, lobes left and right
      const double a = kTwoPi * u;
      d = Eigen::Vector3d(p.radius * std::sin(a), p.radius * std::sin(a) * std::cos(a), 0);
      break;
    }
    case PathKind::kCsv: {
      const Recording& rec =
          recordings_[static_cast<size_t>(plan_[static_cast<size_t>(segment)].recording)];
      return RecordingAt(rec, p, u) + (c - p.center);
    }
  }
  if (p.tilt != 0) {
    const double ct = std::cos(p.tilt), st = std::sin(p.tilt);
    d = Eigen::Vector3d(d.x(), ct * d.y() - st * d.z(), st * d.y() + ct * d.z());
  }
  return c + d;
}

// follow: press lightly along the normal and yield sideways, the hand's target beside it
// where it is. A target fixed to the palm would pull the hand toward the palm's centre; with
// the friction sticking, that pull drags the palm along, the target with it: a runaway
// (PartnerScript.FollowPushesLightlyWhereThePalmGoes). v_T: sideways the hand's own velocity,
// along the normal the palm's. A hand felt farther than kBeside off (coming back from away) is
// brought to the palm. The touch is felt late as a whole (the palm against the hand as they
// were): the late palm against the hand now would read a steady lag as an offset and drag the
// palm back (PartnerScript.ALateFollowerYieldsSidewaysAndPressesLate).
PartnerScript::Target PartnerScript::Follow(int k, const PartnerSense& now) const {
  const PartnerSense& felt = felt_;
  const Eigen::Vector3d n = felt.normal_W.normalized();
  const double push = Push(k);
  const double push_f =
      std::clamp(push + scenario_.stance_stiffness * nearer_, 0.0, 3.0 * push + 5.0);
  const Eigen::Vector3d off = felt.hand_W - felt.palm_W;
  const Eigen::Vector3d off_side = off - n * n.dot(off);
  const Eigen::Vector3d back = off_side - ClampSideways(off, n, kBeside);
  const bool beside = off_side.norm() <= kBeside;
  // sideways the hand where it is now less what it is felt off by; along the normal the palm
  const Eigen::Vector3d hand_side = now.hand_W - n * n.dot(now.hand_W);
  const Eigen::Vector3d p =
      hand_side - back + n * (n.dot(felt.palm_W) + radius_ - push_f / stiffness_);
  const Eigen::Vector3d& v = beside ? now.hand_v_W : felt.palm_v_W;
  return {p, v - n * n.dot(v) + n * n.dot(felt.palm_v_W), felt.palm_W};
}

PartnerScript::Target PartnerScript::Raw(int k, const PartnerSense& s, const Eigen::Vector3d& n,
                                         double t) const {
  const Segment& seg = scenario_.segments[static_cast<size_t>(k)];
  const Plan& plan = plan_[static_cast<size_t>(k)];
  switch (seg.mode) {
    case PartnerMode::kLead: {
      const Eigen::Vector3d c = PathPoint(k, t);
      const Eigen::Vector3d v =
          (PathPoint(k, t + kDiffStep) - PathPoint(k, t - kDiffStep)) / (2.0 * kDiffStep);
      // a person keeps its hand on the middle of the palm: pulled back toward it by the
      // tangential part of the offset, and by its slow integral (recentre_): sticking friction
      // holds a proportional pull, and a lap's varying push and pull ratchet the contact off
      // the palm (PartnerScript.LeadKeepsTheHandOnTheMiddleOfThePalm)
      const Eigen::Vector3d d = s.palm_W - s.hand_W;
      const Eigen::Vector3d tangential = d - n * n.dot(d);
      const Eigen::Vector3d press = n * (radius_ - Push(k) / stiffness_);
      return {c + press + scenario_.recenter_gain * tangential + recentre_, v, c};
    }
    case PartnerMode::kFollow:
      return Follow(k, s);
    case PartnerMode::kAway:
      return {plan.palm0 + plan.n0 * (radius_ + seg.away_distance), Eigen::Vector3d::Zero(),
              s.palm_W};
    case PartnerMode::kShove: {
      const Eigen::Vector3d hold = plan.palm0 - plan.n0 * (seg.shove_distance - radius_);
      const double x = (t - seg.at - seg.shove_seconds) / kRelease;
      if (x <= 0) return {hold, Eigen::Vector3d::Zero(), s.palm_W};
      const Target follow = Follow(k, s);
      if (x >= 1) return follow;
      const Eigen::Vector3d gap = follow.p - hold;
      return {hold + Smoothstep(x) * gap,
              Smoothstep(x) * follow.v + SmoothstepSlope(x) / kRelease * gap, s.palm_W};
    }
  }
  return Follow(k, s);
}

PartnerScript::Target PartnerScript::Blended(int k, const PartnerSense& s, const Eigen::Vector3d& n,
                                             double t) const {
  const Segment& seg = scenario_.segments[static_cast<size_t>(k)];
  const Target raw = Raw(k, s, n, t);
  const double x = seg.blend > 0 ? (t - seg.at) / seg.blend : 1.0;
  if (x >= 1.0) return raw;
  // from the previous segment's command, itself still live (the first: the hand held still)
  const Target prev =
      k == 0 ? Target{hand0_, Eigen::Vector3d::Zero(), s.palm_W} : Blended(k - 1, s, n, t);
  const double w = Smoothstep(x), dw = SmoothstepSlope(x) / seg.blend;
  return {prev.p + w * (raw.p - prev.p), prev.v + w * (raw.v - prev.v) + dw * (raw.p - prev.p),
          prev.path_point + w * (raw.path_point - prev.path_point)};
}

void PartnerScript::StartPath(int k, double t, const Eigen::Vector3d& palm,
                              const Eigen::Vector3d& palm_v) {
  // the phase shift of the segment before carries on; a lead after another mode starts its
  // path where the hands are, as a person taking the lead does
  Plan& p = plan_[static_cast<size_t>(k)];
  p.shift = k > 0 ? plan_[static_cast<size_t>(k) - 1].shift : 0.0;
  const Segment& seg = scenario_.segments[static_cast<size_t>(k)];
  const bool after_other =
      k > 0 && scenario_.segments[static_cast<size_t>(k) - 1].mode != PartnerMode::kLead;
  if (seg.mode != PartnerMode::kLead || !after_other) return;
  // the nearest point, going the way the palm goes (a figure eight crosses itself)
  const double u0 = Phase(t);
  const double rate = RateIn(static_cast<size_t>(k), 0.0);
  const bool moving = palm_v.norm() > kNearestMoving;
  double best = 0.0, best_cost = 1e300;
  for (int i = 0; i < kNearestSamples; ++i) {
    const double du = static_cast<double>(i) / kNearestSamples;
    const Eigen::Vector3d c = PathAt(k, t, u0 + du);
    double cost = (c - palm).squaredNorm();
    if (moving) {
      const Eigen::Vector3d ahead = PathAt(k, t, u0 + du + kDiffStep * rate) - c;
      if (ahead.norm() > 0)
        cost += kNearestTurn * kNearestTurn * (1.0 - ahead.normalized().dot(palm_v.normalized()));
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = du;
    }
  }
  p.shift = best;
}

void PartnerScript::Recentre(const PartnerSense& s, const Eigen::Vector3d& n, double step,
                             bool integrate, Eigen::Vector3d* r) {
  if (integrate) {
    const Eigen::Vector3d d = s.palm_W - s.hand_W;
    *r += (step / kRecentreSeconds) * (d - n * n.dot(d));
  }
  *r -= n * n.dot(*r);
  if (r->norm() > kRecentreMax) *r *= kRecentreMax / r->norm();
}

void PartnerScript::SetPushOverride(double push_n) {
  if (std::isnan(push_n) || push_n > kMaxPush)
    throw core::ArgumentError("push = " + std::to_string(push_n) + " N is out of range [0, " +
                              std::to_string(kMaxPush) + "]");
  push_override_ = push_n >= 0 ? push_n : -1.0;
}

PartnerCommand PartnerScript::Step(const PartnerSense& sense, double dt) {
  const double t = std::isfinite(sense.t) ? std::max(sense.t, 0.0)
                                          : last_t_ + (std::isfinite(dt) && dt > 0 ? dt : 0.0);
  last_t_ = t;
  const bool valid = Finite(sense.palm_W) && Finite(sense.normal_W) && Finite(sense.palm_v_W) &&
                     Finite(sense.hand_W) && Finite(sense.hand_v_W) && sense.normal_W.norm() > 1e-9;
  if (!valid) return last_;
  const Eigen::Vector3d n = sense.normal_W.normalized();
  // what the partner feels now: the sense of `delay` seconds ago (the first one until then)
  if (scenario_.delay > 0) {
    felt_history_.push_back(sense);
    felt_history_.back().t = t;
    while (felt_history_.size() > 1 && felt_history_[1].t <= t - scenario_.delay + 1e-9)
      felt_history_.pop_front();
    felt_ = felt_history_.front();
  } else {
    felt_ = sense;
  }
  if (!have_hand0_) {
    hand0_ = sense.hand_W;
    have_hand0_ = true;
  }
  const int k = scenario_.SegmentAt(t);
  // the palm at each segment's start (also for segments passed over within one step)
  for (int j = 0; j <= k; ++j) {
    Plan& p = plan_[static_cast<size_t>(j)];
    if (p.started) continue;
    p.started = true;
    p.palm0 = sense.palm_W;
    p.n0 = n;
    StartPath(j, t, sense.palm_W, sense.palm_v_W);
  }
  const bool leading = scenario_.segments[static_cast<size_t>(k)].mode == PartnerMode::kLead;
  const double step = std::isfinite(dt) && dt > 0 ? dt : 0.0;
  // the palm's mean while leading: where the game is, for following
  if (!have_stance_) {
    stance_ = sense.palm_W;
    have_stance_ = true;
  } else if (leading) {
    stance_ += std::min(step / kStanceSeconds, 1.0) * (sense.palm_W - stance_);
  }
  // how much nearer than the game's place the palm has come, low-passed so that the partner
  // answers a drift of the pair, not the loop's own motion along the normal
  nearer_ = leading
                ? 0.0
                : nearer_ + std::min(step / kNearerSeconds, 1.0) *
                                (felt_.normal_W.normalized().dot(felt_.palm_W - stance_) - nearer_);
  // the recentring's integral: how far off the palm's middle the hand has been
  Recentre(sense, n, step, sense.in_contact && leading, &recentre_);
  const Target tg = Blended(k, sense, n, t);
  if (!Finite(tg.p) || !Finite(tg.v) || !Finite(tg.path_point)) return last_;
  last_.p_WT = tg.p;
  last_.v_WT = tg.v;
  last_.mode = scenario_.segments[static_cast<size_t>(k)].mode;
  last_.segment = k;
  last_.path_point = tg.path_point;
  return last_;
}

}  // namespace sticky::scenarios
