// The controller's safety limits, its freeze and resume, losing the partner, and its
// parameters. The limits are tripped with synthetic states (the controller sees only joint
// angles, rates and frames); the freeze's hold and the lost partner run in the Bullet world.
#include "sticky/control/controller.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <Eigen/SVD>

#include "eigen_matchers.h"
#include "sticky/robot/ik.h"
#include "sticky/sim/world.h"
#include "test_support.h"

namespace sticky::control {
namespace {

using sticky::testing::IsNear;

const std::string kHumanoid = sticky::testing::HumanoidUrdf();
constexpr double kDt = 0.002;

class ControllerTest : public ::testing::Test {
 protected:
  ControllerTest() : model_(robot::RobotModel::Load(kHumanoid)), kin_(model_) {
    robot::IkParams ikp;
    ikp.restarts = 0;
    const robot::Ik ik(model_, ikp);
    robot::IkTarget target;
    target.link = model_.LinkIndex("l_palm_center");
    target.p_WT = Eigen::Vector3d(0.18, 0.28, 0.30);
    target.normal_weight = 0.3;
    target.n_WT = ControlParams{}.Forward();
    rest_ = ik.SolveComfortable(target, model_.MidRange(), 64).q;
  }
  // one cycle at the rest posture with joint rates qd
  const Eigen::VectorXd& At(Controller& c, double t, const Eigen::VectorXd& qd) {
    return c.Update(t, rest_, qd, kin_.Forward(rest_), face_);
  }
  Eigen::VectorXd Still() const { return Eigen::VectorXd::Zero(model_.NumDofs()); }

