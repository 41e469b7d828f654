// Forward kinematics, the point Jacobian and gravity compensation against KDL (built from
// urdfdom's model of the same URDF) and finite differences.
#include "sticky/robot/kinematics.h"

#include <random>
#include <string>

#include <gtest/gtest.h>

#include "kdl_reference.h"
#include "test_support.h"

namespace sticky::robot {
namespace {

const std::string kHumanoid = sticky::testing::HumanoidUrdf();

Eigen::VectorXd RandomConfig(const RobotModel& m, std::mt19937_64& rng) {
  Eigen::VectorXd q(m.NumDofs());
  for (int k = 0; k < m.NumDofs(); ++k)
    q(k) = std::uniform_real_distribution<double>(m.DofLink(k).lower, m.DofLink(k).upper)(rng);
  return q;
}

class KinematicsTest : public ::testing::Test {
 protected:
  KinematicsTest()
      : model_(RobotModel::Load(kHumanoid)), kin_(model_), urdf_(urdf::parseURDFFile(kHumanoid)) {}

  // KDL's joint array for the chain from our q
  KDL::JntArray ChainQ(const testing::KdlChain& c, const Eigen::VectorXd& q) const {
    KDL::JntArray out(static_cast<unsigned>(c.joints.size()));
    for (size_t j = 0; j < c.joints.size(); ++j)
      out(static_cast<unsigned>(j)) = q(model_.DofIndex(c.joints[j]));
    return out;
  }

  RobotModel model_;
  Kinematics kin_;
  urdf::ModelInterfaceSharedPtr urdf_;
};

TEST_F(KinematicsTest, RobotFrameAndSigns) {
  // q = 0: arms hanging, palms forward; x left, y up, z forward, origin at the sacrum
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model_.NumDofs());
  const int palm = model_.LinkIndex("l_palm_center");
  auto palm_at = [&](const Eigen::VectorXd& qq) {
    return Eigen::Vector3d(kin_.Forward(qq)[static_cast<size_t>(palm)].translation());
  };
  const LinkFrames X0 = kin_.Forward(q);
  const Eigen::Vector3d p0 = palm_at(q);
  const Eigen::Vector3d shoulder =
      X0[static_cast<size_t>(model_.LinkIndex("l_upper_arm"))].translation();
  EXPECT_GT(shoulder.x(), 0.1);  // the left shoulder is on the robot's left
  EXPECT_GT(shoulder.y(), 0.4);  // above the sacrum
  EXPECT_NEAR(shoulder.y() - p0.y(), 0.30 + 0.26 + 0.06, 1e-12);          // the hand hangs below it
  EXPECT_TRUE(X0[static_cast<size_t>(palm)].linear().isIdentity(1e-12));  // palm normal +z
  EXPECT_GT(X0[static_cast<size_t>(model_.LinkIndex("r_hand"))].translation().x(), -0.3);
  EXPECT_LT(X0[static_cast<size_t>(model_.LinkIndex("r_hand"))].translation().x(), -0.15);

