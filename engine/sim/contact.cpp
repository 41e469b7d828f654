#include "sticky/sim/contact.h"

#include <stdexcept>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include "bullet_convert.h"
#include "sticky/core/error.h"
#include "sticky/sim/partner.h"

namespace sticky::sim {
namespace {

using detail::Eig;

}  // namespace

ContactReading MeasureContact(World& world, const btCollisionObject& a,
                              const btCollisionObject& b) {
  ContactReading r;
  const double dt = world.Params().dt;
  btDispatcher* d = world.BulletWorld().getDispatcher();
  double impulse = 0.0;
  Eigen::Vector3d weighted_n = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_f = Eigen::Vector3d::Zero();
  for (int m = 0; m < d->getNumManifolds(); ++m) {
    const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
    const bool a_is_0 = pm->getBody0() == &a && pm->getBody1() == &b;
    const bool a_is_1 = pm->getBody0() == &b && pm->getBody1() == &a;
    if (!a_is_0 && !a_is_1) continue;
    for (int c = 0; c < pm->getNumContacts(); ++c) {
      const btManifoldPoint& pt = pm->getContactPoint(c);
      const double j = pt.getAppliedImpulse();
      if (!(j > 0.0)) continue;
      // m_normalWorldOnB points from body 1 toward body 0: from a to b when a is body 1
      const Eigen::Vector3d n = Eig(pt.m_normalWorldOnB);
      weighted_n += j * (a_is_1 ? n : Eigen::Vector3d(-n));
      sum_p += Eig(a_is_0 ? pt.getPositionWorldOnA() : pt.getPositionWorldOnB());
      // the lateral impulses act on body 0 along the friction directions
      const Eigen::Vector3d lateral = pt.m_appliedImpulseLateral1 * Eig(pt.m_lateralFrictionDir1) +
                                      pt.m_appliedImpulseLateral2 * Eig(pt.m_lateralFrictionDir2);
      sum_f += a_is_1 ? lateral : Eigen::Vector3d(-lateral);
      impulse += j;
      ++r.points;
    }
  }
  if (r.points > 0 && weighted_n.norm() > 0.0) {
    r.in_contact = true;
    r.normal_force = impulse / dt;
    r.normal_W = weighted_n.normalized();
    r.point_W = sum_p / r.points;
    r.friction_W = sum_f / dt;
  }
  return r;
}

const btCollisionObject& LinkCollider(const World& world, int link) {
  const btCollisionObject* col = world.Collider(link);
  if (!col)
    throw core::ArgumentError("link " + world.Model().LinkAt(link).name +
                              " has no collider (it is welded and has no shape)");
  return *col;
}

ContactReading MeasureContact(World& world, int link, const PartnerHand& hand) {
  return MeasureContact(world, LinkCollider(world, link), hand.Body());
}

}  // namespace sticky::sim
