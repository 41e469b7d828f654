// The robot as described by a URDF file: a tree of links joined by revolute or fixed joints,
// with joint limits, masses and colliders. Immutable once loaded; no Bullet, no GL.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sticky/core/error.h"

namespace sticky::robot {

/// A URDF that cannot be used: the message reads "file:line: problem" where the line is
/// known, "file: problem" otherwise (urdfdom's own errors carry no line).
class RobotModelError : public core::Error {
 public:
  using core::Error::Error;
};

enum class JointType { kFixed, kRevolute };

/// A primitive shape (URDF box, sphere or cylinder) placed in its link's frame.
struct Shape {
  enum class Type { kBox, kSphere, kCylinder };
  Type type = Type::kSphere;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< box: full extents (m)
  double radius = 0.0;                                     ///< sphere, cylinder (m)
  double length = 0.0;                                     ///< cylinder, along z of X_LG (m)
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  ///< the shape's pose in the link
  Eigen::Vector4d rgba{0.7, 0.7, 0.7, 1.0};                ///< visuals only
};

/// One link and the joint that attaches it to its parent (none for the root).
struct Link {
  std::string name;
  int parent = -1;  ///< parent link index; -1 for the root (the robot's base)
  int line = 0;     ///< line of <link> in the URDF (0: unknown), for messages

  // the joint from the parent: the child frame L is X_PJ * Rot(axis, q)
  std::string joint;  ///< joint name ("" for the root)
  JointType joint_type = JointType::kFixed;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame J in the parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();         ///< unit axis in J (= in L)
  double lower = 0.0, upper = 0.0;                         ///< position limits (rad), revolute only
  double effort = 0.0, velocity = 0.0;  ///< URDF actuator limits (N m, rad/s), not enforced
  int dof = -1;                         ///< index into q for a revolute joint, else -1

  // mass properties (zero for a massless frame link)
  double mass = 0.0;                                ///< kg
  Eigen::Vector3d p_LCm = Eigen::Vector3d::Zero();  ///< centre of mass in L
  Eigen::Matrix3d I_Cm = Eigen::Matrix3d::Zero();   ///< inertia about Cm, L axes

  std::vector<Shape> collisions;  ///< empty: the link never touches anything
  std::vector<Shape> visuals;
};

/// The floor the simulation raises each moving link's principal moments of inertia to
/// (kg m^2): explicit PD torques at the world's rate go unstable on the light hand and eye
/// links below it (WorldTest.SetUpAsThePlatformNotesSay). WorldParams::min_inertia defaults to
/// it; the controller's mass matrix uses the same, so that its model is the simulated robot's.
inline constexpr double kMinLinkInertia = 1e-3;

/// A link's inertia as the simulation has it: the principal axes R (columns, in L, a proper
/// rotation; the identity when I_Cm is already diagonal) and the principal moments I, raised
/// to `floor` on a link that moves (revolute joint). I_Cm as simulated = R diag(I) R^T.
void PrincipalInertia(const Link& l, double floor, Eigen::Matrix3d* R, Eigen::Vector3d* I);

/// The parsed robot. Links are ordered parents first (depth first from the root, children in
/// the URDF's order), so link 0 is the root and q follows the same order over revolute joints.
class RobotModel {
 public:
  /// Reads and checks a URDF file; throws RobotModelError naming the file and the problem.
  /// Not thread-safe (urdfdom's messages go through a process-wide console_bridge handler).
  static RobotModel Load(const std::string& path);
  /// The same for URDF text; `source` names it in messages.
  static RobotModel Parse(const std::string& xml, const std::string& source);

  const std::string& Name() const { return name_; }
  const std::string& Source() const { return source_; }

  int NumLinks() const { return static_cast<int>(links_.size()); }
  int NumDofs() const { return static_cast<int>(dof_links_.size()); }
  const std::vector<Link>& Links() const { return links_; }
  const Link& LinkAt(int i) const { return links_.at(static_cast<size_t>(i)); }
  /// The link whose joint is degree of freedom k.
  const Link& DofLink(int k) const { return LinkAt(dof_links_.at(static_cast<size_t>(k))); }
  int DofLinkIndex(int k) const { return dof_links_.at(static_cast<size_t>(k)); }

  /// Index of the link so named, or -1.
  int FindLink(std::string_view name) const;
  /// Index into q of the revolute joint so named, or -1.
  int FindDof(std::string_view joint_name) const;
  /// Like FindLink / FindDof but throw RobotModelError naming the file, the line of its
  /// <robot> and what is missing.
  int LinkIndex(std::string_view name) const;
  int DofIndex(std::string_view joint_name) const;

  /// The degrees of freedom that move link i: its ancestors' joints and its own, root first.
  std::vector<int> ChainDofs(int link) const;
  /// True when the joint of dof k is link i's own joint or one of its ancestors'.
  bool DofMovesLink(int k, int link) const;

  Eigen::VectorXd LowerLimits() const;
  Eigen::VectorXd UpperLimits() const;
  /// Midpoint of each joint's range.
  Eigen::VectorXd MidRange() const;
  double TotalMass() const;

 private:
  std::string name_, source_;
  int robot_line_ = 0;  // the <robot> element's line in source_
  std::vector<Link> links_;
  std::vector<int> dof_links_;
};

}  // namespace sticky::robot
