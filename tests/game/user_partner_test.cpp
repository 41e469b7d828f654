// The partner's hand taken over by a user (the window's mouse), in the Bullet world: a user
// who leads moves the robot's hand through the same physical contact as a script; letting go
// leaves a partner that follows and keeps the contact; the scenario takes the hand back where
// its script has got to; the scenario's clock and the push can be changed; and none of it
// changes a run that does not use it, to the byte.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eigen_matchers.h"
#include "humanoid.h"
#include "sticky/core/error.h"
#include "sticky/game/session.h"
#include "test_support.h"

namespace sticky::game {
namespace {

using sticky::testing::IsNear;

const std::string kAssets = std::string(STICKY_SOURCE_DIR) + "/assets";

class UserPartnerTest : public ::testing::Test {
 protected:
  UserPartnerTest() : model_(sticky::testing::Humanoid()) {}
  SessionConfig Config(const std::string& scenario) const {
    SessionConfig c;
    c.scenario = scenarios::LoadScenario(kAssets + "/scenarios/" + scenario + ".toml");
    return c;
  }
  // steps until time t; counts the steps in contact and whether the robot froze
  struct Run {
    int steps = 0, contact = 0;
    double force = 0;
    bool frozen = false;
    double Contact() const { return steps > 0 ? static_cast<double>(contact) / steps : 0; }
    double Force() const { return contact > 0 ? force / contact : 0; }
  };
  // one step, counted into *r
  static void StepCounted(Session& s, Run* r) {
    s.Step();
    ++r->steps;
    if (s.Contact().in_contact) {
      ++r->contact;
      r->force += s.Contact().normal_force;
    }
    r->frozen = r->frozen || s.Controller().Status().mode == control::Mode::kFrozen;
  }
  static Run RunUntil(Session& s, double t) {
    Run r;
    while (s.Time() < t - 1e-9) StepCounted(s, &r);
    return r;
  }
  robot::RobotModel model_;
};

TEST_F(UserPartnerTest, NotUsingItChangesNothing) {
  const SessionConfig cfg = Config("circle");
  Session a(model_, cfg), b(model_, cfg);
  // the defaults set again: speed 1, the scenario's push
  b.SetScenarioSpeed(1.0);
  b.SetPartnerPush(-1.0);
  std::string la, lb;
  while (a.Time() < 8.0 - 1e-9) {
    if (a.Step()) la += Session::CsvRow(a.LastRow());
    if (b.Step()) lb += Session::CsvRow(b.LastRow());
  }
  EXPECT_EQ(la, lb);
  EXPECT_EQ(b.Driver(), PartnerDriver::kScript);
  EXPECT_DOUBLE_EQ(b.ScenarioTime(), b.Time());
}

TEST_F(UserPartnerTest, AUserWhoLeadsMovesTheRobotsHandThroughTheContact) {
  Session s(model_, Config("circle"));
  RunUntil(s, 3.0);
  const Eigen::Vector3d palm0 = s.Controller().Status().hand;
  const Eigen::Vector3d centre0 = s.Hand().Position();
  // the user drags the hand 8 cm to the robot's right (-x) and 5 cm down over 3 s, then
  // holds it there; the plane is the one through the hand, facing the robot
  const Eigen::Vector3d move(-0.08, -0.05, 0.0);
  Run r;
  const double t0 = s.Time();
  while (s.Time() < t0 + 5.0 - 1e-9) {
    const double x = std::min((s.Time() - t0) / 3.0, 1.0);
    s.UserLead(centre0 + x * move);
    StepCounted(s, &r);
  }
  EXPECT_TRUE(s.UserLeading());
  EXPECT_EQ(s.Partner().mode, scenarios::PartnerMode::kLead);
  const Eigen::Vector3d palm1 = s.Controller().Status().hand;
  const Eigen::Vector3d moved = palm1 - palm0;
  std::printf("the user's drag of %.0f cm: the palm moved (%.1f, %.1f, %.1f) cm, contact %.3f\n",
              100 * move.norm(), 100 * moved.x(), 100 * moved.y(), 100 * moved.z(), r.Contact());
  // the palm went with the hand, in the frontal plane, most of the way
  EXPECT_THAT(palm1.head<2>(), IsNear((palm0 + move).head<2>(), 0.03));
  EXPECT_GE(r.Contact(), 0.95);
  EXPECT_FALSE(r.frozen);
  // the hand's target is the low-passed point, pressing along the palm normal
  EXPECT_THAT(s.UserFiltered(), IsNear(centre0 + move, 1e-3));
}

// a jerk of the mouse is a fast lead, not a teleport: the point the hand's target follows goes
// no faster than kUserMaxSpeed, changes its velocity by kUserMaxAccel at most, and stops where
// the pointer is without overshooting it; the robot goes along without freezing
TEST_F(UserPartnerTest, AYankOfTheMouseIsAFastLeadNotATeleport) {
  Session s(model_, Config("circle"));
  RunUntil(s, 3.0);
  const Eigen::Vector3d centre0 = s.Hand().Position();
  // 12 cm in one frame, held there
  const Eigen::Vector3d goal = centre0 + Eigen::Vector3d(-0.10, -0.06, 0.02);
  constexpr double kDt = 0.002;
  Eigen::Vector3d last = centre0, last_v = Eigen::Vector3d::Zero();
  double vmax = 0, amax = 0, beyond = 0;
  int steps = 0;
  bool frozen = false;
  const double t0 = s.Time();
  while (s.Time() < t0 + 2.0 - 1e-9) {
    s.UserLead(goal);
    s.Step();
    const Eigen::Vector3d p = s.UserFiltered();
    // the first step starts at the centre the script's command held, at rest
    if (++steps == 1) {
      EXPECT_THAT(p, IsNear(centre0, 0.01));
    }
    if (steps >= 2) {
      const Eigen::Vector3d v = (p - last) / kDt;
      vmax = std::max(vmax, v.norm());
      if (steps >= 3) amax = std::max(amax, (v - last_v).norm() / kDt);
      last_v = v;
    }
    last = p;
    beyond = std::max(beyond,
                      (p - centre0).dot((goal - centre0).normalized()) - (goal - centre0).norm());
    frozen = frozen || s.Controller().Status().mode == control::Mode::kFrozen;
  }
  std::printf("a 12 cm yank: the hand's point at most %.2f m/s, %.2f m/s^2, %.1f mm beyond\n", vmax,
              amax, 1e3 * beyond);
  EXPECT_LE(vmax, Session::kUserMaxSpeed + 1e-6);
  EXPECT_GE(vmax, 0.9 * Session::kUserMaxSpeed);  // it does lead fast
  EXPECT_LE(amax, Session::kUserMaxAccel + 1e-3);
  EXPECT_LT(beyond, 0.001);
  EXPECT_THAT(s.UserFiltered(), IsNear(goal, 1e-3));
  EXPECT_FALSE(frozen);
}

// a user who draws the hand back off the palm (a drag on the screen's plane in the side view
// runs along the normal) eases off to half the push but keeps the contact; the robot comes
// along without losing or freezing
TEST_F(UserPartnerTest, AUserWhoDrawsBackEasesOffButKeepsTheContact) {
  Session s(model_, Config("circle"));
  RunUntil(s, 3.0);
  const Eigen::Vector3d centre0 = s.Hand().Position();
  const Eigen::Vector3d n = s.Controller().Forward();
  const double push = s.PartnerPush();
  Run r;
  double least = 1e9;
  const double t0 = s.Time();
  // 10 cm away from the robot over 1 s, held 2 s
  while (s.Time() < t0 + 3.0 - 1e-9) {
    const double x = std::min((s.Time() - t0) / 1.0, 1.0);
    s.UserLead(centre0 + 0.10 * x * n);
    StepCounted(s, &r);
    if (s.Time() > t0 + 0.5) least = std::min(least, s.Contact().normal_force);
  }
  std::printf("drawn back 10 cm: contact %.3f, force at least %.2f N (push %.1f N), losses %d\n",
              r.Contact(), least, push, s.Controller().Status().losses);
  EXPECT_GE(r.Contact(), 0.98);
  EXPECT_GT(least, 0.2 * push);
  EXPECT_EQ(s.Controller().Status().losses, 0);
  EXPECT_FALSE(r.frozen);
  // the point stopped where the push eased by half, not 10 cm out
  const double off =
      n.dot(s.UserFiltered() - s.Controller().Status().hand) - s.Hand().Params().radius;
  EXPECT_LT(off, Session::kUserEase * push / s.Config().partner.stiffness + 0.005);
}

// drawn out toward the partner (a circle on the side view's screen plane), the robot's palm
// comes along as far as its arm reaches, less the offset and a margin, and no farther: a
// palm led beyond its reach is lost, not led
TEST_F(UserPartnerTest, AUserCannotDrawThePalmBeyondTheArmsReach) {
  Session s(model_, Config("circle"));
  RunUntil(s, 3.0);
  const Eigen::Vector3d centre0 = s.Hand().Position();
  const Eigen::Vector3d n = s.Controller().Forward();
  const control::ControlParams& cp = s.Config().control;
  double farthest = 0;
  Run r;
  const double t0 = s.Time();
  // 30 cm out, then held: the robot follows a palm drawn back as far as it can
  while (s.Time() < t0 + 4.0 - 1e-9) {
    const double x = std::min((s.Time() - t0) / 1.5, 1.0);
    // the user draws back while keeping the contact: the point moves with the palm
    s.UserLead(centre0 + 0.30 * x * n);
    StepCounted(s, &r);
    farthest =
        std::max(farthest, (s.Controller().Status().hand - s.Controller().Shoulder()).norm());
  }
  std::printf(
      "drawn 30 cm out: the palm at most %.3f m from the shoulder (reach %.2f), "
      "contact %.3f, losses %d\n",
      farthest, cp.max_reach, r.Contact(), s.Controller().Status().losses);
  EXPECT_LT(farthest, cp.max_reach - cp.offset);
  EXPECT_EQ(s.Controller().Status().losses, 0);
  EXPECT_FALSE(r.frozen);
  EXPECT_GE(r.Contact(), 0.98);
}

// the angle the palm has gone round a centre (laps, unwrapped) until t_end
double LapsUntil(Session& s, double t_end, const Eigen::Vector3d& centre) {
  double laps = 0, last = std::nan("");
  while (s.Time() < t_end - 1e-9) {
    s.Step();
    const Eigen::Vector3d d = s.Controller().Status().hand - centre;
    const double a = std::atan2(d.y(), d.x());
    if (!std::isnan(last)) laps += std::remainder(a - last, 2 * M_PI) / (2 * M_PI);
    last = a;
  }
  return laps;
}

// The user leads the lead-then-follow scenario's torsion loop (the pointer's plane moved in
// and out along it, as Ctrl + wheel does) from 3 s to 60 s, then lets go: the partner follows and
// the robot carries the loop on, as it does when the script itself turns to following.
// the user drags the hand round a scenario's first loop until switch_at, then lets go: the
// robot carries the loop on, at its speed and near where it was taught
void ExpectTheUserTaughtLoopCarriedOn(const robot::RobotModel& model, const std::string& scenario,
                                      double switch_at, double period) {
  SessionConfig cfg;
  cfg.scenario = scenarios::LoadScenario(kAssets + "/scenarios/" + scenario + ".toml");
  const scenarios::PartnerScript path(cfg.scenario, cfg.partner.radius, cfg.partner.stiffness);
  Session s(model, cfg);
  // the script brings the hand onto the loop (it starts at the loop's centre), then the user
  // takes it there
  while (s.Time() < 3.0 - 1e-9) s.Step();
  int steps = 0, contact = 0;
  bool frozen = false;
  std::vector<Eigen::Vector3d> taught, followed;
  while (s.Time() < switch_at - 1e-9) {
    // the sphere's centre on the loop: the contact point a radius out along the robot's forward
    s.UserLead(path.PathPoint(0, s.Time()) + cfg.partner.radius * cfg.control.Forward());
    s.Step();
    ++steps;
    contact += s.Contact().in_contact ? 1 : 0;
    frozen = frozen || s.Controller().Status().mode == control::Mode::kFrozen;
    if (s.Controller().Status().learned && s.Time() >= switch_at - 2 * period)
      taught.push_back(s.Controller().Status().hand);
  }
  EXPECT_GE(static_cast<double>(contact) / steps, 0.98);
  EXPECT_FALSE(frozen);
  s.UserFollow();
  EXPECT_EQ(s.Driver(), PartnerDriver::kUser);
  EXPECT_FALSE(s.UserLeading());
  const int losses0 = s.Summarize().losses;
  const Eigen::Vector3d centre = cfg.scenario.segments[0].path.center;
  steps = contact = 0;
  double force = 0, laps = 0, last = std::nan("");
  while (s.Time() < switch_at + 3.0 + 2 * period - 1e-9) {
    s.Step();
    ++steps;
    if (s.Contact().in_contact) {
      ++contact;
      force += s.Contact().normal_force;
    }
    frozen = frozen || s.Controller().Status().mode == control::Mode::kFrozen;
    const Eigen::Vector3d d = s.Controller().Status().hand - centre;
    const double a = std::atan2(d.y(), d.x());
    if (!std::isnan(last)) laps += std::remainder(a - last, 2 * M_PI) / (2 * M_PI);
    last = a;
    if (s.Controller().Status().learned && s.Time() >= switch_at + 3.0)
      followed.push_back(s.Controller().Status().hand);
  }
  const double median = testing::Quantile(testing::SortedDistances(followed, taught), 0.5);
  const double seconds = 3.0 + 2 * period;
  std::printf(
      "%s, %.0f s after the user let go: %.2f laps led by the robot (%.2f expected), "
      "%.2f cm from the taught loop, contact %.3f, %.2f N\n",
      scenario.c_str(), seconds, laps, seconds / period, 100 * median,
      static_cast<double>(contact) / steps, contact > 0 ? force / contact : 0.0);
  EXPECT_EQ(s.Partner().mode, scenarios::PartnerMode::kFollow);
  EXPECT_GE(static_cast<double>(contact) / steps, 0.98);
  EXPECT_FALSE(frozen) << s.Controller().Status().freeze.Describe();
  EXPECT_EQ(s.Summarize().losses, losses0);
  // the loop goes on at its speed, led by the robot, near where the user taught it
  EXPECT_GT(std::abs(laps), 0.85 * seconds / period);
  EXPECT_LT(std::abs(laps), 1.15 * seconds / period);
  EXPECT_LT(median, 0.02);
}

TEST_F(UserPartnerTest, ALoopTheUserTaughtIsCarriedOnWhenTheUserLetsGo) {
  // the torsion loop (in and out along the normal) and the flat circle of a plane the
  // pointer never moved
  ExpectTheUserTaughtLoopCarriedOn(model_, "lead-then-follow", 60.0, 6.0);
  ExpectTheUserTaughtLoopCarriedOn(model_, "circle", 40.0, 6.0);
}

TEST_F(UserPartnerTest, TheScenarioTakesTheHandBackWhereItsScriptHasGot) {
  const SessionConfig cfg = Config("circle");
  Session s(model_, cfg);
  RunUntil(s, 3.0);
  const Eigen::Vector3d centre0 = s.Hand().Position();
  const double t0 = s.Time();
  // the user holds the hand still for 3 s: the script's circle goes on meanwhile
  while (s.Time() < t0 + 3.0 - 1e-9) {
    s.UserLead(centre0);
    s.Step();
  }
  s.ReturnToScript();
  EXPECT_EQ(s.Driver(), PartnerDriver::kScript);
  const Run r = RunUntil(s, s.Time() + 6.0);
  // the hand is back on the script's circle, at the script's phase: its target is the
  // script's own command (the handover over), near the path point of the running segment
  scenarios::PartnerScript ref(cfg.scenario, cfg.partner.radius, cfg.partner.stiffness);
  const Eigen::Vector3d path = ref.PathPoint(0, s.Time() - s.World().Params().dt);
  const double off = (s.Partner().path_point - path).norm();
  std::printf("back to the script: %.2f mm from its path point, contact %.3f\n", 1000 * off,
              r.Contact());
  EXPECT_LT(off, 1e-6);
  EXPECT_THAT(s.Controller().Status().hand, IsNear(path, 0.03));
  EXPECT_GE(r.Contact(), 0.98);
  EXPECT_FALSE(r.frozen);
}

TEST_F(UserPartnerTest, TheScenariosClockCanRunFasterOrSlower) {
  const SessionConfig cfg = Config("circle");
  const Eigen::Vector3d centre = cfg.scenario.segments[0].path.center;
  // the circle's period is 6 s: 12 s go round twice at speed 1, three times at 1.5
  Session normal(model_, cfg), quick(model_, cfg);
  RunUntil(normal, 2.0);
  RunUntil(quick, 2.0);
  quick.SetScenarioSpeed(1.5);
  const double laps1 = std::abs(LapsUntil(normal, 14.0, centre));
  const double laps15 = std::abs(LapsUntil(quick, 14.0, centre));
  std::printf("12 s: %.2f laps at speed 1, %.2f at 1.5\n", laps1, laps15);
  EXPECT_NEAR(laps1, 2.0, 0.2);
  EXPECT_NEAR(laps15, 3.0, 0.3);
  EXPECT_NEAR(quick.ScenarioTime(), 2.0 + 1.5 * 12.0, 1e-6);
  EXPECT_THROW(quick.SetScenarioSpeed(0.0), sticky::core::ArgumentError);
  EXPECT_THROW(quick.SetScenarioSpeed(std::nan("")), sticky::core::ArgumentError);
  EXPECT_THROW(quick.SetScenarioSpeed(Session::kMaxScenarioSpeed * 2), sticky::core::ArgumentError);
}

// a leading partner's spring pulls toward a path fixed in depth, so the robot's yielding takes
// up part of a harder push; a follower's target moves with the palm: it presses with its push
TEST_F(UserPartnerTest, AFollowerPressesWithThePushItIsGiven) {
  const SessionConfig cfg = Config("circle");
  Session light(model_, cfg), firm(model_, cfg);
  RunUntil(light, 30.0);
  RunUntil(firm, 30.0);
  light.UserFollow();
  firm.UserFollow();
  firm.SetPartnerPush(6.0);
  EXPECT_DOUBLE_EQ(firm.PartnerPush(), 6.0);
  EXPECT_DOUBLE_EQ(light.PartnerPush(), cfg.scenario.push);
  RunUntil(light, 32.0);
  RunUntil(firm, 32.0);
  const Run a = RunUntil(light, 40.0), b = RunUntil(firm, 40.0);
  std::printf("a follower's mean contact force: %.2f N at the scenario's %.1f N, %.2f N at 6 N\n",
              a.Force(), cfg.scenario.push, b.Force());
  EXPECT_NEAR(a.Force(), cfg.scenario.push, 1.0);
  EXPECT_NEAR(b.Force(), 6.0, 1.0);
  EXPECT_GE(b.Contact(), 0.98);
  EXPECT_FALSE(b.frozen) << firm.Controller().Status().freeze.Describe();
  EXPECT_THROW(firm.SetPartnerPush(std::nan("")), sticky::core::ArgumentError);
  EXPECT_THROW(firm.SetPartnerPush(100.0), sticky::core::ArgumentError);
  // the scenario's push again
  firm.SetPartnerPush(-1);
  EXPECT_DOUBLE_EQ(firm.PartnerPush(), cfg.scenario.push);
}

TEST_F(UserPartnerTest, ANonFinitePointIsIgnored) {
  Session s(model_, Config("circle"));
  RunUntil(s, 1.0);
  s.UserLead(Eigen::Vector3d(std::nan(""), 0, 0));
  EXPECT_EQ(s.Driver(), PartnerDriver::kScript);
  const Eigen::Vector3d c = s.Hand().Position();
  s.UserLead(c);
  s.UserLead(Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0));
  EXPECT_EQ(s.UserPoint(), c);
  RunUntil(s, 2.0);
  EXPECT_TRUE(s.Summarize().finite);
}

}  // namespace
}  // namespace sticky::game