  auto moved = [&](const char* joint, double angle) {
    Eigen::VectorXd qq = q;
    qq(model_.DofIndex(joint)) = angle;
    return Eigen::Vector3d(palm_at(qq) - p0);
  };
  EXPECT_GT(moved("l_shoulder_flex", 0.5).z(), 0.1);  // flexion: the arm swings forward
  EXPECT_GT(moved("l_shoulder_abd", 0.5).x(), 0.1);   // abduction: out to the left
  EXPECT_GT(moved("l_elbow", 0.5).z(), 0.05);         // the elbow bends forward
  EXPECT_GT(moved("l_wrist_flex", 0.5).z(), 0.01);    // flexion toward the palm side
  EXPECT_LT(moved("l_wrist_flex", -0.5).z(), -0.01);  // extension toward the back
  EXPECT_GT(moved("l_wrist_dev", 0.3).x(), 0.005);    // radial: toward the thumb (lateral)
  {
    // pronation turns the palm normal toward the body (-x)
    Eigen::VectorXd qq = q;
    qq(model_.DofIndex("l_wrist_rot")) = 0.5;
    EXPECT_LT((kin_.Forward(qq)[static_cast<size_t>(palm)].linear() * Eigen::Vector3d::UnitZ()).x(),
              -0.3);
  }
  {
    // with the elbow at 90 degrees, internal rotation brings the hand toward the body
    Eigen::VectorXd qq = q;
    qq(model_.DofIndex("l_elbow")) = M_PI / 2;
    const Eigen::Vector3d bent = palm_at(qq);
    qq(model_.DofIndex("l_humeral_rot")) = 0.5;
    EXPECT_LT(palm_at(qq).x() - bent.x(), -0.1);
  }
  // gaze (+z of the eye): pan positive looks left, tilt positive looks down
  for (const char* eye : {"l_eye", "r_eye"}) {
    const std::string side = std::string(eye).substr(0, 1);
    Eigen::VectorXd qq = q;
    qq(model_.DofIndex(side + "_eye_pan")) = 0.3;
    qq(model_.DofIndex(side + "_eye_tilt")) = 0.3;
    const Eigen::Vector3d gaze =
        kin_.Forward(qq)[static_cast<size_t>(model_.LinkIndex(eye))].linear() *
        Eigen::Vector3d::UnitZ();
    EXPECT_GT(gaze.x(), 0.2) << eye;
    EXPECT_LT(gaze.y(), -0.2) << eye;
  }
}

TEST_F(KinematicsTest, EveryLinkFrameMatchesKdl) {
  std::mt19937_64 rng(1);
  std::vector<testing::KdlChain> chains;
  for (const Link& l : model_.Links()) chains.push_back(testing::BuildKdlChain(*urdf_, l.name));
  double worst_p = 0.0, worst_r = 0.0;
  LinkFrames X_WL;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = RandomConfig(model_, rng);
    kin_.Forward(q, &X_WL);
    for (int i = 0; i < model_.NumLinks(); ++i) {
      const auto& c = chains[static_cast<size_t>(i)];
      KDL::ChainFkSolverPos_recursive fk(c.chain);
      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(ChainQ(c, q), F), 0);
      const Eigen::Isometry3d X_kdl = testing::ToEigen(F);
      worst_p = std::max(worst_p,
                         (X_kdl.translation() - X_WL[static_cast<size_t>(i)].translation()).norm());
      worst_r = std::max(
          worst_r, (X_kdl.linear() - X_WL[static_cast<size_t>(i)].linear()).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_r, 1e-9);
  std::printf("FK vs KDL over 200 configurations x %d links: position %.2e m, rotation %.2e\n",
              model_.NumLinks(), worst_p, worst_r);
}

TEST_F(KinematicsTest, JacobianMatchesKdlAndFiniteDifferences) {
  std::mt19937_64 rng(2);
  const int n = model_.NumDofs();
  double worst_kdl = 0.0, worst_fd = 0.0;
  // points: the palm centre, every link's centre of mass, an eye's gaze point
  struct Point {
    int link;
    Eigen::Vector3d p_LP;
  };
  std::vector<Point> points{{model_.LinkIndex("l_palm_center"), Eigen::Vector3d::Zero()},
                            {model_.LinkIndex("l_eye"), Eigen::Vector3d(0, 0, 0.5)}};
  for (int i = 0; i < model_.NumLinks(); ++i) points.push_back({i, model_.LinkAt(i).p_LCm});

  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::VectorXd q = RandomConfig(model_, rng);
    const LinkFrames X_WL = kin_.Forward(q);
    for (const Point& pt : points) {
      const Jacobian J = kin_.PointJacobian(X_WL, pt.link, pt.p_LP);
      ASSERT_EQ(J.cols(), n);
      const Eigen::Isometry3d& X_WB = X_WL[static_cast<size_t>(pt.link)];

      // KDL: the chain's Jacobian moved to the point
      const auto c = testing::BuildKdlChain(*urdf_, model_.LinkAt(pt.link).name);
      if (!c.joints.empty()) {
        KDL::ChainJntToJacSolver solver(c.chain);
        KDL::Jacobian jk(static_cast<unsigned>(c.joints.size()));
        ASSERT_GE(solver.JntToJac(ChainQ(c, q), jk), 0);
        const Eigen::Vector3d offset = X_WB.linear() * pt.p_LP;
        jk.changeRefPoint(KDL::Vector(offset.x(), offset.y(), offset.z()));
        for (size_t j = 0; j < c.joints.size(); ++j) {
          const int k = model_.DofIndex(c.joints[j]);
          for (int r = 0; r < 6; ++r)
            worst_kdl = std::max(
                worst_kdl,
                std::abs(jk(static_cast<unsigned>(r), static_cast<unsigned>(j)) - J(r, k)));
        }
      }
      // columns of joints not on the chain are zero
      for (int k = 0; k < n; ++k) {
        if (!model_.DofMovesLink(k, pt.link)) {
          EXPECT_TRUE(J.col(k).isZero(0.0));
        }
      }

      // central differences: the point's motion and the link's rotation
      const double h = 1e-6;
      for (int k = 0; k < n; ++k) {
        Eigen::VectorXd qp = q, qm = q;
        qp(k) += h;
        qm(k) -= h;
        const LinkFrames Xp = kin_.Forward(qp), Xm = kin_.Forward(qm);
        const Eigen::Isometry3d& Bp = Xp[static_cast<size_t>(pt.link)];
        const Eigen::Isometry3d& Bm = Xm[static_cast<size_t>(pt.link)];
        const Eigen::Vector3d v = (Bp * pt.p_LP - Bm * pt.p_LP) / (2 * h);
        const Eigen::AngleAxisd dR(Bp.linear() * Bm.linear().transpose());
        const Eigen::Vector3d w = dR.axis() * dR.angle() / (2 * h);
        worst_fd = std::max(worst_fd, (v - J.col(k).head<3>()).cwiseAbs().maxCoeff());
        worst_fd = std::max(worst_fd, (w - J.col(k).tail<3>()).cwiseAbs().maxCoeff());
      }
    }
  }
  EXPECT_LT(worst_kdl, 1e-7);
  EXPECT_LT(worst_fd, 1e-7);
  std::printf("Jacobian: KDL %.2e, finite differences %.2e\n", worst_kdl, worst_fd);
}

