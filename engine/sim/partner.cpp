#include "sticky/sim/partner.h"

#include "bullet_convert.h"

#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <btBulletDynamicsCommon.h>

namespace sticky::sim {
namespace {

using detail::Bt;
using detail::Eig;

}  // namespace

struct PartnerHand::Impl {
  std::unique_ptr<btSphereShape> shape;
  std::unique_ptr<btRigidBody> body;
};

PartnerHand::PartnerHand(World& world, const Eigen::Vector3d& p_W0, const PartnerParams& params)
    : world_(world),
      params_(params),
      p_WT_(p_W0),
      v_WT_(Eigen::Vector3d::Zero()),
      impl_(std::make_unique<Impl>()) {
  impl_->shape = std::make_unique<btSphereShape>(params.radius);
  btVector3 inertia(0, 0, 0);
  impl_->shape->calculateLocalInertia(params.mass, inertia);
  btRigidBody::btRigidBodyConstructionInfo info(params.mass, nullptr, impl_->shape.get(), inertia);
  info.m_startWorldTransform.setIdentity();
  info.m_startWorldTransform.setOrigin(Bt(p_W0));
  info.m_friction = params.friction;
  info.m_rollingFriction = 0.0;
  info.m_spinningFriction = 0.0;
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  impl_->body = std::make_unique<btRigidBody>(info);
  btRigidBody& b = *impl_->body;
  // no gravity: the flag keeps the world's from being set on it, then clear its own
  b.setFlags(b.getFlags() | BT_DISABLE_WORLD_GRAVITY);
  world_.BulletWorld().addRigidBody(&b);
  b.setGravity(btVector3(0, 0, 0));
  b.setActivationState(DISABLE_DEACTIVATION);
  // a hand held by its arm slides on the palm, it does not roll: a free sphere would roll
  // along the palm and pass no friction force to it
  b.setAngularFactor(0.0);
  // friction anchors keep a sticking contact where it is: without them Bullet's contact creeps
  // and a lap's varying push and pull ratchet the hand off the palm (tests/bench/RESULTS.md);
  // they cost step time
  if (params.friction_anchor)
    b.setCollisionFlags(b.getCollisionFlags() | btCollisionObject::CF_HAS_FRICTION_ANCHOR);
}

PartnerHand::~PartnerHand() {
  world_.BulletWorld().removeRigidBody(impl_->body.get());
}

void PartnerHand::SetTarget(const Eigen::Vector3d& p_WT, const Eigen::Vector3d& v_WT) {
  p_WT_ = p_WT;
  v_WT_ = v_WT;
}

Eigen::Vector3d PartnerHand::CouplingForce() const {
  return params_.stiffness * (p_WT_ - Position()) + params_.damping * (v_WT_ - Velocity());
}

void PartnerHand::ApplyCoupling() {
  impl_->body->applyCentralForce(Bt(CouplingForce()));
}

Eigen::Vector3d PartnerHand::Position() const {
  return Eig(impl_->body->getWorldTransform().getOrigin());
}

Eigen::Vector3d PartnerHand::Velocity() const {
  return Eig(impl_->body->getLinearVelocity());
}

void PartnerHand::SetState(const Eigen::Vector3d& p_W, const Eigen::Vector3d& v_W) {
  btRigidBody& b = *impl_->body;
  btTransform T = b.getWorldTransform();
  T.setOrigin(Bt(p_W));
  b.setWorldTransform(T);
  b.setInterpolationWorldTransform(T);
  b.setLinearVelocity(Bt(v_W));
  b.setAngularVelocity(btVector3(0, 0, 0));
  b.setInterpolationLinearVelocity(Bt(v_W));
  b.setInterpolationAngularVelocity(btVector3(0, 0, 0));
}

btRigidBody& PartnerHand::Body() {
  return *impl_->body;
}
const btRigidBody& PartnerHand::Body() const {
  return *impl_->body;
}

}  // namespace sticky::sim
