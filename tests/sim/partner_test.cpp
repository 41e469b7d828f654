// The partner's hand and the palm contact: a steady push along the palm normal gives the
// spring's force (k times the depth of the target inside the palm), read back from Bullet's
// contact impulses; no contact reads zero; the hand tracks a moving target in free space;
// runs are bit-identical.
#include "sticky/sim/partner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "postures.h"

#include "eigen_matchers.h"
#include "sticky/robot/kinematics.h"
#include "sticky/sim/contact.h"
#include "sticky/sim/world.h"
#include "test_support.h"

namespace sticky::sim {

using robot::Kinematics;
using robot::LinkFrames;
using robot::RobotModel;
namespace {

using sticky::testing::IsNear;

const std::string kHumanoid = sticky::testing::HumanoidUrdf();

// the sticky-hands posture: palm turned forward
Eigen::VectorXd Ready(const RobotModel& m) {
  return testing::ArmForward(m, Eigen::VectorXd::Zero(m.NumDofs()));
}

// gravity compensation plus a joint PD hold at q0: stiff on the shoulder and elbow, softer
// on the light wrist links (kd dt / I well below 1, PLATFORM.md)
class Hold {
 public:
  Hold(const RobotModel& m, const Eigen::VectorXd& q0) : kin_(m), q0_(q0) {
    kp_ = Eigen::VectorXd::Zero(m.NumDofs());
    kd_ = Eigen::VectorXd::Zero(m.NumDofs());
    for (const char* j : {"l_shoulder_flex", "l_shoulder_abd", "l_humeral_rot", "l_elbow"}) {
      kp_(m.DofIndex(j)) = 2000.0;
      kd_(m.DofIndex(j)) = 10.0;
    }
    for (const char* j : {"l_wrist_rot", "l_wrist_flex", "l_wrist_dev"}) {
      kp_(m.DofIndex(j)) = 100.0;
      kd_(m.DofIndex(j)) = 0.2;
    }
  }
  void Apply(World& w) {
    w.Frames(&X_);
    const Eigen::VectorXd q = w.JointPositions(), v = w.JointVelocities();
    w.SetJointTorques(kin_.GravityCompensation(X_, w.Params().gravity) + kp_.cwiseProduct(q0_ - q) -
                      kd_.cwiseProduct(v));
  }

