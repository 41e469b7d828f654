// The partner's script: the lead paths are what the files say and their phase never jumps;
// lead, follow, away and shove put the hand's target where the header says; switches blend
// continuously in position and velocity; recordings load relative to the scenario, from the
// command line, or fail naming the file; a step is deterministic and never returns NaN.
#include "sticky/scenarios/partner_script.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>
#include <Eigen/Geometry>

#include "sticky/core/error.h"
#include "sticky/scenarios/paths.h"

#include "eigen_matchers.h"

namespace sticky::scenarios {
namespace {

using sticky::testing::IsNear;

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDt = 0.002;  // s, the simulation step
constexpr double kR = 0.04;    // m, the hand sphere (sim::PartnerParams)
constexpr double kK = 200.0;   // N/m, the coupling

const std::string kDir = std::string(STICKY_SOURCE_DIR) + "/assets/scenarios";

Scenario Asset(const std::string& name) {
  return LoadScenario(ResolveScenario(name, kDir));
}

// a palm exactly where the partner leads it (or still, off a lead), the hand on it
PartnerSense OnPath(const PartnerScript& ps, double t,
                    const Eigen::Vector3d& n = Eigen::Vector3d::UnitZ()) {
  const Scenario& s = ps.ScenarioPlayed();
  int k = s.SegmentAt(t);
  while (k > 0 && s.segments[static_cast<size_t>(k)].mode != PartnerMode::kLead) --k;
  PartnerSense sense;
  sense.t = t;
  sense.palm_W = s.segments[static_cast<size_t>(k)].mode == PartnerMode::kLead
                     ? ps.PathPoint(k, t)
                     : Eigen::Vector3d(0.18, 0.28, 0.30);
  sense.normal_W = n;
  sense.hand_W = sense.palm_W + kR * n.normalized();
  sense.in_contact = true;
  return sense;
}

// a palm going round its own small circle, the hand on it
PartnerSense Wandering(double t) {
  const double w = 2 * kPi / 5.0;
  PartnerSense s;
  s.t = t;
  s.palm_W = Eigen::Vector3d(0.18 + 0.05 * std::cos(w * t), 0.28 + 0.05 * std::sin(w * t), 0.30);
  s.palm_v_W = Eigen::Vector3d(-0.05 * w * std::sin(w * t), 0.05 * w * std::cos(w * t), 0);
  s.normal_W = Eigen::Vector3d(0.1 * std::sin(w * t), 0, 1).normalized();
  s.hand_W = s.palm_W + kR * s.normal_W;
  s.hand_v_W = s.palm_v_W;  // riding on the palm (the normal's turning left out)
  s.in_contact = true;
  return s;
}

TEST(PartnerScript, CircleIsWhatTheFileSays) {
  const PartnerScript ps(Asset("circle"), kR, kK);
  const Eigen::Vector3d c(0.18, 0.28, 0.30);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const int n = 3000;  // one 6 s lap at 2 ms
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = ps.PathPoint(0, i * kDt);
    ASSERT_NEAR((p - c).norm(), 0.10, 1e-12) << i;
    ASSERT_NEAR(p.z(), 0.30, 1e-15) << i;
    mean += p;
  }
  EXPECT_THAT(mean / n, IsNear(c, 1e-12));
  // one lap per 6 s, from +x toward +y first (counter-clockwise seen by the partner)
  EXPECT_THAT(ps.PathPoint(0, 0), IsNear(c + Eigen::Vector3d(0.1, 0, 0), 1e-12));
  EXPECT_THAT(ps.PathPoint(0, 1.5), IsNear(c + Eigen::Vector3d(0, 0.1, 0), 1e-12));
  EXPECT_THAT(ps.PathPoint(0, 3.0), IsNear(c + Eigen::Vector3d(-0.1, 0, 0), 1e-12));
  EXPECT_THAT(ps.PathPoint(0, 6.0), IsNear(ps.PathPoint(0, 0), 1e-12));
  EXPECT_THAT(ps.PathPoint(0, 117.0), IsNear(ps.PathPoint(0, 3.0), 1e-11));
  EXPECT_NEAR(ps.Phase(120), 20.0, 1e-12);
}

TEST(PartnerScript, TorsionLoopAndFigureEight) {
  // the loop of lead-then-follow is paths.h's TorsionLoop
  const PartnerScript loop(Asset("lead-then-follow"), kR, kK);
  const TorsionLoop ref;
  for (double t = 0; t < 60; t += 0.37) EXPECT_THAT(loop.PathPoint(0, t), IsNear(ref.At(t), 1e-12));
  // the figure eight: 2 r wide, r tall, through the centre at phase 0 and 1/2
  const PartnerScript eight(Asset("figure-eight"), kR, kK);
  const Eigen::Vector3d c(0.18, 0.28, 0.30);
  Eigen::Vector3d lo = c, hi = c;
  for (int i = 0; i < 4000; ++i) {  // one 8 s lap
    const Eigen::Vector3d p = eight.PathPoint(0, i * kDt);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  EXPECT_NEAR(hi.x() - lo.x(), 0.20, 1e-9);
  EXPECT_NEAR(hi.y() - lo.y(), 0.10, 1e-6);
  EXPECT_NEAR(hi.z() - lo.z(), 0.0, 1e-15);
  EXPECT_THAT(eight.PathPoint(0, 0), IsNear(c, 1e-15));
  EXPECT_THAT(eight.PathPoint(0, 4), IsNear(c, 1e-12));
  EXPECT_THAT(eight.PathPoint(0, 2), IsNear(c + Eigen::Vector3d(0.1, 0, 0), 1e-12));
}

TEST(PartnerScript, EllipseAndTilt) {
  const Scenario s = ParseScenario(
      "[[segment]]\nat = 0\nmode = \"lead\"\npath = \"ellipse\"\nradius = 0.12\n"
      "radius_y = 0.07\nperiod = 4\n"
      "[[segment]]\nat = 10\nmode = \"lead\"\npath = \"circle\"\nradius = 0.1\ntilt = 0.5\n"
      "blend = 0\n",
      "shapes.toml");
  const PartnerScript ps(s, kR, kK);
  const Eigen::Vector3d c(0.18, 0.28, 0.30);
  // the ellipse: 2 x 12 cm wide, 2 x 7 cm tall, starting on the right (phase 0) going up
  EXPECT_THAT(ps.PathPoint(0, 0), IsNear(c + Eigen::Vector3d(0.12, 0, 0), 1e-12));
  EXPECT_THAT(ps.PathPoint(0, 1), IsNear(c + Eigen::Vector3d(0, 0.07, 0), 1e-12));
  // the tilted circle: its top turned toward the partner by 0.5 rad about x
  const double u = ps.Phase(10.0);
  const double a = 2 * kPi * u;
  const Eigen::Vector3d flat(0.1 * std::cos(a), 0.1 * std::sin(a), 0);
  EXPECT_THAT(ps.PathPoint(1, 10.0), IsNear(c + Eigen::Vector3d(flat.x(), std::cos(0.5) * flat.y(),
                                                                std::sin(0.5) * flat.y()),
                                            1e-12));
  // every point of the tilted circle stays 10 cm from the centre
  for (double t = 10; t < 14; t += 0.1) EXPECT_NEAR((ps.PathPoint(1, t) - c).norm(), 0.1, 1e-12);
}

// a follower's reaction delay: along the normal it answers where the palm was `delay` seconds
// ago; sideways it leaves its hand where it is, the touch being felt late as a whole (the
// palm's lag behind the late touch, 3.1 cm at 0.5 s, more than the 2 cm a hand is left
// beside, is no offset)
TEST(PartnerScript, ALateFollowerYieldsSidewaysAndPressesLate) {
  for (const double delay : {0.0, 0.2, 0.5}) {
    std::ostringstream text;
    text << "[partner]\ndelay = " << delay
         << "\n[[segment]]\nat = 0\nmode = \"follow\"\npush = 3\nblend = 0\n";
    PartnerScript ps(ParseScenario(text.str(), "late.toml"), kR, kK);
    std::vector<PartnerSense> senses;
    double lag = 0;
    for (int i = 0; i < 2000; ++i) {
      PartnerSense sense = Wandering(i * kDt);
      senses.push_back(sense);
      const PartnerCommand cmd = ps.Step(sense, kDt);
      if (i * kDt < delay + 0.01) continue;
      // the palm it answers: where it was `delay` ago, its normal then
      const PartnerSense& felt = senses[static_cast<size_t>(i - std::lround(delay / kDt))];
      const Eigen::Vector3d n = felt.normal_W.normalized();
      ASSERT_LE(std::abs((cmd.p_WT - felt.palm_W).dot(n) - (kR - 3.0 / kK)), 1e-12) << i;
      const Eigen::Vector3d side = (cmd.p_WT - sense.hand_W) - n * n.dot(cmd.p_WT - sense.hand_W);
      ASSERT_LE(side.norm(), 1e-12) << "delay " << delay << " step " << i;
      lag = std::max(lag, (sense.palm_W - felt.palm_W).norm());
    }
    EXPECT_NEAR(lag, 0.05 * 2 * kPi / 5.0 * delay, 0.002) << delay;
  }
}

TEST(PartnerScript, LeadPressesPushAlongTheNormalAndMovesWithThePath) {
  PartnerScript ps(Asset("circle"), kR, kK);
  const Eigen::Vector3d n = Eigen::Vector3d(0, 0.3, 1).normalized();
  PartnerCommand cmd;
  for (int i = 0; i <= 1500; ++i) cmd = ps.Step(OnPath(ps, i * kDt, n), kDt);  // past the blend
  const double t = 1500 * kDt;
  const Eigen::Vector3d c = ps.PathPoint(0, t);
  EXPECT_THAT(cmd.p_WT, IsNear(c + n * (kR - 4.0 / kK), 1e-12));
  EXPECT_THAT(cmd.path_point, IsNear(c, 1e-15));
  EXPECT_EQ(cmd.mode, PartnerMode::kLead);
  EXPECT_EQ(cmd.segment, 0);
  // dc/dt of the circle: 2 pi r / T along the tangent
  const double w = 2 * kPi / 6.0;
  EXPECT_THAT(
      cmd.v_WT,
      IsNear(Eigen::Vector3d(-0.1 * w * std::sin(w * t), 0.1 * w * std::cos(w * t), 0), 1e-8));
}

TEST(PartnerScript, LeadKeepsTheHandOnTheMiddleOfThePalm) {
  PartnerScript ps(Asset("circle"), kR, kK);
  const Eigen::Vector3d n = Eigen::Vector3d::UnitZ(), slip(0.02, -0.01, 0);
  PartnerCommand on, off;
  for (int i = 0; i <= 1500; ++i) on = ps.Step(OnPath(ps, i * kDt), kDt);
  PartnerSense s = OnPath(ps, 1500 * kDt);
  s.hand_W += slip + 0.003 * n;  // slipped sideways, and a little off the surface
  off = ps.Step(s, kDt);
  // the normal offset is left to the spring; the sideways one is pulled back at half gain,
  // plus the first step of its integral (dt / 2 s)
  EXPECT_THAT(off.p_WT - on.p_WT, IsNear(-(0.5 + kDt / 2.0) * slip, 1e-12));
}

TEST(PartnerScript, FollowPushesLightlyWhereThePalmGoes) {
  // a constant push here (stance_stiffness 0); the stance has its own test
  Scenario s = ParseScenario(
      "[partner]\nstance_stiffness = 0\n[[segment]]\nat = 0\nmode = \"follow\"\npush = 3\n"
      "blend = 0.5\n",
      "follow.toml");
  PartnerScript ps(s, kR, kK);
  for (int i = 0; i < 5000; ++i) {
    const PartnerSense sense = Wandering(i * kDt);
    const PartnerCommand cmd = ps.Step(sense, kDt);
    EXPECT_EQ(cmd.mode, PartnerMode::kFollow);
    if (i * kDt < 0.5) continue;
    ASSERT_THAT(cmd.p_WT, IsNear(sense.palm_W + sense.normal_W * (kR - 3.0 / kK), 1e-12)) << i;
    ASSERT_THAT(cmd.v_WT, IsNear(sense.palm_v_W, 1e-12)) << i;
    ASSERT_THAT(cmd.path_point, IsNear(sense.palm_W, 0.0)) << i;
  }
  // and yields sideways: a hand slid off the palm's centre is left where it is (no pull
  // back, which under sticking friction would drag the palm along), pressed along the normal
  {
    PartnerSense sense = Wandering(12);
    const Eigen::Vector3d side = sense.normal_W.cross(Eigen::Vector3d::UnitY()).normalized() * 0.02;
    sense.hand_W += side;
    const PartnerCommand cmd = ps.Step(sense, kDt);
    EXPECT_THAT(cmd.p_WT, IsNear(sense.palm_W + side + sense.normal_W * (kR - 3.0 / kK), 1e-12));
  }
  // a normal given unnormalised counts as its direction
  PartnerSense sense = Wandering(20);
  const PartnerCommand a = ps.Step(sense, kDt);
  sense.normal_W *= 7.0;
  EXPECT_THAT(ps.Step(sense, kDt).p_WT, IsNear(a.p_WT, 1e-12));
}

TEST(PartnerScript, ShovePutsTheTargetBehindThePalmAtOnce) {
  PartnerScript ps(Asset("shove"), kR, kK);
  PartnerCommand before, cmd;
  int i = 0;
  for (; i * kDt < 20.0 - 1e-9; ++i) before = ps.Step(OnPath(ps, i * kDt), kDt);
  const PartnerSense at = OnPath(ps, 20.0);
  cmd = ps.Step(at, kDt);
  EXPECT_EQ(cmd.mode, PartnerMode::kShove);
  EXPECT_EQ(cmd.segment, 1);
  const Eigen::Vector3d hold = at.palm_W - at.normal_W * (0.50 - kR);
  EXPECT_THAT(cmd.p_WT, IsNear(hold, 1e-15));
  // sudden: from pressing 4 N to 0.5 m behind the palm in one step
  EXPECT_NEAR((cmd.p_WT - before.p_WT).norm(), 0.50 - 4.0 / kK, 1e-3);
  // the spring pulls with about k d once the sphere touches the palm
  EXPECT_NEAR(kK * (at.hand_W - cmd.p_WT).dot(at.normal_W), kK * 0.50, 1e-9);
  // it stays there, wherever the palm yields to, for 0.3 s
  for (++i; i * kDt < 20.3 - 1e-9; ++i) {
    PartnerSense s = Wandering(i * kDt);
    s.palm_W -= Eigen::Vector3d(0, 0, 0.1);
    cmd = ps.Step(s, kDt);
    ASSERT_THAT(cmd.p_WT, IsNear(hold, 0.0)) << i;
    ASSERT_EQ(cmd.v_WT.norm(), 0.0) << i;
  }
  // then relaxes to following, without a jump
  PartnerCommand prev = cmd;
  for (; i * kDt < 25; ++i) {
    const PartnerSense s = Wandering(i * kDt);
    cmd = ps.Step(s, kDt);
    ASSERT_THAT(cmd.p_WT, IsNear(prev.p_WT, 0.01)) << i;  // 0.5 m over 0.2 s
    prev = cmd;
    if (i * kDt > 20.5 + 1e-9) {
      // following: on the palm's normal line, pressing with the light push that the stance
      // term adjusts (within its bounds, 0 to 3 x 4 + 5 N)
      const Eigen::Vector3d d = cmd.p_WT - s.palm_W;
      const Eigen::Vector3d n = s.normal_W.normalized();
      ASSERT_LE((d - n * n.dot(d)).norm(), 1e-12) << i;
      const double push = kK * (kR - n.dot(d));
      ASSERT_GE(push, 0.0) << i;
      ASSERT_LE(push, 17.0 + 1e-9) << i;
    }
  }
}

TEST(PartnerScript, AwayRetreatsFromWhereThePalmWas) {
  PartnerScript ps(Asset("let-go"), kR, kK);
  PartnerSense start;
  PartnerCommand cmd;
  for (int i = 0; i * kDt < 35.0 - 1e-9; ++i) {
    const double t = i * kDt;
    PartnerSense s = t < 30 - 1e-9 ? OnPath(ps, t) : Wandering(t);
    if (std::abs(t - 30) < 1e-9) start = s;
    cmd = ps.Step(s, kDt);
    if (t < 31.0 + 1e-9) continue;  // the 1 s blend
    EXPECT_EQ(cmd.mode, PartnerMode::kAway);
    ASSERT_THAT(cmd.p_WT, IsNear(start.palm_W + start.normal_W * (kR + 0.25), 1e-15)) << i;
    ASSERT_EQ(cmd.v_WT.norm(), 0.0) << i;
    ASSERT_THAT(cmd.path_point, IsNear(s.palm_W, 0.0)) << i;
  }
}

// steps a scenario at 2 ms with `sense`, checking that the target never jumps by more than
// max_step and that v_T is the target's derivative (central difference) within max_v
template <class Sense>
void ExpectSmooth(PartnerScript& ps, double seconds, double max_step, double max_v, Sense sense) {
  std::vector<PartnerCommand> cmds;
  for (int i = 0; i * kDt < seconds; ++i) cmds.push_back(ps.Step(sense(i * kDt), kDt));
  for (size_t i = 1; i + 1 < cmds.size(); ++i) {
    ASSERT_THAT(cmds[i].p_WT, IsNear(cmds[i - 1].p_WT, max_step)) << i * kDt << " s";
    const Eigen::Vector3d fd = (cmds[i + 1].p_WT - cmds[i - 1].p_WT) / (2 * kDt);
    ASSERT_THAT(fd, IsNear(cmds[i].v_WT, max_v)) << i * kDt << " s";
  }
}

TEST(PartnerScript, LetGoBlendsContinuously) {
  PartnerScript ps(Asset("let-go"), kR, kK);
  // the first segment blends from the hand's first position
  PartnerScript first = ps;
  const PartnerSense s0 = Wandering(0);
  EXPECT_THAT(first.Step(s0, kDt).p_WT, IsNear(s0.hand_W, 1e-15));
  // v_T leaves out the turning of the palm normal (a sense has no palm rotation): the target
  // sits 2 cm along a normal turning at 0.13 rad/s, 2.5 mm/s
  ExpectSmooth(ps, 70, 2e-3, 5e-3, Wandering);
  // from t = 38 the circle is led again at its rhythm, from where the palm was then, as a
  // person taking the lead does: the path point at 38 is the circle's point nearest the palm
  EXPECT_NEAR(ps.Phase(40), 40 / 6.0, 1e-12);
  const Eigen::Vector3d palm = Wandering(38).palm_W;
  const double nearest = (ps.PathPoint(3, 38) - palm).norm();
  for (int i = 0; i < 60; ++i)
    EXPECT_LE(nearest, (ps.PathPoint(0, 38 + i * 0.1) - palm).norm() + 1e-3) << i;
  // the shift is a phase shift: the same circle, the same speed
  EXPECT_NEAR((ps.PathPoint(3, 40) - Eigen::Vector3d(0.18, 0.28, 0.30)).norm(), 0.10, 1e-9);
}

TEST(PartnerScript, LeadToLeadSwitchesNeverJump) {
  const Scenario s = ParseScenario(
      "[[segment]]\nat = 0\nmode = \"lead\"\n"
      "[[segment]]\nat = 10\nmode = \"lead\"\nspeed = 1.5\n"
      "[[segment]]\nat = 20\nmode = \"lead\"\nperiod = 4\ndirection = -1\n"
      "[[segment]]\nat = 30\nmode = \"lead\"\npath = \"torsion-loop\"\nblend = 2\n"
      "[[segment]]\nat = 40\nmode = \"lead\"\npath = \"figure-eight\"\nblend = 2\n"
      "[[segment]]\nat = 50\nmode = \"lead\"\nblend = 0\ndrift_to = [0.17, 0.28, 0.30]\n"
      "drift_seconds = 10\n",
      "switches.toml");
  PartnerScript ps(s, kR, kK);
  // the phase integrates a rate ramped over each blend (smoothstep integrates to 1/2)
  const double r0 = 1 / 6.0, r1 = 1.5 / 6.0, r2 = -1.5 / 4.0;
  EXPECT_NEAR(ps.Phase(10), 10 * r0, 1e-12);
  EXPECT_NEAR(ps.Phase(20), 10 * r0 + (r0 + r1) / 2 + 9 * r1, 1e-12);
  EXPECT_NEAR(ps.Phase(30), 10 * r0 + (r0 + r1) / 2 + 9 * r1 + (r1 + r2) / 2 + 9 * r2, 1e-12);
  const double h = 1e-6;
  EXPECT_NEAR((ps.Phase(20.5 + h) - ps.Phase(20.5 - h)) / (2 * h), (r1 + r2) / 2, 1e-6);
  // a speed, period, direction or drift change moves the path point by at most the speed
  const double fastest = 2 * kPi * 0.1 * 1.5 / 4.0;  // m/s
  for (int k : {1, 2, 5}) {
    const double at = s.segments[static_cast<size_t>(k)].at;
    EXPECT_THAT(ps.PathPoint(k, at + kDt), IsNear(ps.PathPoint(k - 1, at), fastest * kDt)) << k;
    EXPECT_THAT(ps.PathPoint(k, at), IsNear(ps.PathPoint(k - 1, at), 1e-15)) << k;
  }
  // the hand's target, through changes of path kind too, never jumps and moves at v_T
  ExpectSmooth(ps, 60, 1e-3, 1e-3, [&](double t) { return OnPath(ps, t); });
}

TEST(PartnerScript, DriftStartsWithoutAJump) {
  const PartnerScript ps(Asset("paper-session"), kR, kK);
  // lap speed plus drift speed bounds every step's move, across both drift starts
  const double lap = 2 * kPi * 0.1 / 6.0;
  for (int k = 1; k <= 2; ++k) {
    const double at = ps.ScenarioPlayed().segments[static_cast<size_t>(k)].at;
    const Segment& seg = ps.ScenarioPlayed().segments[static_cast<size_t>(k)];
    const double drift = (*seg.drift_to - seg.path.center).norm() / seg.drift_seconds;
    for (double t = at - 0.01; t < at + 0.01; t += kDt) {
      const int a = ps.ScenarioPlayed().SegmentAt(t), b = ps.ScenarioPlayed().SegmentAt(t + kDt);
      EXPECT_THAT(ps.PathPoint(b, t + kDt),
                  IsNear(ps.PathPoint(a, t), (lap + drift) * kDt * (1 + 1e-6)))
          << t;
    }
  }
  // the circle stays a circle about the moving centre, and ends at the right shoulder's side
  for (double t = 60; t < 300; t += 1.3)
    EXPECT_NEAR((ps.PathPoint(ps.ScenarioPlayed().SegmentAt(t), t) -
                 ps.ScenarioPlayed()
                     .segments[static_cast<size_t>(ps.ScenarioPlayed().SegmentAt(t))]
                     .CenterAt(t))
                    .norm(),
                0.10, 1e-12);
  EXPECT_NEAR(ps.PathPoint(2, 300).z(), 0.32, 1e-12);
  EXPECT_NEAR(ps.PathPoint(1, 180).z(), 0.30, 1e-12);
}

TEST(PartnerScript, DeterministicAndNeverNaN) {
  PartnerScript a(Asset("let-go"), kR, kK), b(Asset("let-go"), kR, kK);
  PartnerCommand last;
  for (int i = 0; i < 20000; ++i) {
    const PartnerSense s = Wandering(i * kDt);
    const PartnerCommand ca = a.Step(s, kDt), cb = b.Step(s, kDt);
    ASSERT_EQ(ca.p_WT, cb.p_WT) << i;
    ASSERT_EQ(ca.v_WT, cb.v_WT) << i;
    ASSERT_EQ(ca.path_point, cb.path_point) << i;
    ASSERT_EQ(ca.segment, cb.segment) << i;
    last = ca;
  }
  // a non-finite or degenerate sense repeats the last command
  PartnerSense bad = Wandering(40.002);
  bad.palm_W.x() = std::nan("");
  PartnerCommand c = a.Step(bad, kDt);
  EXPECT_EQ(c.p_WT, last.p_WT);
  EXPECT_EQ(c.v_WT, last.v_WT);
  bad = Wandering(40.004);
  bad.normal_W.setZero();
  EXPECT_EQ(a.Step(bad, kDt).p_WT, last.p_WT);
  bad = Wandering(40.006);
  bad.hand_v_W.y() = INFINITY;
  EXPECT_EQ(a.Step(bad, kDt).p_WT, last.p_WT);
  // a non-finite time: the last one plus dt
  PartnerSense no_clock = Wandering(40.008);
  const PartnerCommand expect = b.Step(no_clock, kDt);
  no_clock.t = std::nan("");
  const PartnerCommand got = a.Step(no_clock, kDt);
  EXPECT_THAT(got.p_WT, IsNear(expect.p_WT, 1e-12));
  // before any valid sense: pressing on the first path point
  PartnerScript fresh(Asset("circle"), kR, kK);
  const PartnerCommand f = fresh.Step(bad, kDt);
  EXPECT_THAT(f.p_WT, IsNear(fresh.PathPoint(0, 0) + Eigen::Vector3d(0, 0, kR - 4.0 / kK), 1e-15));
  EXPECT_TRUE(f.v_WT.allFinite());
}

TEST(PartnerScript, RejectsBadArguments) {
  const Scenario s = Asset("circle");
  EXPECT_THROW(PartnerScript(s, 0.0, kK), sticky::core::ArgumentError);
  EXPECT_THROW(PartnerScript(s, kR, std::nan("")), sticky::core::ArgumentError);
  // a scenario built in code is checked for what the arithmetic needs
  Scenario bad = s;
  bad.segments[0].path.period = 0;
  EXPECT_THROW(PartnerScript(bad, kR, kK), ScenarioError);
  bad = s;
  bad.segments.push_back(bad.segments[0]);  // a second segment at 0
  EXPECT_THROW(PartnerScript(bad, kR, kK), ScenarioError);
  bad.segments.clear();
  EXPECT_THROW(PartnerScript(bad, kR, kK), ScenarioError);
  const PartnerScript ps(Asset("lead-then-follow"), kR, kK);
  EXPECT_THROW(ps.PathPoint(1, 70), sticky::core::ArgumentError);  // follow: no path
  EXPECT_THROW(ps.PathPoint(2, 0), sticky::core::ArgumentError);
}

// recordings in a fresh temporary folder, removed at the end
class Recording : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sticky_partner_script_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_ / "rec");
    // a 4 s circle of radius 5 cm about (1, 1, 1), sampled at 100 Hz, in rec/hand.csv
    std::ofstream csv(dir_ / "rec" / "hand.csv");
    csv << std::setprecision(17) << "t,x,y,z\n";
    for (int i = 0; i < 400; ++i) {
      const double t = i / 100.0, a = 2 * kPi * t / 4.0;
      csv << 10 + t << "," << 1 + 0.05 * std::cos(a) << "," << 1 + 0.05 * std::sin(a) << ",1\n";
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& content) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << content;
    return path;
  }
  // the ScenarioError message of building a script from the file
  std::string Error(const std::string& path, const std::string& override_csv = "") {
    try {
      PartnerScript(LoadScenario(path), kR, kK, override_csv);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for " << path;
    return "";
  }
  fs::path dir_;
};

