// The suggested point of the paper's section 1.2: a piecewise-linear spline through the
// learner's predicted knots, translated when the partner displaces the hand, with a decaying
// smoothing vector that carries the suggested point from its old place to its new one.
//
//   suggested(t) = spline(t) + m(t)
//
// Whenever the spline changes (new knots from the learner, or a translation), m takes up the
// difference, so the suggested point never jumps; m is multiplied by `decay` every control
// cycle, so the suggestion glides to the new spline. The displacement that translates the
// knots is the hand's from spline(t): from the suggested point, not counting what m still
// carries (otherwise the hand, which m leaves behind for a few cycles, would translate the
// knots again and again).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace sticky::control {

/// What Update() returns each cycle.
struct Suggestion {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< the suggested point (m, W)
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  ///< its velocity (m/s, W)
  /// The knots were translated this cycle, by `displacement`.
  bool shifted = false;
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();
};

class KnotPath {
 public:
  /// threshold: m; decay: per cycle, in [0, 1]; dt: the cycle (s).
  KnotPath(double threshold, double decay, double dt);

  void SetThreshold(double threshold) { threshold_ = threshold; }
  void SetDecay(double decay) { decay_ = decay; }
  /// With chase_outward false, the part of a displacement along `forward` (away from the
  /// robot: the hand moving out because nobody pushes it back) neither counts toward the
  /// threshold nor translates the knots; sideways and inward displacements do. True is the
  /// paper's scheme, in which a hand that nobody holds runs out with its knots.
  void SetOutward(const Eigen::Vector3d& forward, bool chase_outward) {
    forward_ = forward;
    chase_outward_ = chase_outward;
  }

  /// One knot at p, held; the smoothing vector cleared. A jump, for (re)starts.
  void Reset(const Eigen::Vector3d& p);
  /// Replaces the knots (times strictly increasing, at least one) at time `now`; the
  /// suggested point stays where it is, the smoothing vector takes up the difference.
  void SetKnots(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& p, double now);
  /// One control cycle at time t with the hand at `hand`: translates the knots when the hand
  /// is more than the threshold from spline(t) (unless allow_shift is false), returns the
  /// suggested point, then decays m. Of the displacement along `forward` that counts (see
  /// SetOutward), normal_share does: 0 while the depth is the partner's press, not a move.
  Suggestion Update(double t, const Eigen::Vector3d& hand, bool allow_shift = true,
                    double normal_share = 1.0);

  /// Moves every knot by d, the suggested point gliding after them (the smoothing vector).
  void Translate(const Eigen::Vector3d& d);
  /// The spline alone (held constant before the first and after the last knot).
  Eigen::Vector3d Spline(double t) const;
  Eigen::Vector3d SplineVelocity(double t) const;
  const Eigen::Vector3d& Smoothing() const { return m_; }
  const std::vector<double>& KnotTimes() const { return t_; }
  const std::vector<Eigen::Vector3d>& Knots() const { return p_; }
  int Shifts() const { return shifts_; }

 private:
  int Segment(double t) const;  // i with t_[i] <= t < t_[i+1], clamped

  double threshold_, decay_, dt_;
  Eigen::Vector3d forward_ = Eigen::Vector3d::UnitZ();
  bool chase_outward_ = true;
  std::vector<double> t_;
  std::vector<Eigen::Vector3d> p_;
  Eigen::Vector3d m_ = Eigen::Vector3d::Zero();
  int shifts_ = 0;
};

}  // namespace sticky::control
