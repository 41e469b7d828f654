// The physics world: the robot as a fixed-base btMultiBody (Bullet, double precision) in a
// btMultiBodyDynamicsWorld, stepped at a fixed rate, one internal step per call.
//
// W, the world frame, is the robot frame (x left, y up, z forward, origin at the sacrum);
// the base link sits at the identity and gravity points along -y.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "sticky/sim/kinematics.h"
#include "sticky/sim/robot_model.h"

class btMultiBody;
class btMultiBodyDynamicsWorld;

namespace sticky::sim {

struct WorldParams {
  double dt = 1.0 / 500.0;                   ///< s, one internal Bullet step
  Eigen::Vector3d gravity{0.0, -9.81, 0.0};  ///< m/s^2 in W
  /// Floor on each moving link's principal moments (kg m^2): see kMinLinkInertia.
  double min_inertia = kMinLinkInertia;
  bool joint_limits = true;           ///< a btMultiBodyJointLimitConstraint per revolute joint
  double placeholder_radius = 0.005;  ///< m, the non-colliding sphere on links without one
};

/// Owns the Bullet world and the robot in it. Holds a reference: the model must outlive it.
class World {
 public:
  explicit World(const RobotModel& model, const WorldParams& params = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  const RobotModel& Model() const;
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
  void Frames(LinkFrames* X_WL) const;
  LinkFrames Frames() const;

  /// Pose in link L of Bullet's frame for it: the centre of mass with principal axes.
  const Eigen::Isometry3d& X_LC(int link) const;
  /// Bullet's index for model link i: i - 1 (the root is the base, -1).
  static int BulletLink(int link) { return link - 1; }

  /// For adding bodies (the partner's hand) and reading contacts.
  btMultiBodyDynamicsWorld& BulletWorld();
  btMultiBody& Body();
  const btMultiBody& Body() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sticky::sim
