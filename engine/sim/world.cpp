#include "sticky/sim/world.h"

#include "bullet_convert.h"

#include <cassert>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

static_assert(sizeof(btScalar) == sizeof(double),
              "sticky_sim needs Bullet in double precision (pkg-config bullet-float64)");

namespace sticky::sim {
namespace {

using detail::Bt;
using detail::Eig;
btQuaternion BtQuat(const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
Eigen::Matrix3d EigRot(const btQuaternion& q) {
  return Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
}
btTransform BtTransform(const Eigen::Isometry3d& X) {
  return btTransform(BtQuat(X.linear()), Bt(X.translation()));
}

// Bullet wants a link frame at the centre of mass along the principal axes: X_LC and the
// principal moments, the moments of moving links raised to the floor
void PrincipalFrame(const Link& l, double floor, Eigen::Isometry3d* X_LC, Eigen::Vector3d* I) {
  Eigen::Matrix3d R;
  PrincipalInertia(l, floor, &R, I);
  X_LC->setIdentity();
  X_LC->linear() = R;
  X_LC->translation() = l.p_LCm;
}

}  // namespace

struct World::Impl {
  Impl(const RobotModel& m, const WorldParams& p) : model(m), params(p) {}
  ~Impl() {
    // take everything out of the world before the members go
    for (auto& c : limits) world->removeMultiBodyConstraint(c.get());
    if (body) world->removeMultiBody(body.get());
    for (auto& c : colliders) world->removeCollisionObject(c.get());
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // places the colliders where the joint positions put the links
  void UpdateColliders() {
    body->forwardKinematics(scratch_q, scratch_m);
    body->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }

  const RobotModel& model;
  WorldParams params;
  // declared in construction order: destroyed the other way round
  std::unique_ptr<btDefaultCollisionConfiguration> config;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;

  std::vector<Eigen::Isometry3d> X_LC, X_CL;  // per model link, and the inverses
  Eigen::VectorXd tau;
  long steps = 0;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
};

World::World(const RobotModel& model, const WorldParams& params)
    : impl_(std::make_unique<Impl>(model, params)) {
  Impl& s = *impl_;
  s.config = std::make_unique<btDefaultCollisionConfiguration>();
  s.dispatcher = std::make_unique<btCollisionDispatcher>(s.config.get());
  s.broadphase = std::make_unique<btDbvtBroadphase>();
  s.solver = std::make_unique<btMultiBodyConstraintSolver>();
  s.world = std::make_unique<btMultiBodyDynamicsWorld>(s.dispatcher.get(), s.broadphase.get(),
                                                       s.solver.get(), s.config.get());
  s.world->setGravity(Bt(params.gravity));

  const int n = model.NumLinks();
  s.X_LC.resize(static_cast<size_t>(n));
  std::vector<Eigen::Vector3d> inertia(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    PrincipalFrame(model.GetLink(i), params.min_inertia, &s.X_LC[static_cast<size_t>(i)],
                   &inertia[static_cast<size_t>(i)]);
  for (const auto& X : s.X_LC) s.X_CL.push_back(X.inverse());

  // fixed base at the root's centre of mass frame (the root link is at the identity)
  const Link& root = model.GetLink(0);
  s.body = std::make_unique<btMultiBody>(n - 1, root.mass > 0.0 ? root.mass : 1.0, Bt(inertia[0]),
                                         /*fixedBase=*/true,
                                         /*canSleep=*/false);
  s.body->setBaseWorldTransform(BtTransform(s.X_LC[0]));

  for (int i = 1; i < n; ++i) {
    const Link& l = model.GetLink(i);
    const Eigen::Isometry3d& X_PCp = s.X_LC[static_cast<size_t>(l.parent)];
    const Eigen::Isometry3d& X_LC = s.X_LC[static_cast<size_t>(i)];
    // at q = 0: the child's COM frame in the parent's, the pivot (joint origin) from the
    // parent COM in parent axes, and the child COM from the pivot in child axes
    const Eigen::Matrix3d R_CpC = X_PCp.linear().transpose() * l.X_PJ.linear() * X_LC.linear();
    const btQuaternion rot_parent_to_this = BtQuat(R_CpC.transpose());
    const Eigen::Vector3d e =
        X_PCp.linear().transpose() * (l.X_PJ.translation() - X_PCp.translation());
    const Eigen::Vector3d d = X_LC.linear().transpose() * X_LC.translation();
    const btVector3 I = Bt(inertia[static_cast<size_t>(i)]);
    if (l.joint_type == JointType::kRevolute) {
      s.body->setupRevolute(BulletLink(i), l.mass, I, BulletLink(l.parent), rot_parent_to_this,
                            Bt(X_LC.linear().transpose() * l.axis), Bt(e), Bt(d), true);
    } else {
      s.body->setupFixed(BulletLink(i), l.mass, I, BulletLink(l.parent), rot_parent_to_this, Bt(e),
                         Bt(d));
    }
  }
  s.body->finalizeMultiDof();
  // no link damping (Bullet's default 0.04 drags every link), no self collision
  s.body->setLinearDamping(0.0);
  s.body->setAngularDamping(0.0);
  s.body->setHasSelfCollision(false);
  s.world->addMultiBody(s.body.get());

  // every link gets a collider: constraints on a link without one (whose parent has none
  // either) are never solved; where the URDF has none it is a tiny sphere that touches
  // nothing (collision mask 0)
  s.shapes.push_back(std::make_unique<btSphereShape>(params.placeholder_radius));
  btCollisionShape* placeholder = s.shapes.back().get();
  for (int i = 0; i < n; ++i) {
    const Link& l = model.GetLink(i);
    btCollisionShape* shape = placeholder;
    if (!l.collisions.empty()) {
      auto compound = std::make_unique<btCompoundShape>();
      const Eigen::Isometry3d& X_CL = s.X_CL[static_cast<size_t>(i)];
      for (const Shape& g : l.collisions) {
        std::unique_ptr<btCollisionShape> child;
        switch (g.type) {
          case Shape::Type::kBox:
            child = std::make_unique<btBoxShape>(Bt(0.5 * g.size));
            break;
          case Shape::Type::kSphere:
            child = std::make_unique<btSphereShape>(g.radius);
            break;
          case Shape::Type::kCylinder:
            child =
                std::make_unique<btCylinderShapeZ>(btVector3(g.radius, g.radius, 0.5 * g.length));
            break;
        }
        compound->addChildShape(BtTransform(X_CL * g.X_LG), child.get());
        s.shapes.push_back(std::move(child));
      }
      shape = compound.get();
      s.shapes.push_back(std::move(compound));
    }
    auto col = std::make_unique<btMultiBodyLinkCollider>(s.body.get(), BulletLink(i));
    col->setCollisionShape(shape);
    col->setActivationState(DISABLE_DEACTIVATION);
    const bool real = shape != placeholder;
    s.world->addCollisionObject(col.get(), real ? int(btBroadphaseProxy::DefaultFilter) : 0,
                                real ? int(btBroadphaseProxy::AllFilter) : 0);
    if (i == 0)
      s.body->setBaseCollider(col.get());
    else
      s.body->getLink(BulletLink(i)).m_collider = col.get();
    s.colliders.push_back(std::move(col));
  }

  if (params.joint_limits) {
    for (int k = 0; k < model.NumDofs(); ++k) {
      const Link& l = model.DofLink(k);
      s.limits.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
          s.body.get(), BulletLink(model.DofLinkIndex(k)), l.lower, l.upper));
      s.world->addMultiBodyConstraint(s.limits.back().get());
    }
  }

