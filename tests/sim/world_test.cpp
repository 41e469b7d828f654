// The Bullet world: the multibody's frames against our kinematics, Bullet's own
// localPosToWorld / localDirToWorld and KDL; gravity compensation holding the arm still;
// joint limits; the set-up the platform notes ask for (no damping, colliders everywhere).
#include "sticky/sim/world.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include <BulletCollision/BroadphaseCollision/btBroadphaseProxy.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <gtest/gtest.h>

#include "postures.h"

#include "kdl_reference.h"
#include "test_support.h"

namespace sticky::sim {

using robot::Kinematics;
using robot::Link;
using robot::LinkFrames;
using robot::RobotModel;
namespace {

const std::string kHumanoid = sticky::testing::HumanoidUrdf();

Eigen::Vector3d Eig(const btVector3& v) {
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}

// uniform within the limits pulled in by `margin`
Eigen::VectorXd RandomConfig(const RobotModel& m, std::mt19937_64& rng, double margin = 0.0) {
  Eigen::VectorXd q(m.NumDofs());
  for (int k = 0; k < m.NumDofs(); ++k)
    q(k) = std::uniform_real_distribution<double>(m.DofLink(k).lower + margin,
                                                  m.DofLink(k).upper - margin)(rng);
  return q;
}

// a sticky-hands posture (postures.h), the head tilted and the eyes turned
Eigen::VectorXd Ready(const RobotModel& m) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.NumDofs());
  q(m.DofIndex("neck_tilt")) = 0.3;
  q(m.DofIndex("l_eye_pan")) = 0.2;
  q(m.DofIndex("r_eye_pan")) = 0.25;
  q(m.DofIndex("l_eye_tilt")) = 0.2;
  q(m.DofIndex("r_eye_tilt")) = 0.2;
  return testing::ArmForward(m, q);
}

class WorldTest : public ::testing::Test {
 protected:
  WorldTest() : model_(RobotModel::Load(kHumanoid)), kin_(model_) {}
  RobotModel model_;
  Kinematics kin_;
};

TEST_F(WorldTest, SetUpAsThePlatformNotesSay) {
  World world(model_);
  EXPECT_EQ(world.Params().dt, 1.0 / 500.0);
  for (int t = 0; t < model_.NumLinks(); ++t) {
    const btMultiBody* body = world.TreeOf(t);
    if (!body) continue;
    EXPECT_TRUE(body->hasFixedBase());
    EXPECT_EQ(body->getLinearDamping(), 0.0);
    EXPECT_EQ(body->getAngularDamping(), 0.0);
    EXPECT_FALSE(body->hasSelfCollision());
    EXPECT_FALSE(body->getCanSleep());
  }
  // every moving link has a collider; only the palm's collides with anything
  for (int i = 0; i < model_.NumLinks(); ++i) {
    const btCollisionObject* col = world.Collider(i);
    if (!world.TreeOf(i)) {
      // a welded link without shapes needs none
      EXPECT_EQ(col, nullptr) << model_.LinkAt(i).name;
      continue;
    }
    ASSERT_NE(col, nullptr) << model_.LinkAt(i).name;
    const int mask = col->getBroadphaseHandle()->m_collisionFilterMask;
    if (model_.LinkAt(i).name == "l_palm") {
      EXPECT_NE(mask, 0);
    } else {
      EXPECT_EQ(mask, 0) << model_.LinkAt(i).name;
    }
  }
  // moving links are heavy enough to rotate for a PD loop at 500 Hz
  for (int k = 0; k < model_.NumDofs(); ++k) {
    int b = -1;
    const btMultiBody* body = world.TreeOf(model_.DofLinkIndex(k), &b);
    ASSERT_NE(body, nullptr);
    const btVector3 I = body->getLinkInertia(b);
    EXPECT_GE(I.x(), 1e-3);
    EXPECT_GE(I.y(), 1e-3);
    EXPECT_GE(I.z(), 1e-3);
    EXPECT_EQ(body->getLinkMass(b), model_.DofLink(k).mass);
  }
}

