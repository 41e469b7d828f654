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

using robot::JointType;
using robot::Link;
using robot::LinkFrames;
using robot::PrincipalInertia;
using robot::RobotModel;
using robot::Shape;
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
    for (auto& t : trees) world->removeMultiBody(t.get());
    for (auto& c : colliders) world->removeCollisionObject(c.get());
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  // places the colliders where the joint positions put the links
  void UpdateColliders() {
    for (auto& t : trees) {
      t->forwardKinematics(scratch_q, scratch_m);
      t->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
    }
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
  std::vector<std::unique_ptr<btMultiBody>> trees;
  std::vector<std::unique_ptr<btCollisionObject>> colliders;
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;

  // per model link: its tree (-1: welded to the base) and its index there, its collider
  std::vector<int> tree_of, index_of;
  std::vector<const btCollisionObject*> collider_of;
  std::vector<Eigen::Isometry3d> X_LC, X_CL;   // per model link, and the inverses
  std::vector<Eigen::Isometry3d> X_WC_static;  // the COM frames of the welded links
  // per degree of freedom: its tree and its index there
  std::vector<btMultiBody*> dof_tree;
  std::vector<int> dof_index;
  Eigen::VectorXd tau;
  long steps = 0;
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
};

namespace {

// the link's collision shape: a compound of its URDF shapes in its COM frame, or the shared
// placeholder sphere where it has none
btCollisionShape* LinkShape(const Link& l, const Eigen::Isometry3d& X_CL,
                            btCollisionShape* placeholder,
                            std::vector<std::unique_ptr<btCollisionShape>>* shapes) {
  if (l.collisions.empty()) return placeholder;
  auto compound = std::make_unique<btCompoundShape>();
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
        child = std::make_unique<btCylinderShapeZ>(btVector3(g.radius, g.radius, 0.5 * g.length));
        break;
    }
    compound->addChildShape(BtTransform(X_CL * g.X_LG), child.get());
    shapes->push_back(std::move(child));
  }
  btCollisionShape* shape = compound.get();
  shapes->push_back(std::move(compound));
  return shape;
}

}  // namespace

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
  const auto N = static_cast<size_t>(n);
  s.X_LC.resize(N);
  std::vector<Eigen::Vector3d> inertia(N);
  for (int i = 0; i < n; ++i)
    PrincipalFrame(model.LinkAt(i), params.min_inertia, &s.X_LC[static_cast<size_t>(i)],
                   &inertia[static_cast<size_t>(i)]);
  for (const auto& X : s.X_LC) s.X_CL.push_back(X.inverse());

  // the links welded to the fixed base (the root, and with branch_bodies fixed joints from
  // welded links) never move and carry none of the moving links' load; each moving branch
  // off them is then a fixed-base multibody of its own, so the contact rows on the arm span
  // the arm's links alone (WorldTest.EachMovingBranchIsAMultibodyOfItsOwn)
  s.tree_of.assign(N, -1);
  s.index_of.assign(N, -1);
  s.collider_of.assign(N, nullptr);
  s.X_WC_static.assign(N, Eigen::Isometry3d::Identity());
  std::vector<int> tree_base;  // per tree: the welded link it hangs from
  std::vector<std::vector<int>> tree_links;
  std::vector<Eigen::Isometry3d> X_WL_static(N, Eigen::Isometry3d::Identity());
  for (int i = 1; i < n; ++i) {
    const Link& l = model.LinkAt(i);
    const auto I = static_cast<size_t>(i), P = static_cast<size_t>(l.parent);
    if (params.branch_bodies && s.tree_of[P] < 0 && l.joint_type != JointType::kRevolute) {
      X_WL_static[I] = X_WL_static[P] * l.X_PJ;
      continue;
    }
    int t = s.tree_of[P];
    if (t < 0) {
      t = static_cast<int>(tree_base.size());
      tree_base.push_back(l.parent);
      tree_links.emplace_back();
    }
    s.tree_of[I] = t;
    s.index_of[I] = static_cast<int>(tree_links[static_cast<size_t>(t)].size());
    tree_links[static_cast<size_t>(t)].push_back(i);
  }
  for (size_t i = 0; i < N; ++i)
    if (s.tree_of[i] < 0) s.X_WC_static[i] = X_WL_static[i] * s.X_LC[i];

  for (size_t t = 0; t < tree_base.size(); ++t) {
    const auto base = static_cast<size_t>(tree_base[t]);
    const Link& b = model.LinkAt(tree_base[t]);
    auto body = std::make_unique<btMultiBody>(static_cast<int>(tree_links[t].size()),
                                              b.mass > 0.0 ? b.mass : 1.0, Bt(inertia[base]),
                                              /*fixedBase=*/true, /*canSleep=*/false);
    body->setBaseWorldTransform(BtTransform(s.X_WC_static[base]));
    for (const int i : tree_links[t]) {
      const Link& l = model.LinkAt(i);
      const Eigen::Isometry3d& X_PCp = s.X_LC[static_cast<size_t>(l.parent)];
      const Eigen::Isometry3d& X_LC = s.X_LC[static_cast<size_t>(i)];
      // at q = 0: the child's COM frame in the parent's, the pivot (joint origin) from the
      // parent COM in parent axes, and the child COM from the pivot in child axes
      const Eigen::Matrix3d R_CpC = X_PCp.linear().transpose() * l.X_PJ.linear() * X_LC.linear();
      const btQuaternion rot_parent_to_this = BtQuat(R_CpC.transpose());
      const Eigen::Vector3d e =
          X_PCp.linear().transpose() * (l.X_PJ.translation() - X_PCp.translation());
      const Eigen::Vector3d d = X_LC.linear().transpose() * X_LC.translation();
      const btVector3 In = Bt(inertia[static_cast<size_t>(i)]);
      const int me = s.index_of[static_cast<size_t>(i)];
      const int parent = l.parent == tree_base[t] ? -1 : s.index_of[static_cast<size_t>(l.parent)];
      if (l.joint_type == JointType::kRevolute) {
        body->setupRevolute(me, l.mass, In, parent, rot_parent_to_this,
                            Bt(X_LC.linear().transpose() * l.axis), Bt(e), Bt(d), true);
      } else {
        body->setupFixed(me, l.mass, In, parent, rot_parent_to_this, Bt(e), Bt(d));
      }
    }
    body->finalizeMultiDof();
    // no link damping (Bullet's default drags every link), no self collision
    body->setLinearDamping(0.0);
    body->setAngularDamping(0.0);
    body->setHasSelfCollision(false);
    s.world->addMultiBody(body.get());
    s.trees.push_back(std::move(body));
  }

  // every moving link and every tree's base gets a collider: constraints on a link without
  // one (whose parent has none either) are never solved; where the URDF has none it is a
  // tiny sphere that touches nothing (collision mask 0). A welded link with shapes is a
  // static object.
  s.shapes.push_back(std::make_unique<btSphereShape>(params.placeholder_radius));
  btCollisionShape* placeholder = s.shapes.back().get();
  auto add = [&](std::unique_ptr<btCollisionObject> col, btCollisionShape* shape, int link) {
    col->setCollisionShape(shape);
    col->setActivationState(DISABLE_DEACTIVATION);
    const bool real = shape != placeholder;
    s.world->addCollisionObject(col.get(), real ? int(btBroadphaseProxy::DefaultFilter) : 0,
                                real ? int(btBroadphaseProxy::AllFilter) : 0);
    if (link >= 0) s.collider_of[static_cast<size_t>(link)] = col.get();
    s.colliders.push_back(std::move(col));
  };
  for (size_t t = 0; t < s.trees.size(); ++t) {
    btMultiBody* body = s.trees[t].get();
    auto col = std::make_unique<btMultiBodyLinkCollider>(body, -1);
    body->setBaseCollider(col.get());
    // the base is a welded link: its own shapes go on its static object below
    add(std::move(col), placeholder, -1);
    for (const int i : tree_links[t]) {
      auto c = std::make_unique<btMultiBodyLinkCollider>(body, s.index_of[static_cast<size_t>(i)]);
      body->getLink(s.index_of[static_cast<size_t>(i)]).m_collider = c.get();
      add(std::move(c),
          LinkShape(model.LinkAt(i), s.X_CL[static_cast<size_t>(i)], placeholder, &s.shapes), i);
    }
  }
  for (int i = 0; i < n; ++i) {
    const auto I = static_cast<size_t>(i);
    if (s.tree_of[I] >= 0 || model.LinkAt(i).collisions.empty()) continue;
    auto col = std::make_unique<btCollisionObject>();
    col->setWorldTransform(BtTransform(s.X_WC_static[I]));
    add(std::move(col), LinkShape(model.LinkAt(i), s.X_CL[I], placeholder, &s.shapes), i);
  }

  for (int k = 0; k < model.NumDofs(); ++k) {
    const auto link = static_cast<size_t>(model.DofLinkIndex(k));
    s.dof_tree.push_back(s.trees[static_cast<size_t>(s.tree_of[link])].get());
    s.dof_index.push_back(s.index_of[link]);
    if (!params.joint_limits) continue;
    const Link& l = model.DofLink(k);
    s.limits.push_back(std::make_unique<btMultiBodyJointLimitConstraint>(
        s.dof_tree.back(), s.dof_index.back(), l.lower, l.upper));
    s.world->addMultiBodyConstraint(s.limits.back().get());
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
  for (int k = 0; k < n; ++k) (*q)(k) = impl_->dof_tree[k]->getJointPos(impl_->dof_index[k]);
}

