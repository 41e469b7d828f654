// The physics world: the robot in a btMultiBodyDynamicsWorld (Bullet, double precision),
// stepped at a fixed rate, one internal step per call: one fixed-base btMultiBody of every
// link, or (WorldParams::branch_bodies) one per moving branch off the links welded to the
// base.
//
// W, the world frame, is the robot frame (x left, y up, z forward, origin at the sacrum);
// the base link sits at the identity and gravity points along -y.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "sticky/robot/kinematics.h"
#include "sticky/robot/robot_model.h"

class btCollisionObject;
class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace sticky::sim {

struct WorldParams {
  double dt = 1.0 / 500.0;                   ///< s, one internal Bullet step
  Eigen::Vector3d gravity{0.0, -9.81, 0.0};  ///< m/s^2 in W
  /// Floor on each moving link's principal moments (kg m^2): see robot::kMinLinkInertia.
  double min_inertia = robot::kMinLinkInertia;
  bool joint_limits = true;           ///< a btMultiBodyJointLimitConstraint per revolute joint
  double placeholder_radius = 0.005;  ///< m, the non-colliding sphere on links without one
  /// The links welded to the base left out of the dynamics and each moving branch (the arm,
  /// the head) a multibody of its own: the same physics, a contact row spanning the arm's
  /// links alone (tests/bench/RESULTS.md section 6 has what it buys; off in the game, whose
  /// long sessions it resamples: docs/game.md). Off: one multibody of every link.
  bool branch_bodies = false;
};

/// Owns the Bullet world and the robot in it. Holds a reference: the model must outlive it.
class World {
 public:
  explicit World(const robot::RobotModel& model, const WorldParams& params = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const robot::RobotModel& Model() const;
  const WorldParams& Params() const;
  double Time() const;  ///< s, dt times the steps taken

  /// Joint angles (rad) and rates (rad/s), NumDofs values in the model's order.
  Eigen::VectorXd JointPositions() const;
  Eigen::VectorXd JointVelocities() const;
  /// The same into *q or *v, resized to NumDofs (no allocation once it has that size).
  void JointPositions(Eigen::VectorXd* q) const;
  void JointVelocities(Eigen::VectorXd* v) const;
  /// Puts the robot at q with rates v (a teleport: no dynamics in between).
  void SetJointState(const Eigen::VectorXd& q, const Eigen::VectorXd& v);
  /// Joint torques (N m) for the next Step() only; Bullet clears them after each step.
  void SetJointTorques(const Eigen::VectorXd& tau);

  /// One step of dt: stepSimulation(dt, 0).
  void Step();

  /// X_WL of every link as Bullet has it now (the same frames localPosToWorld and
  /// localDirToWorld give, composed root to leaves), in the model's link order.
  void Frames(robot::LinkFrames* X_WL) const;
  robot::LinkFrames Frames() const;

  /// Pose in link L of Bullet's frame for it: the centre of mass with principal axes.
  const Eigen::Isometry3d& X_LC(int link) const;

  /// For adding bodies (the partner's hand) and reading contacts.
  btMultiBodyDynamicsWorld& BulletWorld();
  /// The multibodies: one, or one per moving branch off the welded links.
  int NumTrees() const;
  /// The multibody a model link moves in, and its index there (*index); null for the root
  /// and, with branch_bodies, a link welded to it.
  const btMultiBody* TreeOf(int link, int* index = nullptr) const;
  /// The link's collision object: every moving link has one (a placeholder that touches
  /// nothing where the URDF gives no shape); a welded link only if it has shapes.
  const btCollisionObject* Collider(int link) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sticky::sim