// with branch_bodies the links welded to the base are no multibody's; the arm and the head
// are one each, so a contact row on the palm spans the arm's 8 links rather than all 18
TEST_F(WorldTest, EachMovingBranchIsAMultibodyOfItsOwn) {
  WorldParams branches;
  branches.branch_bodies = true;
  World world(model_, branches);
  ASSERT_EQ(world.NumTrees(), 2);
  for (const char* welded : {"torso", "r_upper_arm", "r_forearm", "r_hand"})
    EXPECT_EQ(world.TreeOf(model_.LinkIndex(welded)), nullptr) << welded;
  EXPECT_EQ(world.TreeOf(0), nullptr);
  int palm = -1, neck = -1;
  const btMultiBody* arm = world.TreeOf(model_.LinkIndex("l_palm_center"), &palm);
  const btMultiBody* head = world.TreeOf(model_.LinkIndex("neck"), &neck);
  ASSERT_NE(arm, nullptr);
  ASSERT_NE(head, nullptr);
  EXPECT_NE(arm, head);
  EXPECT_EQ(arm->getNumLinks(), 8);  // 7 joints and the palm's centre
  EXPECT_EQ(arm->getNumDofs(), 7);
  EXPECT_EQ(palm, 7);
  EXPECT_EQ(head->getNumLinks(), 6);  // the neck's 2 joints and the eyes' 4
  EXPECT_EQ(head->getNumDofs(), 6);
  EXPECT_EQ(neck, 0);
  for (const char* l : {"head", "l_eye", "r_eye_gimbal"})
    EXPECT_EQ(world.TreeOf(model_.LinkIndex(l)), head) << l;
  for (const char* l : {"l_shoulder_flex_link", "l_forearm", "l_palm"})
    EXPECT_EQ(world.TreeOf(model_.LinkIndex(l)), arm) << l;
  // the welded links sit where the kinematics puts them, whatever the joints do
  const LinkFrames X = world.Frames();
  const LinkFrames K = kin_.Forward(Eigen::VectorXd::Zero(model_.NumDofs()));
  EXPECT_LT((X[static_cast<size_t>(model_.LinkIndex("r_hand"))].matrix() -
             K[static_cast<size_t>(model_.LinkIndex("r_hand"))].matrix())
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

// the branches move as the whole body does: the same torques from the same state give the
// same joint motion to rounding, and the same frames
TEST_F(WorldTest, TheBranchesMoveAsTheWholeBodyDoes) {
  WorldParams branches;
  branches.branch_bodies = true;
  World whole(model_), split(model_, branches);
  std::mt19937_64 rng(7);
  const Eigen::VectorXd q0 = RandomConfig(model_, rng);
  const Eigen::VectorXd v0 = Eigen::VectorXd::Constant(model_.NumDofs(), 0.3);
  whole.SetJointState(q0, v0);
  split.SetJointState(q0, v0);
  LinkFrames X;
  double worst_q = 0, worst_frame = 0;
  for (int s = 0; s < 500; ++s) {
    whole.Frames(&X);
    // gravity compensation and a PD toward q0 with a swing in time: every joint moves
    Eigen::VectorXd tau = kin_.GravityCompensation(X, whole.Params().gravity) -
                          2.0 * (whole.JointPositions() - q0) - 0.1 * whole.JointVelocities();
    tau.array() += 0.05 * std::sin(0.02 * s);
    whole.SetJointTorques(tau);
    split.SetJointTorques(tau);
    whole.Step();
    split.Step();
    worst_q =
        std::max(worst_q, (whole.JointPositions() - split.JointPositions()).cwiseAbs().maxCoeff());
  }
  const LinkFrames A = whole.Frames(), B = split.Frames();
  for (size_t i = 0; i < A.size(); ++i)
    worst_frame = std::max(worst_frame, (A[i].matrix() - B[i].matrix()).cwiseAbs().maxCoeff());
  std::printf("1 s apart: joints %.2e rad, frames %.2e\n", worst_q, worst_frame);
  EXPECT_GT((whole.JointPositions() - q0).cwiseAbs().maxCoeff(), 0.01);  // it moved
  EXPECT_LT(worst_q, 1e-9);
  EXPECT_LT(worst_frame, 1e-9);
}

TEST_F(WorldTest, FramesMatchKinematicsBulletAndKdl) {
  for (const bool branches : {false, true}) {
    SCOPED_TRACE(branches ? "branch bodies" : "one body");
    WorldParams wp;
    wp.branch_bodies = branches;
    World world(model_, wp);
    auto urdf = urdf::parseURDFFile(kHumanoid);
    std::vector<testing::KdlChain> chains;
    for (const Link& l : model_.Links()) chains.push_back(testing::BuildKdlChain(*urdf, l.name));

    std::mt19937_64 rng(4);
    double worst_kin = 0.0, worst_bullet = 0.0, worst_kdl = 0.0, worst_collider = 0.0;
    for (int trial = 0; trial < 100; ++trial) {
      const Eigen::VectorXd q = RandomConfig(model_, rng);
      world.SetJointState(q, Eigen::VectorXd::Zero(model_.NumDofs()));
      EXPECT_EQ((world.JointPositions() - q).cwiseAbs().maxCoeff(), 0.0);
      const LinkFrames X_WL = world.Frames();
      const LinkFrames X_kin = kin_.Forward(q);
      for (int i = 0; i < model_.NumLinks(); ++i) {
        const Eigen::Isometry3d& X = X_WL[static_cast<size_t>(i)];
        worst_kin = std::max(
            worst_kin, (X.matrix() - X_kin[static_cast<size_t>(i)].matrix()).cwiseAbs().maxCoeff());

        // Bullet's own calls on its COM frame (a moving link's)
        const Eigen::Isometry3d X_WC = X * world.X_LC(i);
        int b = -1;
        if (const btMultiBody* body = world.TreeOf(i, &b)) {
          Eigen::Matrix4d bt = Eigen::Matrix4d::Identity();
          bt.block<3, 1>(0, 3) = Eig(body->localPosToWorld(b, btVector3(0, 0, 0)));
          for (int c = 0; c < 3; ++c) {
            btVector3 e(0, 0, 0);
            e[c] = 1.0;
            bt.block<3, 1>(0, c) = Eig(body->localDirToWorld(b, e));
          }
          worst_bullet = std::max(worst_bullet, (X_WC.matrix() - bt).cwiseAbs().maxCoeff());
        }

        // the collider is where the link is
        if (const btCollisionObject* col = world.Collider(i)) {
          const btTransform& T = col->getWorldTransform();
          Eigen::Matrix4d ct = Eigen::Matrix4d::Identity();
          ct.block<3, 1>(0, 3) = Eig(T.getOrigin());
          for (int c = 0; c < 3; ++c) ct.block<3, 1>(0, c) = Eig(T.getBasis().getColumn(c));
          worst_collider = std::max(worst_collider, (X_WC.matrix() - ct).cwiseAbs().maxCoeff());
        }

        // KDL from the same URDF
        const auto& ch = chains[static_cast<size_t>(i)];
        KDL::JntArray qk(static_cast<unsigned>(ch.joints.size()));
        for (size_t j = 0; j < ch.joints.size(); ++j)
          qk(static_cast<unsigned>(j)) = q(model_.DofIndex(ch.joints[j]));
        KDL::Frame F;
        KDL::ChainFkSolverPos_recursive(ch.chain).JntToCart(qk, F);
        worst_kdl =
            std::max(worst_kdl, (X.matrix() - testing::ToEigen(F).matrix()).cwiseAbs().maxCoeff());
      }
    }
    EXPECT_LT(worst_kin, 1e-12);
    EXPECT_LT(worst_bullet, 1e-12);
    EXPECT_LT(worst_collider, 1e-12);
    EXPECT_LT(worst_kdl, 1e-9);
    std::printf(
        "Bullet frames vs kinematics %.2e, vs localPosToWorld/localDirToWorld %.2e, "
        "vs KDL %.2e, colliders %.2e\n",
        worst_kin, worst_bullet, worst_kdl, worst_collider);
  }
}

// runs 2 s at 500 Hz from rest at q0 with gravity compensation from Bullet's frames (or
// none) and returns the largest joint drift
double Drift(const RobotModel& model, const Kinematics& kin, const Eigen::VectorXd& q0,
             bool compensate, int steps = 1000) {
  World world(model);
  world.SetJointState(q0, Eigen::VectorXd::Zero(model.NumDofs()));
  LinkFrames X_WL;
  double drift = 0.0;
  for (int s = 0; s < steps; ++s) {
    if (compensate) {
      world.Frames(&X_WL);
      world.SetJointTorques(kin.GravityCompensation(X_WL, world.Params().gravity));
    }
    world.Step();
    drift = std::max(drift, (world.JointPositions() - q0).cwiseAbs().maxCoeff());
  }
  EXPECT_NEAR(world.Time(), steps * world.Params().dt, 1e-12);
  return drift;
}

TEST_F(WorldTest, GravityCompensationHoldsThePose) {
  // 2 s at 500 Hz: under 1e-6 rad of drift on every joint
  const double ready = Drift(model_, kin_, Ready(model_), true);
  EXPECT_LT(ready, 1e-6);
  std::mt19937_64 rng(5);
  double worst = ready;
  for (int trial = 0; trial < 5; ++trial) {
    const double d = Drift(model_, kin_, RandomConfig(model_, rng, 0.1), true);
    EXPECT_LT(d, 1e-6) << trial;
    worst = std::max(worst, d);
  }
  // and without it the arm falls: the test can fail
  const double falls = Drift(model_, kin_, Ready(model_), false, 250);
  EXPECT_GT(falls, 0.1);
  std::printf("drift over 2 s with gravity compensation: %.2e rad (without, in 0.5 s: %.2f)\n",
              worst, falls);
}

// Kinematics::MassMatrix is the mass matrix Bullet integrates: from rest (no Coriolis
// terms), gravity compensation plus M a makes the joints accelerate by a, on the arm (the
// controller's block) and on the whole robot, at random postures. Both use the same inertia
// floor (kMinLinkInertia): without it the model is measurably wrong on the wrist.
TEST_F(WorldTest, MassMatrixIsTheOneBulletIntegrates) {
  const std::vector<int> arm = model_.ChainDofs(model_.LinkIndex("l_palm_center"));
  std::vector<int> all(static_cast<size_t>(model_.NumDofs()));
  for (int k = 0; k < model_.NumDofs(); ++k) all[static_cast<size_t>(k)] = k;
  ASSERT_EQ(arm.size(), 7u);
  const Kinematics bare(model_, 0.0);  // the URDF's inertias, no floor
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double worst = 0.0, worst_bare = 0.0, biggest = 0.0;
  for (int trial = 0; trial < 8; ++trial) {
    const std::vector<int>& dofs = trial % 2 == 0 ? arm : all;
    World world(model_);
    const Eigen::VectorXd q = trial == 0 ? Ready(model_) : RandomConfig(model_, rng, 0.15);
    world.SetJointState(q, Eigen::VectorXd::Zero(model_.NumDofs()));
    const LinkFrames X = world.Frames();
    Eigen::MatrixXd M, M_bare;
    kin_.MassMatrix(X, dofs, &M);
    bare.MassMatrix(X, dofs, &M_bare);
    ASSERT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12);
    Eigen::VectorXd a(static_cast<Eigen::Index>(dofs.size()));
    for (Eigen::Index i = 0; i < a.size(); ++i) a(i) = gauss(rng);
    Eigen::VectorXd tau = kin_.GravityCompensation(X, world.Params().gravity);
    const Eigen::VectorXd Ma = M * a;
    for (Eigen::Index i = 0; i < a.size(); ++i) tau(dofs[static_cast<size_t>(i)]) += Ma(i);
    world.SetJointTorques(tau);
    world.Step();
    const Eigen::VectorXd qdd = world.JointVelocities() / world.Params().dt;
    double err = 0.0;
    for (Eigen::Index i = 0; i < a.size(); ++i)
      err = std::max(err, std::abs(qdd(dofs[static_cast<size_t>(i)]) - a(i)));
    // the joints outside the block stay still (the arm's block is exact on its own)
    for (int k = 0; k < model_.NumDofs(); ++k)
      if (std::find(dofs.begin(), dofs.end(), k) == dofs.end()) {
        // the neck and eyes carry none of the arm's inertia: they do not move
        EXPECT_LT(std::abs(qdd(k)), 1e-9) << model_.DofLink(k).joint;
      }
    worst = std::max(worst, err / a.cwiseAbs().maxCoeff());
    // the same torques from the floorless model miss
    const Eigen::VectorXd a_bare = M_bare.ldlt().solve(Ma);
    worst_bare = std::max(worst_bare, (a_bare - a).cwiseAbs().maxCoeff() / a.cwiseAbs().maxCoeff());
    biggest = std::max(biggest, M.diagonal().maxCoeff());
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(worst_bare, 0.05);
  EXPECT_GT(biggest, 0.1);  // kg m^2: the shoulder moves the whole arm
  std::printf("mass matrix vs Bullet's accelerations: %.2e relative (floorless model: %.2f)\n",
              worst, worst_bare);
}

TEST_F(WorldTest, JointLimitsHold) {
  // the arm held forward, the forearm falls open: the elbow stops at its straight limit
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model_.NumDofs());
  q0(model_.DofIndex("l_shoulder_flex")) = M_PI / 2;
  q0(model_.DofIndex("l_elbow")) = 0.3;
  const int elbow = model_.DofIndex("l_elbow");
  for (bool limits : {true, false}) {
    WorldParams p;
    p.joint_limits = limits;
    World world(model_, p);
    world.SetJointState(q0, Eigen::VectorXd::Zero(model_.NumDofs()));
    double lowest = q0(elbow);
    LinkFrames X_WL;
    for (int s = 0; s < 500; ++s) {
      // hold everything but the elbow against gravity
      world.Frames(&X_WL);
      Eigen::VectorXd tau = kin_.GravityCompensation(X_WL, p.gravity);
      tau(elbow) = 0.0;
      world.SetJointTorques(tau);
      world.Step();
      lowest = std::min(lowest, world.JointPositions()(elbow));
    }
    if (limits) {
      EXPECT_GT(lowest, -0.02);
    } else {
      EXPECT_LT(lowest, -0.2);
    }
  }
}

TEST_F(WorldTest, ThePalmTouchesABodyAndNothingElseDoes) {
  // the arm hangs (q = 0), the palm faces forward; two light spheres drift backward, one
  // onto the palm, one through the forearm
  World world(model_);
  btMultiBodyDynamicsWorld& bw = world.BulletWorld();
  const LinkFrames X = world.Frames();
  const Eigen::Isometry3d& X_WPc = X[static_cast<size_t>(model_.LinkIndex("l_palm_center"))];
  const Eigen::Vector3d forearm =
      X[static_cast<size_t>(model_.LinkIndex("l_forearm"))] * Eigen::Vector3d(0, -0.1, 0);
  const double r = 0.03;
  btSphereShape sphere(r);
  std::vector<std::unique_ptr<btRigidBody>> balls;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(X_WPc.translation() + Eigen::Vector3d(0, 0, r + 0.005)),
        Eigen::Vector3d(forearm + Eigen::Vector3d(0, 0, r + 0.005))}) {
    btRigidBody::btRigidBodyConstructionInfo info(0.3, nullptr, &sphere,
                                                  btVector3(1e-4, 1e-4, 1e-4));
    info.m_startWorldTransform.setOrigin(btVector3(p.x(), p.y(), p.z()));
    auto ball = std::make_unique<btRigidBody>(info);
    ball->setFlags(ball->getFlags() | BT_DISABLE_WORLD_GRAVITY);
    bw.addRigidBody(ball.get());
    ball->setGravity(btVector3(0, 0, 0));
    ball->setActivationState(DISABLE_DEACTIVATION);
    ball->setLinearVelocity(btVector3(0, 0, -0.1));
    balls.push_back(std::move(ball));
  }
  const btCollisionObject* palm = world.Collider(model_.LinkIndex("l_palm"));
  bool palm_touched = false;
  int other_contacts = 0;
  for (int s = 0; s < 50; ++s) {
    world.Step();
    btDispatcher* d = bw.getDispatcher();
    for (int m = 0; m < d->getNumManifolds(); ++m) {
      const btPersistentManifold* pm = d->getManifoldByIndexInternal(m);
      if (pm->getNumContacts() == 0) continue;
      const bool with_palm = pm->getBody0() == palm || pm->getBody1() == palm;
      const bool with_ball0 = pm->getBody0() == balls[0].get() || pm->getBody1() == balls[0].get();
      if (with_palm && with_ball0) {
        palm_touched = true;
        // on the palm surface, near its centre, pushing along the palm normal
        const btManifoldPoint& c = pm->getContactPoint(0);
        const Eigen::Vector3d p =
            Eig(pm->getBody0() == palm ? c.getPositionWorldOnA() : c.getPositionWorldOnB());
        const Eigen::Vector3d p_PcP = X_WPc.inverse() * p;
        EXPECT_LT(std::abs(p_PcP.z()), 2e-3);
        EXPECT_LT(p_PcP.head<2>().norm(), 0.01);
        EXPECT_GT(std::abs(Eig(c.m_normalWorldOnB).z()), 0.99);
      } else {
        ++other_contacts;
      }
    }
  }
  EXPECT_TRUE(palm_touched);
  EXPECT_EQ(other_contacts, 0);
  // the second ball went through the forearm unhindered
  EXPECT_NEAR(balls[1]->getLinearVelocity().z(), -0.1, 1e-9);
  for (auto& b : balls) bw.removeRigidBody(b.get());
}

TEST_F(WorldTest, StepTiming) {
  World world(model_);
  world.SetJointState(Ready(model_), Eigen::VectorXd::Zero(model_.NumDofs()));
  LinkFrames X_WL;
  const int steps = 2000;
  double control = 0.0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) {
    const auto c0 = std::chrono::steady_clock::now();
    world.Frames(&X_WL);
    world.SetJointTorques(kin_.GravityCompensation(X_WL, world.Params().gravity));
    control += std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
    world.Step();
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("one 500 Hz step: %.1f us (frames + gravity compensation %.1f us); %.0fx real time\n",
              1e6 * (total - control) / steps, 1e6 * control / steps,
              steps * world.Params().dt / total);
  EXPECT_LT((world.JointPositions() - Ready(model_)).cwiseAbs().maxCoeff(), 1e-6);
}

}  // namespace
}  // namespace sticky::sim