const std::string kCsvLead = "[[segment]]\nat = 0\nmode = \"lead\"\npath = \"csv\"\n";  // 1-4

TEST_F(Recording, ResolvedAgainstTheScenarioAndMoved) {
  const std::string path =
      Write("s.toml", kCsvLead + "csv = \"rec/hand.csv\"\nscale = 2\ntime_scale = 2\n");
  const PartnerScript ps(LoadScenario(path), kR, kK);
  EXPECT_EQ(ps.ScenarioPlayed().segments[0].path.csv, (dir_ / "rec" / "hand.csv").string());
  // recentred on the default centre, twice as large, twice as slow (a lap of 3.99 s * 2)
  const Eigen::Vector3d c(0.18, 0.28, 0.30);
  const double lap = 3.99 * 2;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i = 0; i < 100; ++i) mean += ps.PathPoint(0, lap * i / 100.0);
  EXPECT_THAT(mean / 100, IsNear(c, 2e-3));
  EXPECT_NEAR((ps.PathPoint(0, 1.0) - c).norm(), 0.10, 2e-3);
  EXPECT_THAT(ps.PathPoint(0, 2.0), IsNear(c + Eigen::Vector3d(0, 0.1, 0), 2e-3));  // a quarter lap
  EXPECT_NEAR(ps.Phase(lap), 1.0, 1e-12);
  // looping: the join does not jump
  double worst = 0;
  for (double t = lap - 0.1; t < lap + 0.1; t += kDt)
    worst = std::max(worst, (ps.PathPoint(0, t + kDt) - ps.PathPoint(0, t)).norm());
  EXPECT_LT(worst, 0.5e-3);
  EXPECT_THAT(ps.PathPoint(0, lap), IsNear(ps.PathPoint(0, 0), 1e-12));
  EXPECT_THAT(ps.PathPoint(0, 3 * lap + 1.0), IsNear(ps.PathPoint(0, 1.0), 1e-9));
}