  robot::RobotModel model_;
  robot::Kinematics kin_;
  Eigen::VectorXd rest_;
  Eigen::Vector3d face_{0.05, 0.55, 0.80};
  learning::LearnerParams lp_;
};

TEST_F(ControllerTest, JointSpeedTripsAFreezeNamingTheJoint) {
  Controller c(model_, {}, lp_, rest_, kDt);
  Eigen::VectorXd qd = Still();
  qd(model_.DofIndex("l_elbow")) = 2.6;  // limit 2.5 rad/s
  At(c, 0.0, qd);
  const ControlStatus& s = c.Status();
  ASSERT_EQ(s.mode, Mode::kFrozen);
  EXPECT_EQ(s.freeze.limit, SafetyLimit::kJointSpeed);
  EXPECT_EQ(s.freeze.joint, "l_elbow");
  EXPECT_DOUBLE_EQ(s.freeze.value, 2.6);
  EXPECT_DOUBLE_EQ(s.freeze.threshold, 2.5);
  EXPECT_EQ(s.freezes, 1);
  EXPECT_EQ(s.freeze.Plain(),
            "The robot stopped: its left elbow turned too fast (2.6 rad/s; the limit is 2.5).");
  // just under the limit: no freeze (the hand's speed limit raised out of the way)
  ControlParams fast;
  fast.max_hand_speed = 10;
  Controller d(model_, fast, lp_, rest_, kDt);
  qd(model_.DofIndex("l_elbow")) = 2.49;
  At(d, 0.0, qd);
  EXPECT_EQ(d.Status().mode, Mode::kPlaying);
}

TEST_F(ControllerTest, HandSpeedTripsAFreeze) {
  ControlParams p;
  p.max_joint_speed = 50;  // leave the hand's speed to trip
  Controller c(model_, p, lp_, rest_, kDt);
  Eigen::VectorXd qd = Still();
  qd(model_.DofIndex("l_shoulder_flex")) = 2.0;
  At(c, 0.0, qd);
  ASSERT_EQ(c.Status().mode, Mode::kFrozen);
  EXPECT_EQ(c.Status().freeze.limit, SafetyLimit::kHandSpeed);
  EXPECT_GT(c.Status().freeze.value, 0.6);
  EXPECT_TRUE(c.Status().freeze.joint.empty());
}

// the offset grows in over offset_ramp with the hand held still: the target pulls away from
// it, the hand error and the joint error grow until the one set low trips
TEST_F(ControllerTest, HandErrorAndJointErrorTripAFreeze) {
  for (SafetyLimit which : {SafetyLimit::kHandError, SafetyLimit::kJointError}) {
    ControlParams p;
    p.lost_detection = false;
    if (which == SafetyLimit::kHandError) p.max_hand_error = 0.02;
    if (which == SafetyLimit::kJointError) p.max_joint_error = 0.03;
    Controller c(model_, p, lp_, rest_, kDt);
    double tripped = -1;
    for (int i = 0; i < 500 && tripped < 0; ++i) {
      At(c, i * kDt, Still());
      if (c.Status().mode == Mode::kFrozen) tripped = i * kDt;
    }
    ASSERT_GT(tripped, 0.0) << LimitName(which);
    EXPECT_EQ(c.Status().freeze.limit, which);
    EXPECT_GT(c.Status().freeze.value, c.Status().freeze.threshold);
    EXPECT_LT(c.Status().freeze.value, 1.2 * c.Status().freeze.threshold);  // the first cycle over
    if (which == SafetyLimit::kHandError) {
      // 2 cm of the 5 cm offset: smoothstep(t / 0.5) = 0.4 at t = 0.22 s
      EXPECT_NEAR(tripped, 0.22, 0.01);
    }
  }
}

TEST_F(ControllerTest, AFreezeHoldsUntilResumed) {
  Controller c(model_, {}, lp_, rest_, kDt);
  Eigen::VectorXd qd = Still();
  qd(model_.DofIndex("l_wrist_flex")) = 3.0;
  At(c, 0.0, qd);
  ASSERT_EQ(c.Status().mode, Mode::kFrozen);
  // frozen: no new freeze, no learning, the knots cleared to one, held
  for (int i = 1; i < 200; ++i) At(c, i * kDt, qd);
  EXPECT_EQ(c.Status().mode, Mode::kFrozen);
  EXPECT_EQ(c.Status().freezes, 1);
  EXPECT_EQ(c.Status().learner_steps, 0);
  EXPECT_EQ(c.Knots().Knots().size(), 1u);
  c.Resume();
  At(c, 200 * kDt, Still());
  EXPECT_EQ(c.Status().mode, Mode::kPlaying);
}

// a freeze by hand holds the posture it comes in, like a safety freeze: away from the rest
// posture, both give the same torques (no null-space pull back to the rest posture)
TEST_F(ControllerTest, AFreezeByHandHoldsThePostureItCameIn) {
  Eigen::VectorXd q1 = rest_;
  q1(model_.DofIndex("l_humeral_rot")) += 0.2;
  q1(model_.DofIndex("l_wrist_rot")) -= 0.2;
  const robot::LinkFrames X1 = kin_.Forward(q1);
  Controller by_hand(model_, {}, lp_, rest_, kDt), tripped(model_, {}, lp_, rest_, kDt);
  by_hand.Update(0.0, q1, Still(), X1, face_);
  by_hand.Freeze(0.0);
  Eigen::VectorXd fast = Still();
  fast(model_.DofIndex("l_elbow")) = 3.0;
  tripped.Update(0.0, q1, fast, X1, face_);
  ASSERT_EQ(by_hand.Status().mode, Mode::kFrozen);
  ASSERT_EQ(tripped.Status().mode, Mode::kFrozen);
  // the arm's torques (the gaze holds whatever it last aimed at, which differs here)
  auto arm = [&](const Eigen::VectorXd& tau) {
    Eigen::VectorXd out(static_cast<Eigen::Index>(by_hand.ArmDofs().size()));
    for (size_t i = 0; i < by_hand.ArmDofs().size(); ++i)
      out(static_cast<Eigen::Index>(i)) = tau(by_hand.ArmDofs()[i]);
    return out;
  };
  const Eigen::VectorXd a = arm(by_hand.Update(kDt, q1, Still(), X1, face_));
  const Eigen::VectorXd b = arm(tripped.Update(kDt, q1, Still(), X1, face_));
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 1e-12) << a.transpose() << "\n" << b.transpose();
  // and not what pulls toward the rest posture
  ControlParams p;
  p.offset = 0;
  Controller still(model_, p, lp_, rest_, kDt);
  still.Update(0.0, q1, Still(), X1, face_);
  const Eigen::VectorXd c = arm(still.Update(kDt, q1, Still(), X1, face_));
  EXPECT_GT((a - c).cwiseAbs().maxCoeff(), 1e-3);
}

TEST_F(ControllerTest, ANaNStateFreezesAndTheTorquesStayFinite) {
  Controller c(model_, {}, lp_, rest_, kDt);
  Eigen::VectorXd qd = Still();
  qd(model_.DofIndex("l_humeral_rot")) = std::numeric_limits<double>::quiet_NaN();
  const Eigen::VectorXd& tau = At(c, 0.0, qd);
  EXPECT_EQ(c.Status().mode, Mode::kFrozen);
  EXPECT_TRUE(tau.allFinite());
}

// the freeze's hold in the world: gravity compensated, the posture kept (no offset and no
// partner here, so that the hand is still when it freezes); without the torques it falls
TEST_F(ControllerTest, FrozenArmHoldsItsPostureInTheWorld) {
  for (bool hold : {true, false}) {
    sim::World world(model_);
    world.SetJointState(rest_, Still());
    ControlParams p;
    p.offset = 0;
    p.lost_detection = false;
    Controller c(model_, p, lp_, rest_, kDt);
    robot::LinkFrames X;
    Eigen::Vector3d at_freeze = Eigen::Vector3d::Zero();
    double drift = 0;
    const int at = 100;
    for (int i = 0; i < at + 1500; ++i) {
      const double t = world.Time();
      if (i == at) c.Freeze(t);
      world.Frames(&X);
      const Eigen::VectorXd& tau =
          c.Update(t, world.JointPositions(), world.JointVelocities(), X, face_);
      world.SetJointTorques(hold || i < at ? tau : Eigen::VectorXd(Still()));
      world.Step();
      if (i == at) at_freeze = c.Status().hand;
      if (i > at) drift = std::max(drift, (c.Status().hand - at_freeze).norm());
    }
    if (hold) {
      EXPECT_EQ(c.Status().mode, Mode::kFrozen);
      EXPECT_EQ(c.Status().freeze.limit, SafetyLimit::kNone);  // by hand
      EXPECT_LT(drift, 1e-3);
    } else {
      EXPECT_GT(drift, 0.05);  // what the freeze's torques hold up
    }
  }
}

// nobody pushes the hand back: it moves out, the controller notices and brings the hand back
// to hold where the game was; the paper's scheme (its learner sees the hand move out and
// carries the suggestion along) chases the hand out toward the arm's limits
TEST_F(ControllerTest, AHandNobodyPushesIsNotChased) {
  double farthest_detected = 0, farthest_paper = 0;
  for (bool detect : {true, false}) {
    sim::World world(model_);
    world.SetJointState(rest_, Still());
    ControlParams p;
    p.lost_detection = detect;
    p.chase_outward = !detect;     // the paper's scheme, without detection
    if (!detect) p.press_tau = 0;  // nor the press estimate: its learner sees the hand
    p.safety = false;              // see where the paper's scheme goes
    Controller c(model_, p, lp_, rest_, kDt);
    robot::LinkFrames X;
    world.Frames(&X);
    const Eigen::Vector3d start =
        X[static_cast<size_t>(model_.LinkIndex("l_palm_center"))].translation();
    double farthest = 0, lost_at = -1;
    for (int i = 0; i < 5000; ++i) {
      const double t = world.Time();
      world.Frames(&X);
      world.SetJointTorques(c.Update(t, world.JointPositions(), world.JointVelocities(), X, face_));
      world.Step();
      farthest = std::max(farthest, (c.Status().hand - start).dot(p.Forward()));
      if (lost_at < 0 && c.Status().mode == Mode::kLost) lost_at = t;
    }
    const double out = (c.Status().hand - start).dot(p.Forward());
    std::printf("%s: lost at %.2f s, out %.3f m at most, %.3f m at the end\n",
                detect ? "detected" : "paper", lost_at, farthest, out);
    if (detect) {
      farthest_detected = farthest;
      EXPECT_GT(lost_at, 0.0);
      EXPECT_LT(lost_at, 1.5);
      EXPECT_EQ(c.Status().mode, Mode::kLost);
      EXPECT_EQ(c.Status().losses, 1);
      // back where the game was, the offset out, still
      EXPECT_THAT(c.Status().hand, IsNear(start, p.offset + 0.03));
      EXPECT_LT(c.Status().hand_v.norm(), 1e-3);
      EXPECT_EQ(c.Status().gaze, GazeTarget::kFace);  // looking for the partner
    } else {
      farthest_paper = farthest;
      EXPECT_LT(lost_at, 0.0);
      // chased out toward the arm's reach
      EXPECT_GT(farthest, p.offset + 0.10);
    }
  }
  EXPECT_LT(farthest_detected, farthest_paper);
}

TEST(ControlParams, EveryParameterRoundTripsByName) {
  ControlParams p;
  for (const auto& info : ControlParamTable()) {
    const std::string v = p.Get(info.name);
    ControlParams q;
    q.Set(info.name, v);
    EXPECT_EQ(q.Get(info.name), v) << info.name;
    EXPECT_TRUE(IsControlParam(info.name));
  }
  EXPECT_GE(ControlParamTable().size(), 30u);
  p.Set("offset", "0.04");
  EXPECT_EQ(p.offset, 0.04);
  EXPECT_FALSE(IsControlParam("gp"));
}

TEST(ControlParams, BadValuesAreRefusedByName) {
  ControlParams p;
  EXPECT_THROW(p.Set("no_such", "1"), ParamError);
  EXPECT_THROW(p.Set("offset", "5"), ParamError);
  EXPECT_THROW(p.Set("offset", "nan"), ParamError);
  EXPECT_THROW(p.Set("offset", "1cm"), ParamError);
  EXPECT_THROW(p.Set("horizon", "2.5"), ParamError);
  EXPECT_THROW(p.Set("safety", "maybe"), ParamError);
  try {
    p.Set("stiffness", "-1");
    FAIL();
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("stiffness"), std::string::npos);
  }
  p.resume_push = 0.5;  // below lost_push
  EXPECT_THROW(p.Validate(), ParamError);
}

}  // namespace
}  // namespace sticky::control

