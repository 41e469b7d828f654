// The virtual partner's hand: a dynamic sphere (a btRigidBody) in the World, without gravity,
// pulled by a spring-damper (a virtual coupling) toward a target the caller sets each step.
//
// Per step:  hand.SetTarget(p, v);  hand.ApplyCoupling();  world.Step();
// ApplyCoupling() must come right before each World::Step(): Bullet clears the force after
// every step.
#pragma once

#include <memory>

#include <Eigen/Core>

#include "sticky/sim/world.h"

class btRigidBody;

namespace sticky::sim {

struct PartnerParams {
  double mass = 0.3;         ///< kg
  double radius = 0.04;      ///< m
  double stiffness = 200.0;  ///< N/m, the coupling spring
  double damping = 10.0;     ///< N s/m, on the velocity relative to the target's
  /// Friction coefficient, which Bullet multiplies by the palm's: together skin on skin; a
  /// lower one passes less of the push sideways than the hand's impedance needs to be
  /// displaced, and the partner's lead slides over the palm instead of moving it.
  double friction = 2.0;
  /// Bullet's friction anchors on the contact (CF_HAS_FRICTION_ANCHOR): a sticking contact
  /// stays put instead of creeping, at a cost in step time (tests/bench/RESULTS.md).
  bool friction_anchor = true;
};

/// The partner's hand in a World. Holds a reference: the world must outlive it. Adds itself
/// to the world on construction and removes itself on destruction.
class PartnerHand {
 public:
  /// The sphere at rest at p_W0, the target there too.
  PartnerHand(World& world, const Eigen::Vector3d& p_W0, const PartnerParams& params = {});
  ~PartnerHand();
  PartnerHand(const PartnerHand&) = delete;
  PartnerHand& operator=(const PartnerHand&) = delete;

  const PartnerParams& Params() const { return params_; }

  /// Where the coupling pulls (m, W) and how fast that point moves (m/s, W; zero: the
  /// damper acts on the sphere's own velocity).
  void SetTarget(const Eigen::Vector3d& p_WT,
                 const Eigen::Vector3d& v_WT = Eigen::Vector3d::Zero());
  const Eigen::Vector3d& Target() const { return p_WT_; }
  const Eigen::Vector3d& TargetVelocity() const { return v_WT_; }

  /// The coupling force now: k (p_T - p) + c (v_T - v), N in W.
  Eigen::Vector3d CouplingForce() const;
  /// Applies CouplingForce() to the sphere for the next World::Step() only.
  void ApplyCoupling();

  Eigen::Vector3d Position() const;  ///< the sphere's centre, m in W
  Eigen::Vector3d Velocity() const;  ///< m/s in W
  /// Puts the sphere at p with velocity v (a teleport).
  void SetState(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W);

  btRigidBody& Body();
  const btRigidBody& Body() const;

 private:
  struct Impl;
  World& world_;
  PartnerParams params_;
  Eigen::Vector3d p_WT_, v_WT_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sticky::sim
