// Damped-least-squares IK for the palm: reachable targets to 1 mm, unreachable ones to the
// nearest reachable point, never outside the limits minus the margin.
#include "sticky/robot/ik.h"

#include <chrono>
#include <cstdio>
#include <random>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eigen_matchers.h"
#include "postures.h"
#include "test_support.h"

namespace sticky::robot {
namespace {

using sticky::testing::IsNear;

const std::string kHumanoid = sticky::testing::HumanoidUrdf();

class IkTest : public ::testing::Test {
 protected:
  IkTest()
      : model_(RobotModel::Load(kHumanoid)),
        kin_(model_),
        ik_(model_),
        palm_(model_.LinkIndex("l_palm_center")),
        arm_(model_.ChainDofs(palm_)) {}

  // uniform in the IK's box (limits minus the margin)
  Eigen::VectorXd RandomConfig(std::mt19937_64& rng) const {
    Eigen::VectorXd q(model_.NumDofs());
    for (int k = 0; k < model_.NumDofs(); ++k)
      q(k) = std::uniform_real_distribution<double>(ik_.Lower()(k), ik_.Upper()(k))(rng);
    return q;
  }
  Eigen::Vector3d Palm(const Eigen::VectorXd& q) const {
    return kin_.Forward(q)[static_cast<size_t>(palm_)].translation();
  }
  void ExpectInBox(const Eigen::VectorXd& q) const {
    const double m = ik_.Params().limit_margin;
    for (int k = 0; k < model_.NumDofs(); ++k) {
      EXPECT_GE(q(k), model_.DofLink(k).lower + m - 1e-12) << model_.DofLink(k).joint;
      EXPECT_LE(q(k), model_.DofLink(k).upper - m + 1e-12) << model_.DofLink(k).joint;
      EXPECT_GE(q(k), ik_.Lower()(k));
      EXPECT_LE(q(k), ik_.Upper()(k));
    }
  }
  IkTarget Target(const Eigen::Vector3d& p) const {
    IkTarget t;
    t.link = palm_;
    t.p_WT = p;
    return t;
  }