void World::JointVelocities(Eigen::VectorXd* v) const {
  const int n = impl_->model.NumDofs();
  v->resize(n);
  for (int k = 0; k < n; ++k) (*v)(k) = impl_->dof_tree[k]->getJointVel(impl_->dof_index[k]);
}

void World::SetJointState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  const int n = impl_->model.NumDofs();
  assert(q.size() == n && v.size() == n);
  for (int k = 0; k < n; ++k) {
    impl_->dof_tree[k]->setJointPos(impl_->dof_index[k], q(k));
    impl_->dof_tree[k]->setJointVel(impl_->dof_index[k], v(k));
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
    s.dof_tree[k]->addJointTorque(s.dof_index[k], s.tau(k));
  // one internal step of exactly dt: multibody forces are cleared after each internal step
  s.world->stepSimulation(s.params.dt, 0);
  s.tau.setZero();
  ++s.steps;
}

void World::Frames(LinkFrames* X_WL) const {
  const Impl& s = *impl_;
  const size_t n = static_cast<size_t>(s.model.NumLinks());
  // Bullet's frames are the COM frames C: the welded links' are fixed; a moving link's is
  // composed from its parent's with the cached parent-to-link rotation and COM-to-COM vector
  // (what localPosToWorld walks); then each moves to its link frame
  LinkFrames& X = *X_WL;
  X.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (s.tree_of[i] < 0) {
      X[i] = s.X_WC_static[i];
      continue;
    }
    const btMultiBody& body = *s.trees[static_cast<size_t>(s.tree_of[i])];
    const int b = s.index_of[i];
    const Eigen::Isometry3d& X_WCp =
        X[static_cast<size_t>(s.model.LinkAt(static_cast<int>(i)).parent)];
    X[i].setIdentity();
    X[i].linear() = X_WCp.linear() * EigRot(body.getParentToLocalRot(b)).transpose();
    X[i].translation() = X_WCp.translation() + X[i].linear() * Eig(body.getRVector(b));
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
int World::NumTrees() const {
  return static_cast<int>(impl_->trees.size());
}

const btMultiBody* World::TreeOf(int link, int* index) const {
  const auto i = static_cast<size_t>(link);
  if (impl_->tree_of.at(i) < 0) return nullptr;
  if (index) *index = impl_->index_of[i];
  return impl_->trees[static_cast<size_t>(impl_->tree_of[i])].get();
}

const btCollisionObject* World::Collider(int link) const {
  return impl_->collider_of.at(static_cast<size_t>(link));
}

}  // namespace sticky::sim
