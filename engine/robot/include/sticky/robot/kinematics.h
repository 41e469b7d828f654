// Kinematics of a RobotModel: link frames from joint angles, the geometric Jacobian of any
// point fixed on a link, gravity-compensation torques and the joint-space mass matrix. Plain
// Eigen: the Jacobian, the torques and the mass matrix take the link frames as input, whether
// they come from Forward() or from the Bullet world (World::LinkFrames), so the controller can
// use what the simulator integrates.
//
// Frames: W is the world = robot frame (x left, y up, z forward, origin at the sacrum);
// X_WL is the pose of link L in W (Drake's monogram notation).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sticky/robot/robot_model.h"

namespace sticky::robot {

/// X_WL for every link, in the model's link order.
using LinkFrames = std::vector<Eigen::Isometry3d>;

/// 6 x NumDofs: rows 0-2 map qdot to the point's linear velocity, rows 3-5 to its link's
/// angular velocity, both in W.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Forward kinematics and the quantities built on link frames. Holds a reference: the model
/// must outlive it.
class Kinematics {
 public:
  /// min_inertia: the floor on moving links' principal moments, as the simulated world has
  /// it (WorldParams::min_inertia), for MassMatrix.
  explicit Kinematics(const RobotModel& model, double min_inertia = kMinLinkInertia);

  const RobotModel& Model() const { return model_; }

  /// Link frames at joint angles q (NumDofs values), the root at the identity.
  void Forward(const Eigen::VectorXd& q, LinkFrames* X_WL) const;
  LinkFrames Forward(const Eigen::VectorXd& q) const;

  /// Jacobian of the point P fixed on `link` (p_LP in the link frame).
  void PointJacobian(const LinkFrames& X_WL, int link, const Eigen::Vector3d& p_LP,
                     Jacobian* J) const;
  Jacobian PointJacobian(const LinkFrames& X_WL, int link, const Eigen::Vector3d& p_LP) const;

  /// The joint torques that hold the robot still against gravity g_W (e.g. (0, -9.81, 0)):
  /// tau = -sum_i J_i^T m_i g_W over links i, J_i the Jacobian of link i's centre of mass.
  /// Computed by subtree sums, O(links).
  Eigen::VectorXd GravityCompensation(const LinkFrames& X_WL, const Eigen::Vector3d& g_W) const;
  /// The same into *tau (resized to NumDofs; no allocation once it has that size). Uses
  /// scratch space of this object: not for calls from several threads at once.
  void GravityCompensation(const LinkFrames& X_WL, const Eigen::Vector3d& g_W,
                           Eigen::VectorXd* tau) const;

  /// The block over `dofs` (in that order) of the joint-space mass matrix:
  /// M = sum_i m_i Jc_i^T Jc_i + Jw_i^T I_i Jw_i over the links, Jc_i the Jacobian of link i's
  /// centre of mass, Jw_i its angular one, I_i its inertia in W with the moments raised to
  /// min_inertia as the world raises them. With a fixed base, the block over a chain is exact
  /// whatever the other joints do. Uses scratch space of this object (no allocation once
  /// *M has the size): not for calls from several threads at once.
  void MassMatrix(const LinkFrames& X_WL, const std::vector<int>& dofs, Eigen::MatrixXd* M) const;

 private:
  const RobotModel& model_;
  std::vector<Eigen::Matrix3d> inertia_L_;  // each link's inertia about its centre of mass, L
  std::vector<char> moves_;                 // moves_[k * links + i]: dof k moves link i
  mutable Eigen::Matrix<double, 3, Eigen::Dynamic> jc_, jw_;  // scratch for MassMatrix
  std::vector<double> subtree_mass_;                          // of each link's subtree
  mutable std::vector<Eigen::Vector3d> first_moment_;         // scratch: sum m c_W of each subtree
};

}  // namespace sticky::robot
