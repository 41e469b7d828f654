#include "sticky/control/knots.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sticky::control {

KnotPath::KnotPath(double threshold, double decay, double dt)
    : threshold_(threshold), decay_(decay), dt_(dt) {
  Reset(Eigen::Vector3d::Zero());
}

void KnotPath::Reset(const Eigen::Vector3d& p) {
  t_.assign(1, 0.0);
  p_.assign(1, p);
  m_.setZero();
}

void KnotPath::SetKnots(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p,
                        double now) {
  assert(!t.empty() && t.size() == p.size());
  const Eigen::Vector3d before = Spline(now) + m_;
  t_ = t;
  p_ = p;
  m_ = before - Spline(now);
}

void KnotPath::Translate(const Eigen::Vector3d& d) {
  for (auto& k : p_) k += d;
  m_ -= d;
}

int KnotPath::Segment(double t) const {
  // the few knots make a linear scan the fastest
  int i = 0;
  while (i + 2 < static_cast<int>(t_.size()) && t >= t_[static_cast<size_t>(i) + 1]) ++i;
  return i;
}

Eigen::Vector3d KnotPath::Spline(double t) const {
  if (t_.size() == 1 || t <= t_.front()) return p_.front();
  if (t >= t_.back()) return p_.back();
  const size_t i = static_cast<size_t>(Segment(t));
  const double u = (t - t_[i]) / (t_[i + 1] - t_[i]);
  return p_[i] + u * (p_[i + 1] - p_[i]);
}

Eigen::Vector3d KnotPath::SplineVelocity(double t) const {
  if (t_.size() == 1 || t < t_.front() || t >= t_.back()) return Eigen::Vector3d::Zero();
  const size_t i = static_cast<size_t>(Segment(t));
  return (p_[i + 1] - p_[i]) / (t_[i + 1] - t_[i]);
}

Suggestion KnotPath::Update(double t, const Eigen::Vector3d& hand, bool allow_shift,
                            double normal_share) {
  Suggestion s;
  Eigen::Vector3d d = hand - Spline(t);
  // outward only for the paper's scheme; of the rest along the normal, normal_share counts
  const double out = chase_outward_ ? 0.0 : std::max(0.0, d.dot(forward_));
  d -= out * forward_;
  d -= (1.0 - normal_share) * d.dot(forward_) * forward_;
  if (allow_shift && d.norm() > threshold_) {
    for (auto& k : p_) k += d;
    m_ -= d;
    ++shifts_;
    s.shifted = true;
    s.displacement = d;
  }
  s.p = Spline(t) + m_;
  // m decays geometrically: its rate is m ln(decay) / dt
  const double rate = decay_ > 0 ? std::log(decay_) / dt_ : -1.0 / dt_;
  s.v = SplineVelocity(t) + rate * m_;
  m_ *= decay_;
  return s;
}

}  // namespace sticky::control