 private:
  Kinematics kin_;
  Eigen::VectorXd q0_, kp_, kd_;
  LinkFrames X_;
};

class PartnerTest : public ::testing::Test {
 protected:
  PartnerTest()
      : model_(RobotModel::Load(kHumanoid)),
        palm_(model_.LinkIndex("l_palm")),
        center_(model_.LinkIndex("l_palm_center")) {}
  RobotModel model_;
  int palm_, center_;
};

struct PushResult {
  double force = 0.0;             // measured normal force, mean over the last second
  double spring = 0.0;            // the coupling force along the palm normal, same
  double jitter = 0.0;            // largest step-to-step change of the measured force, last second
  double point_off = 0.0;         // contact point from the palm centre, last step
  double normal_dot = 0.0;        // contact normal . palm normal, last step
  bool always_in_contact = true;  // over the last second
  double balance = 0.0;           // worst |m dv/dt - coupling - contact force| (N), every step
  double deflection = 0.0;        // how far the palm centre moved along its normal, last step
  std::vector<double> trace;      // sphere positions, for determinism
};

// the target `depth` inside the palm along its normal, the sphere starting just touching;
// 3 s at 500 Hz. follow_palm: the target is re-evaluated from the palm's frame each step
// (depth inside the palm as it is), else fixed in W (depth inside the palm as it was)
PushResult Push(const RobotModel& model, int palm, int center, double depth,
                bool follow_palm = true) {
  World world(model);
  const Eigen::VectorXd q0 = Ready(model);
  world.SetJointState(q0, Eigen::VectorXd::Zero(model.NumDofs()));
  Hold hold(model, q0);
  PartnerParams pp;
  const Eigen::Isometry3d X0 = world.Frames()[static_cast<size_t>(center)];
  const Eigen::Vector3d n0 = X0.linear().col(2);
  PartnerHand hand(world, X0.translation() + (pp.radius + 1e-4) * n0, pp);

  PushResult r;
  const int steps = 1500, last = 500;
  double prev = 0.0;
  for (int s = 0; s < steps; ++s) {
    const Eigen::Isometry3d X = world.Frames()[static_cast<size_t>(center)];
    const Eigen::Vector3d n = X.linear().col(2);
    hand.SetTarget(follow_palm ? Eigen::Vector3d(X.translation() + (pp.radius - depth) * n)
                               : Eigen::Vector3d(X0.translation() + (pp.radius - depth) * n0));
    const Eigen::Vector3d coupling = hand.CouplingForce(), v0 = hand.Velocity();
    const double spring = -coupling.dot(n);  // pushing into the palm
    hold.Apply(world);
    hand.ApplyCoupling();
    world.Step();
    const ContactReading c = MeasureContact(world, palm, hand);
    const Eigen::Vector3d p = hand.Position();
    // the sphere feels only the coupling and the palm: the impulses Bullet reports are the
    // ones that changed its momentum
    const Eigen::Vector3d dp = pp.mass * (hand.Velocity() - v0) / world.Params().dt;
    r.balance = std::max(r.balance, (dp - coupling - c.Force()).norm());
    r.trace.insert(r.trace.end(), {p.x(), p.y(), p.z()});
    EXPECT_TRUE(std::isfinite(c.normal_force) && p.allFinite());
    if (s >= steps - last) {
      r.force += c.normal_force / last;
      r.spring += spring / last;
      r.always_in_contact = r.always_in_contact && c.in_contact;
      r.jitter = std::max(r.jitter, std::abs(c.normal_force - prev));
      r.point_off = (c.point_W - X.translation()).norm();
      r.normal_dot = c.normal_W.dot(n);
      r.deflection = (X0.translation() - X.translation()).dot(n0);
    }
    prev = c.normal_force;
  }
  return r;
}

TEST_F(PartnerTest, SteadyPushGivesTheSpringForce) {
  const double k = PartnerParams{}.stiffness;
  for (double depth : {0.01, 0.03, 0.05}) {
    const PushResult r = Push(model_, palm_, center_, depth);
    std::printf(
        "depth %.0f cm: k*depth %.3f N, spring %.4f N, measured %.4f N (jitter %.1e N), "
        "point %.1f mm from the palm centre, normal . palm normal %.6f, momentum balance "
        "%.1e N, palm deflection %.2f mm\n",
        100 * depth, k * depth, r.spring, r.force, r.jitter, 1e3 * r.point_off, r.normal_dot,
        r.balance, 1e3 * r.deflection);
    EXPECT_TRUE(r.always_in_contact);
    EXPECT_NEAR(r.force, r.spring, 0.01 * r.spring);
    EXPECT_NEAR(r.force, k * depth, 0.03 * k * depth);
    EXPECT_LT(r.jitter, 0.05 * k * depth);
    EXPECT_LT(r.point_off, 0.01);
    EXPECT_GT(r.normal_dot, 0.999);
    EXPECT_LT(r.balance, 1e-8);  // N, against pushes of 2-10 N
  }
}

TEST_F(PartnerTest, PushAgainstATargetFixedInTheWorld) {
  // the palm, held by a finite joint PD, gives a little under the push: the spring force
  // drops by k times the palm's deflection, and the contact reads what the spring gives
  const double k = PartnerParams{}.stiffness;
  for (double depth : {0.01, 0.03, 0.05}) {
    const PushResult r = Push(model_, palm_, center_, depth, false);
    std::printf(
        "fixed target %.0f cm: k*depth %.3f N, spring %.4f N, measured %.4f N, palm deflection "
        "%.2f mm, k*(depth - deflection) %.4f N, momentum balance %.1e N\n",
        100 * depth, k * depth, r.spring, r.force, 1e3 * r.deflection, k * (depth - r.deflection),
        r.balance);
    EXPECT_TRUE(r.always_in_contact);
    EXPECT_NEAR(r.force, r.spring, 0.01 * r.spring);
    EXPECT_NEAR(r.force, k * (depth - r.deflection), 0.01 * k * depth);
    EXPECT_NEAR(r.force, k * depth, 0.05 * k * depth);
    EXPECT_LT(r.balance, 1e-8);  // N, against pushes of 2-10 N
  }
}

TEST_F(PartnerTest, NoContactReadsZero) {
  World world(model_);
  const Eigen::VectorXd q0 = Ready(model_);
  world.SetJointState(q0, Eigen::VectorXd::Zero(model_.NumDofs()));
  Hold hold(model_, q0);
  const Eigen::Isometry3d X = world.Frames()[static_cast<size_t>(center_)];
  const Eigen::Vector3d p = X.translation() + 0.09 * X.linear().col(2);  // 5 cm clear
  PartnerHand hand(world, p);
  for (int s = 0; s < 500; ++s) {
    hold.Apply(world);
    hand.ApplyCoupling();
    world.Step();
    const ContactReading c = MeasureContact(world, palm_, hand);
    ASSERT_FALSE(c.in_contact) << s;
    ASSERT_EQ(c.normal_force, 0.0);
    ASSERT_EQ(c.points, 0);
  }
  // no gravity on the hand: it stays exactly where it was put
  EXPECT_EQ((hand.Position() - p).norm(), 0.0);
  EXPECT_EQ(hand.Velocity().norm(), 0.0);
  // a teleport with a velocity: without a coupling force the sphere coasts straight on
  const Eigen::Vector3d p1 = p + Eigen::Vector3d(0, 0, 0.2), v1(0.1, 0, 0.05);
  hand.SetState(p1, v1);
  EXPECT_EQ(hand.Position(), p1);
  EXPECT_EQ(hand.Velocity(), v1);
  for (int s = 0; s < 100; ++s) {
    hold.Apply(world);
    world.Step();
  }
  EXPECT_THAT(hand.Position(), IsNear(p1 + world.Params().dt * 100 * v1, 1e-12));
  EXPECT_THAT(hand.Velocity(), IsNear(v1, 1e-15));
}

TEST_F(PartnerTest, ObliquePushSlidesOffAndContactEnds) {
  // the target 3 cm inside the palm and 20 cm across it (toward the fingers): the sideways
  // pull (about 40 N) is far outside the friction cone (1.0 x 6 N), the sphere slides off the
  // palm's edge and the contact ends; the momentum balance holds throughout
  World world(model_);
  const Eigen::VectorXd q0 = Ready(model_);
  world.SetJointState(q0, Eigen::VectorXd::Zero(model_.NumDofs()));
  Hold hold(model_, q0);
  PartnerParams pp;
  const double mu = pp.friction * 0.5;  // the palm's coefficient is 0.5
  const Eigen::Isometry3d X0 = world.Frames()[static_cast<size_t>(center_)];
  const Eigen::Vector3d n0 = X0.linear().col(2), fingers = -X0.linear().col(1);
  PartnerHand hand(world, X0.translation() + (pp.radius + 1e-4) * n0, pp);
  int first = -1, last = -1;
  double balance = 0.0, peak = 0.0, max_ratio = 0.0;
  for (int s = 0; s < 1500; ++s) {
    // in contact first, then pulled across from 0.2 s on
    const double across = s < 100 ? 0.0 : 0.2;
    hand.SetTarget(X0.translation() + (pp.radius - 0.03) * n0 + across * fingers);
    const Eigen::Vector3d coupling = hand.CouplingForce(), v0 = hand.Velocity();
    hold.Apply(world);
    hand.ApplyCoupling();
    world.Step();
    const ContactReading c = MeasureContact(world, palm_, hand);
    ASSERT_TRUE(std::isfinite(c.normal_force) && hand.Position().allFinite());
    if (c.in_contact) {
      if (first < 0) first = s;
      last = s;
      EXPECT_GT(c.normal_force, 0.0);
      EXPECT_NEAR(c.normal_W.norm(), 1.0, 1e-12);
      peak = std::max(peak, c.normal_force);
      const Eigen::Vector3d dp = pp.mass * (hand.Velocity() - v0) / world.Params().dt;
      balance = std::max(balance, (dp - coupling - c.Force()).norm());
      // friction: tangent, inside the cone of the coefficients' product, on its edge while
      // sliding
      EXPECT_LT(std::abs(c.friction_W.dot(c.normal_W)), 1e-9 * (1.0 + c.normal_force));
      const double ratio = c.friction_W.norm() / c.normal_force;
      EXPECT_LT(ratio, mu + 1e-9);
      if (s > 100) max_ratio = std::max(max_ratio, ratio);
    } else {
      EXPECT_EQ(c.normal_force, 0.0);
    }
  }
  std::printf(
      "oblique push: contact from step %d to %d, peak %.2f N, friction/normal up to %.4f, "
      "momentum balance %.1e N\n",
      first, last, peak, max_ratio, balance);
  EXPECT_GT(max_ratio, 0.96 * mu);
  EXPECT_GE(first, 0);
  EXPECT_GT(last, 100);   // held on while pulled across for a while
  EXPECT_LT(last, 1000);  // and then gone for good
  EXPECT_LT(balance, 1e-8);
  // off the palm it settles at the target (nothing else touches it)
  EXPECT_THAT(hand.Position(), IsNear(hand.Target(), 1e-3));
}

struct Tracking {
  double lag = 0.0;  // largest distance from the target after the first second
  std::vector<double> trace;
};

// a 10 cm radius circle at 0.1 Hz in a vertical plane 1 m in front of the robot, 12 s
Tracking Circle(const RobotModel& model, int palm, bool feed_velocity) {
  World world(model);
  const Eigen::Vector3d centre(0.18, 0.28, 1.0);
  const double radius = 0.1, w = 2 * M_PI * 0.1;
  PartnerHand hand(world, centre + Eigen::Vector3d(radius, 0, 0));
  Tracking t;
  for (int s = 0; s < 6000; ++s) {
    const double time = world.Time();
    const Eigen::Vector3d p =
        centre + radius * Eigen::Vector3d(std::cos(w * time), std::sin(w * time), 0);
    const Eigen::Vector3d v =
        radius * w * Eigen::Vector3d(-std::sin(w * time), std::cos(w * time), 0);
    hand.SetTarget(p, feed_velocity ? v : Eigen::Vector3d::Zero());
    hand.ApplyCoupling();
    world.Step();
    const Eigen::Vector3d x = hand.Position();
    EXPECT_TRUE(x.allFinite());
    EXPECT_FALSE(MeasureContact(world, palm, hand).in_contact);
    t.trace.insert(t.trace.end(), {x.x(), x.y(), x.z()});
    if (world.Time() > 1.0) {
      const double time1 = world.Time();
      const Eigen::Vector3d p1 =
          centre + radius * Eigen::Vector3d(std::cos(w * time1), std::sin(w * time1), 0);
      t.lag = std::max(t.lag, (x - p1).norm());
    }
  }
  return t;
}

TEST_F(PartnerTest, TracksAMovingTargetInFreeSpace) {
  // damper on the sphere's own velocity: the steady lag is about c w r / k = 3.1 mm
  const Tracking plain = Circle(model_, palm_, false);
  // damper on the velocity relative to the target's: only the inertia lags, m w^2 r / k
  const Tracking fed = Circle(model_, palm_, true);
  std::printf("circle lag: %.2f mm (target velocity fed: %.3f mm)\n", 1e3 * plain.lag,
              1e3 * fed.lag);
  EXPECT_LT(plain.lag, 0.004);
  EXPECT_GT(plain.lag, 0.002);
  EXPECT_LT(fed.lag, 2e-4);
}

TEST_F(PartnerTest, Deterministic) {
  EXPECT_EQ(Push(model_, palm_, center_, 0.03).trace, Push(model_, palm_, center_, 0.03).trace);
  EXPECT_EQ(Circle(model_, palm_, true).trace, Circle(model_, palm_, true).trace);
}

TEST_F(PartnerTest, StepTimingWithContact) {
  // 3 cm push, 2000 steps: the Bullet step with the contact, and the measurement
  World world(model_);
  const Eigen::VectorXd q0 = Ready(model_);
  world.SetJointState(q0, Eigen::VectorXd::Zero(model_.NumDofs()));
  Hold hold(model_, q0);
  PartnerParams pp;
  const Eigen::Isometry3d X0 = world.Frames()[static_cast<size_t>(center_)];
  const Eigen::Vector3d n0 = X0.linear().col(2);
  PartnerHand hand(world, X0.translation() + (pp.radius + 1e-4) * n0, pp);
  hand.SetTarget(X0.translation() + (pp.radius - 0.03) * n0);
  const int steps = 2000;
  double step = 0.0, measure = 0.0, force = 0.0;
  for (int s = 0; s < steps; ++s) {
    hold.Apply(world);
    hand.ApplyCoupling();
    const auto t0 = std::chrono::steady_clock::now();
    world.Step();
    const auto t1 = std::chrono::steady_clock::now();
    force = MeasureContact(world, palm_, hand).normal_force;
    const auto t2 = std::chrono::steady_clock::now();
    step += std::chrono::duration<double>(t1 - t0).count();
    measure += std::chrono::duration<double>(t2 - t1).count();
  }
  std::printf("one 500 Hz step with the contact: %.1f us, contact measurement %.2f us\n",
              1e6 * step / steps, 1e6 * measure / steps);
  EXPECT_GT(force, 5.0);
}

}  // namespace
}  // namespace sticky::sim