namespace sticky::control {
namespace {

// The posture pull and the palm's orientation servo act in the hand's null space. Started
// away from its rest posture (the elbow swung out, the palm where it is), nobody
// touching it and no offset, the arm swings back toward the rest posture around a hand that
// should stay where it is: decoupled through the mass matrix it stays within millimetres;
// projected only kinematically the same torques push the hand off by centimetres.
TEST_F(ControllerTest, TheNullSpaceTorquesLeaveTheHandWhereItIs) {
  double moved[2] = {0, 0}, pushed[2] = {0, 0}, turned[2] = {0, 0};
  for (const bool decouple : {true, false}) {
    ControlParams p;
    p.decouple = decouple;
    p.offset = 0.0;
    p.lost_detection = false;
    p.integral_gain = 0.0;  // only the impedance holds the hand
    // the elbow swung out about the shoulder-wrist line (the arm's self-motion): the palm's
    // place and orientation as at rest, the joints 0.3 rad away
    const int palm = model_.LinkIndex("l_palm_center");
    const std::vector<int> arm = model_.ChainDofs(palm);
    Eigen::VectorXd q0 = rest_;
    Eigen::VectorXd swing = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(arm.size()));
    for (int step = 0; step < 60; ++step) {
      robot::Jacobian J;
      kin_.PointJacobian(kin_.Forward(q0), palm, Eigen::Vector3d::Zero(), &J);
      Eigen::MatrixXd Ja(6, static_cast<Eigen::Index>(arm.size()));
      for (size_t i = 0; i < arm.size(); ++i) Ja.col(static_cast<Eigen::Index>(i)) = J.col(arm[i]);
      Eigen::VectorXd n =
          Eigen::JacobiSVD<Eigen::MatrixXd>(Ja, Eigen::ComputeFullV).matrixV().col(6);
      if (step > 0 && n.dot(swing) < 0) n = -n;
      swing = n;
      for (size_t i = 0; i < arm.size(); ++i) q0(arm[i]) += 0.005 * n(static_cast<Eigen::Index>(i));
    }
    sim::World world(model_);
    world.SetJointState(q0, Still());
    Controller c(model_, p, lp_, rest_, kDt);
    robot::LinkFrames X;
    world.Frames(&X);
    const Eigen::Vector3d start =
        X[static_cast<size_t>(model_.LinkIndex("l_palm_center"))].translation();
    double far = 0, early = 0;
    for (int i = 0; i < 1500; ++i) {  // 3 s
      world.Frames(&X);
      world.SetJointTorques(
          c.Update(world.Time(), world.JointPositions(), world.JointVelocities(), X, face_));
      world.Step();
      far = std::max(far, (c.Status().hand - start).norm());
      // the first half second, while the posture pull is strongest and before the learner
      // has moved the suggestion after the hand
      if (i < 250) early = far;
    }
    const Eigen::VectorXd q = world.JointPositions();
    double back = 0;  // how far the arm has turned back toward the rest posture
    for (const int k : arm) back += std::abs(q0(k) - rest_(k)) - std::abs(q(k) - rest_(k));
    moved[decouple ? 0 : 1] = far;
    pushed[decouple ? 0 : 1] = early;
    turned[decouple ? 0 : 1] = back;
    EXPECT_EQ(c.Status().mode, Mode::kPlaying) << c.Status().freeze.Describe();
  }
  std::printf(
      "null-space torques: the hand moved %.2f mm decoupled, %.2f mm kinematic (%.2f and %.2f "
      "in the first 0.5 s); the arm turned back %.3f and %.3f rad\n",
      1e3 * moved[0], 1e3 * moved[1], 1e3 * pushed[0], 1e3 * pushed[1], turned[0], turned[1]);
  EXPECT_LT(moved[0], 0.01);  // the arm's velocity terms are not compensated
  EXPECT_GT(pushed[1], 5 * pushed[0]);
  EXPECT_GT(turned[0], 0.2);  // the null space does its job: the posture comes back
}

}  // namespace
// the window's banner and the tour say a freeze in plain words (issue 13: the banner read
// "joint_speed 8.50148 > 2.5")
TEST(FreezeWords, EachLimitInPlainWordsWithItsNumbers) {
  FreezeEvent e;
  EXPECT_EQ(e.Plain(), "The robot was stopped by hand.");
  e.limit = SafetyLimit::kJointSpeed;
  e.value = 8.50148;
  e.threshold = 2.5;
  e.joint = "l_wrist_dev";
  EXPECT_EQ(e.Plain(),
            "The robot stopped: its left wrist turned too fast (8.5 rad/s; the limit is 2.5).");
  e.joint = "l_humeral_rot";
  EXPECT_NE(e.Plain().find("its left upper arm"), std::string::npos) << e.Plain();
  e = {};
  e.limit = SafetyLimit::kHandSpeed;
  e.value = 0.604;
  e.threshold = 0.6;
  EXPECT_EQ(e.Plain(), "The robot stopped: its hand moved too fast (0.604 m/s; the limit is 0.6).");
  e.limit = SafetyLimit::kHandError;
  e.value = 0.1234;
  e.threshold = 0.1;
  EXPECT_EQ(e.Plain(),
            "The robot stopped: its hand was pushed too far from where it aimed (12.3 cm; the "
            "limit is 10).");
  e.limit = SafetyLimit::kJointError;
  e.joint = "neck_pan";
  e.value = 0.5;
  e.threshold = 0.4;
  EXPECT_EQ(e.Plain(),
            "The robot stopped: its neck was held too far from where it aimed (0.5 rad; the "
            "limit is 0.4).");
}

}  // namespace sticky::control