TEST_F(Recording, HeldAtTheEndWithoutLoop) {
  const std::string path =
      Write("s.toml", kCsvLead + "csv = \"rec/hand.csv\"\nloop = false\nrecenter = false\n");
  const PartnerScript ps(LoadScenario(path), kR, kK);
  // in its own coordinates, the last sample held
  const double a = 2 * kPi * 3.99 / 4.0;
  const Eigen::Vector3d last(1 + 0.05 * std::cos(a), 1 + 0.05 * std::sin(a), 1);
  EXPECT_THAT(ps.PathPoint(0, 3.99), IsNear(last, 1e-9));
  EXPECT_THAT(ps.PathPoint(0, 50), IsNear(last, 1e-9));
  EXPECT_THAT(ps.PathPoint(0, 0), IsNear(Eigen::Vector3d(1.05, 1, 1), 1e-9));
}

TEST_F(Recording, FromTheCommandLine) {
  const Scenario recorded = Asset("recorded");
  const std::string csv = (dir_ / "rec" / "hand.csv").string();
  const PartnerScript ps(recorded, kR, kK, csv);
  EXPECT_EQ(ps.ScenarioPlayed().segments[0].path.csv, csv);
  EXPECT_NEAR((ps.PathPoint(0, 0.5) - Eigen::Vector3d(0.18, 0.28, 0.30)).norm(), 0.05, 1e-3);
  // without it, the message says where to give one
  try {
    PartnerScript(recorded, kR, kK);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.rfind(recorded.source + ":8: segment 1:", 0), 0u) << msg;
    EXPECT_NE(msg.find("--partner-csv"), std::string::npos) << msg;
  }
  // a csv named in the file wins over the command line
  const std::string path = Write("s.toml", kCsvLead + "csv = \"rec/hand.csv\"\n");
  EXPECT_EQ(PartnerScript(LoadScenario(path), kR, kK, "/no/such.csv")
                .ScenarioPlayed()
                .segments[0]
                .path.csv,
            csv);
}