TEST_F(KinematicsTest, GravityCompensationIsTheSumOfComJacobiansAndMatchesKdl) {
  std::mt19937_64 rng(3);
  const Eigen::Vector3d g(0.0, -9.81, 0.0);
  const KDL::Tree tree = testing::BuildKdlTree(*urdf_);
  KDL::TreeIdSolver_RNE rne(tree, KDL::Vector(g.x(), g.y(), g.z()));
  // KDL's joint numbering, by name
  std::vector<unsigned> kdl_index(static_cast<size_t>(model_.NumDofs()));
  for (const auto& [name, element] : tree.getSegments()) {
    const KDL::Joint& j = GetTreeElementSegment(element).getJoint();
    if (j.getType() != KDL::Joint::Fixed)
      kdl_index[static_cast<size_t>(model_.DofIndex(j.getName()))] = GetTreeElementQNr(element);
  }
  ASSERT_EQ(tree.getNrOfJoints(), static_cast<unsigned>(model_.NumDofs()));

  double worst_sum = 0.0, worst_kdl = 0.0, biggest = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::VectorXd q = RandomConfig(model_, rng);
    const LinkFrames X_WL = kin_.Forward(q);
    const Eigen::VectorXd tau = kin_.GravityCompensation(X_WL, g);

    Eigen::VectorXd sum = Eigen::VectorXd::Zero(model_.NumDofs());
    for (int i = 0; i < model_.NumLinks(); ++i) {
      const Link& l = model_.LinkAt(i);
      sum -= kin_.PointJacobian(X_WL, i, l.p_LCm).topRows<3>().transpose() * (l.mass * g);
    }
    worst_sum = std::max(worst_sum, (tau - sum).cwiseAbs().maxCoeff());

    const unsigned nj = tree.getNrOfJoints();
    KDL::JntArray qk(nj), zero(nj), torques(nj);
    for (int k = 0; k < model_.NumDofs(); ++k) qk(kdl_index[static_cast<size_t>(k)]) = q(k);
    ASSERT_GE(rne.CartToJnt(qk, zero, zero, KDL::WrenchMap(), torques), 0);
    for (int k = 0; k < model_.NumDofs(); ++k)
      worst_kdl =
          std::max(worst_kdl, std::abs(torques(kdl_index[static_cast<size_t>(k)]) - tau(k)));
    biggest = std::max(biggest, tau.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_sum, 1e-12);
  EXPECT_LT(worst_kdl, 1e-10);
  EXPECT_GT(biggest, 5.0);  // the shoulder does carry the arm
  std::printf("gravity torques (max %.1f N m): vs sum of J^T m g %.2e, vs KDL RNE %.2e N m\n",
              biggest, worst_sum, worst_kdl);
}

}  // namespace
}  // namespace sticky::robot
