// Damped-least-squares inverse kinematics: put a point of a link (the palm centre) at a
// Cartesian target, optionally turning a link axis (the palm normal) toward a direction,
// with every joint kept inside its limits minus a margin.
#pragma once

#include <Eigen/Core>

#include "sticky/robot/kinematics.h"
#include "sticky/robot/robot_model.h"

namespace sticky::robot {

struct IkParams {
  /// Distance (rad) kept from every joint limit: a joint resting on its limit makes the
  /// contact force spike.
  double limit_margin = 0.05;
  double damping = 0.05;      ///< initial DLS damping lambda (m); adapted per iteration
  double min_damping = 1e-4;  ///< floor of the adapted damping
  double max_damping = 10.0;  ///< a step is given up when the damping needed passes this
  double max_step = 0.3;      ///< largest joint change per iteration (rad)
  double tolerance = 1e-5;    ///< position error (m) counted as reached
  int max_iterations = 500;   ///< per start; far targets converge slowly (large residual)
  /// Joint limits make local minima: when the warm start does not reach the target, up to
  /// this many further starts, uniform in the box (a fixed random sequence, so results are
  /// reproducible), and the best answer wins. 0 for a purely local, continuous solver.
  int restarts = 8;
};

/// What to reach. Only the joints that move `link` change; the others keep the seed.
struct IkTarget {
  int link = -1;
  Eigen::Vector3d p_LP = Eigen::Vector3d::Zero();  ///< the point on the link, link frame
  Eigen::Vector3d p_WT = Eigen::Vector3d::Zero();  ///< where it should go, world frame
  /// Optional direction task: turn the link axis n_L toward n_WT (both unit), weighted
  /// against the position error in metres per unit of direction error; 0 disables it.
  double normal_weight = 0.0;
  Eigen::Vector3d n_L = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d n_WT = Eigen::Vector3d::UnitZ();
};

struct IkResult {
  Eigen::VectorXd q;          ///< the solution, always within limits minus the margin
  double position_error = 0;  ///< |p_WT - p_WP| at q (m)
  double normal_error = 0;    ///< |n_WT - n_W| at q, when the direction task is on
  int iterations = 0;         ///< over all starts
  int starts = 0;             ///< local solves run (1 + restarts used)
  /// The position is within tolerance. When false, q is the nearest the point could get:
  /// the iteration stopped where no step within the limits reduces the error.
  bool reached = false;
};

/// Holds references: the model must outlive it.
class Ik {
 public:
  explicit Ik(const RobotModel& model, const IkParams& params = {});

  const IkParams& Params() const { return params_; }
  /// The box the solutions live in: limits pulled in by the margin (a joint whose range is
  /// narrower than twice the margin is held at its midpoint).
  const Eigen::VectorXd& Lower() const { return lower_; }
  const Eigen::VectorXd& Upper() const { return upper_; }

  /// Solves from q_seed (clamped into the box first): warm start from the current posture
  /// for continuity; restarts only when that start does not reach the target, and a restart's
  /// answer replaces the warm start's only when it is nearer.
  IkResult Solve(const IkTarget& target, const Eigen::VectorXd& q_seed) const;

  /// One local solve from q_seed. Levenberg-Marquardt style: a step that does not reduce the
  /// error is retried with more damping; joints at the box that the step would push out are
  /// frozen. Ends within tolerance, or where no step within the box reduces the error.
  IkResult SolveLocal(const IkTarget& target, const Eigen::VectorXd& q_seed) const;
  /// For rest postures and resets, where continuity does not matter: local solves from
  /// q_seed and `starts` further starts (a fixed sequence), and of the answers that reach
  /// the target (position within tolerance, direction within normal_tolerance) the one
  /// whose joints keep farthest from their limits, as a fraction of each joint's range.
  /// None reached: Solve()'s answer.
  IkResult SolveComfortable(const IkTarget& target, const Eigen::VectorXd& q_seed, int starts,
                            double normal_tolerance = 0.01) const;
  /// The smallest distance of the link's chain joints from their limits, as a fraction of
  /// each joint's range (0 on a limit, 0.5 at mid-range).
  double Clearance(int link, const Eigen::VectorXd& q) const;

 private:
  const RobotModel& model_;
  Kinematics kin_;
  IkParams params_;
  Eigen::VectorXd lower_, upper_;
};

}  // namespace sticky::robot