TEST_F(Recording, MissingOrMalformedNamesTheFile) {
  std::string path = Write("s.toml", "seconds = 10\n" + kCsvLead + "csv = \"nope.csv\"\n");
  std::string msg = Error(path);
  EXPECT_EQ(msg.rfind(path + ":2: segment 1: recording ", 0), 0u) << msg;
  EXPECT_NE(msg.find((dir_ / "nope.csv").string() + ": cannot open trajectory CSV"),
            std::string::npos)
      << msg;
  msg = Error(Write("r.toml", kCsvLead), (dir_ / "gone.csv").string());
  EXPECT_NE(msg.find((dir_ / "gone.csv").string() + ": cannot open trajectory CSV"),
            std::string::npos)
      << msg;
  // a bad number on the CSV's third line
  Write("bad.csv", "t,x,y,z\n0,0,0,0\n0.1,zero,0,0\n");
  msg = Error(Write("s.toml", kCsvLead + "csv = \"bad.csv\"\n"));
  EXPECT_NE(msg.find((dir_ / "bad.csv").string() + ":3:"), std::string::npos) << msg;
  // a single row
  Write("one.csv", "t,x,y,z\n0,0,0,0\n");
  msg = Error(Write("s.toml", kCsvLead + "csv = \"one.csv\"\n"));
  EXPECT_NE(msg.find("single row"), std::string::npos) << msg;
  // millimetres
  Write("mm.csv", "t,x,y,z\n0,0,0,0\n1,100,0,0\n2,0,3000,0\n");
  msg = Error(Write("s.toml", kCsvLead + "csv = \"mm.csv\"\n"));
  EXPECT_NE(msg.find("scale = 0.001"), std::string::npos) << msg;
  const std::string ok = Write("s.toml", kCsvLead + "csv = \"mm.csv\"\nscale = 0.0001\n");
  EXPECT_NO_THROW(PartnerScript(LoadScenario(ok), kR, kK));
}

}  // namespace
}  // namespace sticky::scenarios