  s.tau = Eigen::VectorXd::Zero(model.NumDofs());
  s.UpdateColliders();
}

World::~World() = default;

const RobotModel& World::Model() const {
  return impl_->model;
}
const WorldParams& World::Params() const {
  return impl_->params;
}
double World::Time() const {
  return static_cast<double>(impl_->steps) * impl_->params.dt;
}

Eigen::VectorXd World::JointPositions() const {
  Eigen::VectorXd q;
  JointPositions(&q);
  return q;
}

Eigen::VectorXd World::JointVelocities() const {
  Eigen::VectorXd v;
  JointVelocities(&v);
  return v;
}

void World::JointPositions(Eigen::VectorXd* q) const {
  const int n = impl_->model.NumDofs();
  q->resize(n);
  for (int k = 0; k < n; ++k)
    (*q)(k) = impl_->body->getJointPos(BulletLink(impl_->model.DofLinkIndex(k)));
}

void World::JointVelocities(Eigen::VectorXd* v) const {
  const int n = impl_->model.NumDofs();
  v->resize(n);
  for (int k = 0; k < n; ++k)
    (*v)(k) = impl_->body->getJointVel(BulletLink(impl_->model.DofLinkIndex(k)));
}

void World::SetJointState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const int n = impl_->model.NumDofs();
  assert(q.size() == n && v.size() == n);
  for (int k = 0; k < n; ++k) {
    const int b = BulletLink(impl_->model.DofLinkIndex(k));
    impl_->body->setJointPos(b, q(k));
    impl_->body->setJointVel(b, v(k));
  }
  impl_->UpdateColliders();
}

void World::SetJointTorques(const Eigen::VectorXd& tau) {
  assert(tau.size() == impl_->model.NumDofs());
  impl_->tau = tau;
}

void World::Step() {
  Impl& s = *impl_;
  for (int k = 0; k < s.model.NumDofs(); ++k)
    s.body->addJointTorque(BulletLink(s.model.DofLinkIndex(k)), s.tau(k));
  // one internal step of exactly dt: multibody forces are cleared after each internal step
  s.world->stepSimulation(s.params.dt, 0);
  s.tau.setZero();
  ++s.steps;
}

void World::Frames(LinkFrames* X_WL) const {
  const Impl& s = *impl_;
  const size_t n = static_cast<size_t>(s.model.NumLinks());
  // Bullet's frames are the COM frames C: compose them root to leaves from the cached
  // parent-to-link rotations and COM-to-COM vectors (what localPosToWorld walks), then move
  // each to its link frame
  LinkFrames& X = *X_WL;
  X.resize(n);
  X[0].setIdentity();
  X[0].linear() = EigRot(s.body->getWorldToBaseRot()).transpose();
  X[0].translation() = Eig(s.body->getBasePos());
  for (size_t i = 1; i < n; ++i) {
    const int b = BulletLink(static_cast<int>(i));
    const Eigen::Isometry3d& X_WCp =
        X[static_cast<size_t>(s.model.GetLink(static_cast<int>(i)).parent)];
    X[i].setIdentity();
    X[i].linear() = X_WCp.linear() * EigRot(s.body->getParentToLocalRot(b)).transpose();
    X[i].translation() = X_WCp.translation() + X[i].linear() * Eig(s.body->getRVector(b));
  }
  for (size_t i = 0; i < n; ++i) X[i] = X[i] * s.X_CL[i];
}

LinkFrames World::Frames() const {
  LinkFrames X_WL;
  Frames(&X_WL);
  return X_WL;
}

const Eigen::Isometry3d& World::X_LC(int link) const {
  return impl_->X_LC.at(static_cast<size_t>(link));
}

btMultiBodyDynamicsWorld& World::BulletWorld() {
  return *impl_->world;
}
btMultiBody& World::Body() {
  return *impl_->body;
}
const btMultiBody& World::Body() const {
  return *impl_->body;
}

}  // namespace sticky::sim