  RobotModel model_;
  Kinematics kin_;
  Ik ik_;
  int palm_;
  std::vector<int> arm_;
};

// a posture to start from: the arm forward, elbow bent, the rest at mid-range
Eigen::VectorXd Ready(const RobotModel& m) {
  return testing::ArmForward(m, m.MidRange());
}

TEST_F(IkTest, ReachesRandomReachableTargets) {
  std::mt19937_64 rng(6);
  const Eigen::VectorXd seed = Ready(model_);
  double worst = 0.0;
  int iterations = 0, max_iterations = 0, restarted = 0;
  const int trials = 300;
  double seconds = 0.0;
  for (int trial = 0; trial < trials; ++trial) {
    const Eigen::Vector3d p = Palm(RandomConfig(rng));
    // from the ready posture, and warm-started from a random one
    for (const Eigen::VectorXd& q0 : {seed, RandomConfig(rng)}) {
      const auto t0 = std::chrono::steady_clock::now();
      const IkResult r = ik_.Solve(Target(p), q0);
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      EXPECT_TRUE(r.reached) << trial << ": error " << r.position_error;
      EXPECT_THAT(Palm(r.q), IsNear(p, 1e-3)) << trial;
      EXPECT_NEAR((Palm(r.q) - p).norm(), r.position_error, 1e-12);
      ExpectInBox(r.q);
      // only the arm moved
      for (int k = 0; k < model_.NumDofs(); ++k) {
        if (std::find(arm_.begin(), arm_.end(), k) == arm_.end()) {
          EXPECT_EQ(r.q(k), std::clamp(q0(k), ik_.Lower()(k), ik_.Upper()(k)));
        }
      }
      worst = std::max(worst, r.position_error);
      iterations += r.iterations;
      max_iterations = std::max(max_iterations, r.iterations);
      restarted += r.starts > 1;
    }
  }
  std::printf(
      "IK, %d reachable targets: worst error %.2e m, %.1f iterations on average (max %d), "
      "%d needed restarts, %.1f us per solve\n",
      2 * trials, worst, iterations / (2.0 * trials), max_iterations, restarted,
      1e6 * seconds / (2 * trials));
}

TEST_F(IkTest, UnreachableTargetsGiveTheNearestReachablePoint) {
  // a cloud of postures in the box: none may come nearer than the IK's answer
  std::mt19937_64 rng(7);
  std::vector<Eigen::Vector3d> cloud;
  for (int s = 0; s < 20000; ++s) cloud.push_back(Palm(RandomConfig(rng)));

  const Eigen::Vector3d shoulder =
      kin_.Forward(Ready(model_))[static_cast<size_t>(model_.LinkIndex("l_upper_arm"))]
          .translation();
  const std::vector<Eigen::Vector3d> directions = {
      {0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {1, 1, 1}, {-0.3, 0.2, 1}, {1, -1, 0.5}};
  double seconds = 0.0;
  int solves = 0;
  for (Eigen::Vector3d d : directions) {
    d.normalize();
    for (double far : {0.8, 1.5, 5.0}) {
      const Eigen::Vector3d t = shoulder + far * d;
      const auto t0 = std::chrono::steady_clock::now();
      const IkResult r = ik_.Solve(Target(t), Ready(model_));
      seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++solves;
      ExpectInBox(r.q);
      EXPECT_FALSE(r.reached);
      double best = 1e9;
      for (const auto& p : cloud) best = std::min(best, (p - t).norm());
      EXPECT_LE(r.position_error, best + 1e-6) << d.transpose() << " at " << far;
      EXPECT_GT(r.position_error, far - 0.7);  // the arm is shorter than 0.7 m

      // a stationary point within the box: no joint can still reduce the distance
      const LinkFrames X = kin_.Forward(r.q);
      const Eigen::Vector3d e = X[static_cast<size_t>(palm_)].translation() - t;
      const Jacobian J = kin_.PointJacobian(X, palm_, Eigen::Vector3d::Zero());
      for (int k : arm_) {
        const double g = J.col(k).head<3>().dot(e) / e.norm();  // d|e|/dq_k
        const bool at_lower = r.q(k) <= ik_.Lower()(k) + 1e-9;
        const bool at_upper = r.q(k) >= ik_.Upper()(k) - 1e-9;
        if (!at_lower) {
          EXPECT_LT(g, 1e-4) << model_.DofLink(k).joint;  // going down is no help
        }
        if (!at_upper) {
          EXPECT_GT(g, -1e-4) << model_.DofLink(k).joint;  // going up is no help
        }
      }
    }
  }
  std::printf("IK, unreachable targets: %.0f us per solve (%d starts each)\n",
              1e6 * seconds / solves, 1 + ik_.Params().restarts);
}

TEST_F(IkTest, PalmNormalTask) {
  std::mt19937_64 rng(8);
  for (int trial = 0; trial < 100; ++trial) {
    // position and palm normal of a random posture: reachable together
    const LinkFrames X = kin_.Forward(RandomConfig(rng));
    IkTarget t = Target(X[static_cast<size_t>(palm_)].translation());
    t.normal_weight = 0.1;  // 1 rad of normal error weighs as 10 cm
    t.n_WT = X[static_cast<size_t>(palm_)].linear() * t.n_L;
    const IkResult r = ik_.Solve(t, Ready(model_));
    ExpectInBox(r.q);
    EXPECT_LT(r.position_error, 1e-3) << trial;
    EXPECT_LT(r.normal_error, 1e-2) << trial;
  }
}

TEST_F(IkTest, SeedOutsideTheLimitsStillGivesAnAnswerInside) {
  Eigen::VectorXd q0 = model_.UpperLimits().array() + 1.0;
  const IkResult r = ik_.Solve(Target(Eigen::Vector3d(0.2, 0.25, 0.3)), q0);
  ExpectInBox(r.q);
  EXPECT_TRUE(r.reached) << r.position_error;
}

TEST_F(IkTest, TargetsAroundThePapersCircleAreReached) {
  // the circle of the paper's Fig. 5 start, 10 cm radius in the frontal plane, centred
  // about 30 cm in front of the robot (PLATFORM.md found (0.18, 0.28, 0.30) comfortable)
  auto on_circle = [](double a) {
    return Eigen::Vector3d(0.18 + 0.1 * std::cos(a), 0.28 + 0.1 * std::sin(a), 0.30);
  };
  Eigen::VectorXd q = ik_.Solve(Target(on_circle(0.0)), Ready(model_)).q;
  for (int s = 1; s <= 100; ++s) {
    const IkResult r = ik_.Solve(Target(on_circle(2 * M_PI * s / 100)), q);
    EXPECT_TRUE(r.reached) << s;
    EXPECT_EQ(r.starts, 1) << s;  // the warm start suffices
    // warm start: consecutive solutions stay close (no jumps along the circle)
    EXPECT_LT((r.q - q).cwiseAbs().maxCoeff(), 0.05) << s;
    q = r.q;
  }
}

}  // namespace
}  // namespace sticky::robot
