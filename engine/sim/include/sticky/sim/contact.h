// The true contact force between two bodies of the World (the partner's hand and the robot's
// palm) from Bullet's contact manifolds: the normal and friction impulses the solver applied
// in the last step, divided by dt. For metrics and display only: the robot's controller must
// not see it.
//
// Call after World::Step(): the manifolds then hold the impulses of that step.
#pragma once

#include <Eigen/Core>

#include "sticky/sim/world.h"

class btCollisionObject;

namespace sticky::sim {

class PartnerHand;

struct ContactReading {
  /// True when the solver pushed the bodies apart in the last step (normal_force > 0).
  bool in_contact = false;
  /// N, >= 0: the sum over the contact points of getAppliedImpulse() / dt.
  double normal_force = 0.0;
  /// Unit, from body a toward body b (palm toward partner): the direction in which a
  /// pushes b; the impulse-weighted mean of the points' normals. Zero without contact.
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();
  /// The mean of the pushing contact points, on body a's surface (m, W). Zero without contact.
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  int points = 0;  ///< contact points that carried a normal impulse
  /// The friction force on b from a (N, W): the points' lateral impulses along their friction
  /// directions, over dt; tangent to the contact.
  Eigen::Vector3d friction_W = Eigen::Vector3d::Zero();
  /// The normal force on b (N, W): normal_force * normal_W.
  Eigen::Vector3d NormalForce() const { return normal_force * normal_W; }
  /// The whole force of a on b (N, W): normal plus friction.
  Eigen::Vector3d Force() const { return NormalForce() + friction_W; }
};

/// The contact between a and b over the last step of dt seconds, from every manifold
/// between the two.
ContactReading MeasureContact(World& world, const btCollisionObject& a, const btCollisionObject& b);

/// The collider of model link `link` (the palm's btMultiBodyLinkCollider); throws
/// core::ArgumentError for a welded link without shapes, which has none.
const btCollisionObject& LinkCollider(const World& world, int link);

/// The contact between the robot's link `link` (the palm) and the partner's hand.
ContactReading MeasureContact(World& world, int link, const PartnerHand& hand);

}  // namespace sticky::sim
