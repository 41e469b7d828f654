// The partner zoo: a partner leads a loop for a few laps, then only follows; the robot must
// carry that loop on, at its size and speed, however the follower presses (2 to 10 N), with
// a stance (up to 60 N/m), a tremor or a late answer. Each follow phase is scored from 3 s
// after the switch over whole laps: the hand's median distance to its own path over the last
// two laps led at most 2 cm, its path speed 85-115% of that path's, contact at least 98%, no
// loss, no freeze. Every loop is one the arm reaches comfortably (each joint keeps a margin
// from its limits while the partner leads it). Seeds 1-3.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "humanoid.h"
#include "sticky/game/session.h"
#include "test_support.h"

namespace sticky::game {
namespace {

const std::string kAssets = std::string(STICKY_SOURCE_DIR) + "/assets";

// one loop the partner leads: a path of the scenario format
struct Loop {
  std::string path = "circle";
  double radius = 0.10;
  double period = 6.0;  // s a lap
  int direction = 1;
  Eigen::Vector3d centre{0.18, 0.28, 0.30};
  double height = 0;    // torsion loop: its z amplitude
  double radius_y = 0;  // ellipse: its half-height
  double tilt = 0;      // rad, the plane turned about x
  double lead = 36;     // s led before the partner follows
};

// how the partner follows
struct Follower {
  double press = 4.0;   // N
  double stance = 0.0;  // N/m
  double delay = 0.0;   // s
  double tremor = -1;   // m, < 0: the session's own
};

struct Case {
  const char* name;
  std::vector<Loop> loops;  // each led, then followed
  Follower follower;
  double follow = 30;  // s of each follow phase
};

Loop Circle(double radius, double period, int direction = 1) {
  Loop l;
  l.radius = radius;
  l.period = period;
  l.direction = direction;
  l.lead = 6 * period;
  return l;
}

Loop At(Loop l, double x, double y, double z) {
  l.centre = {x, y, z};
  return l;
}

Loop Shaped(std::string path, double radius, double period, int direction, double extra = 0) {
  Loop l = Circle(radius, period, direction);
  l.path = std::move(path);
  if (l.path == "torsion-loop") l.height = extra;
  if (l.path == "ellipse") l.radius_y = extra;
  return l;
}

Loop Tilted(Loop l, double tilt) {
  l.tilt = tilt;
  return l;
}

Follower Press(double press, double stance = 0, double delay = 0, double tremor = -1) {
  return {press, stance, delay, tremor};
}

const std::vector<Case>& Zoo() {
  static const std::vector<Case> zoo = {
      // the flat circle the paper taught, any press
      {"circle_4N", {Circle(0.10, 6)}, Press(4)},
      {"circle_2N", {Circle(0.10, 6)}, Press(2)},
      {"circle_10N", {Circle(0.10, 6)}, Press(10)},
      // stances and late answers
      {"circle_back_7N_stance40", {Circle(0.10, 6, -1)}, Press(7, 40)},
      {"circle_3N_stance60", {Circle(0.10, 6)}, Press(3, 60)},
      {"circle_6N_late200ms", {Circle(0.10, 6)}, Press(6, 0, 0.2)},
      {"circle_late300ms", {Circle(0.10, 6)}, Press(4, 0, 0.3)},
      {"circle_tremor2mm_stance20", {Circle(0.10, 6)}, Press(4, 20, 0, 0.002)},
      // other shapes, sizes, speeds, places
      {"ellipse", {At(Shaped("ellipse", 0.12, 7, 1, 0.07), 0.20, 0.29, 0.30)}, Press(4)},
      {"ellipse_back_9N", {At(Shaped("ellipse", 0.12, 7, -1, 0.07), 0.20, 0.29, 0.30)}, Press(9)},
      {"figure_eight", {Shaped("figure-eight", 0.10, 8, 1)}, Press(4)},
      {"figure_eight_wide_back",
       {At(Shaped("figure-eight", 0.15, 10, -1), 0.22, 0.29, 0.30)},
       Press(5)},
      {"small_fast", {Circle(0.05, 4)}, Press(4)},
      {"big_back", {At(Circle(0.15, 9, -1), 0.25, 0.30, 0.32)}, Press(4)},
      {"big_slow", {At(Circle(0.15, 10), 0.25, 0.30, 0.32)}, Press(4)},
      {"off_centre", {At(Circle(0.08, 7), 0.24, 0.33, 0.28)}, Press(4)},
      // loops with depth
      {"torsion", {Shaped("torsion-loop", 0.10, 6, 1, 0.04)}, Press(4)},
      {"torsion_back_2N_stance60", {Shaped("torsion-loop", 0.10, 6, -1, 0.04)}, Press(2, 60)},
      {"tilted", {Tilted(At(Circle(0.09, 7), 0.20, 0.30, 0.30), 0.5)}, Press(4)},
      {"tilted_back_late150ms",
       {Tilted(At(Circle(0.09, 7, -1), 0.20, 0.30, 0.30), -0.5)},
       Press(4, 0, 0.15)},
      // a handover: the circle led and carried on, then a new loop led and carried on
      {"handover",
       {Circle(0.10, 6), At(Shaped("figure-eight", 0.12, 7, 1), 0.22, 0.29, 0.30)},
       Press(4),
       25},
  };
  return zoo;
}

std::string Toml(const Case& c, uint64_t seed, std::vector<double>* switches) {
  std::ostringstream t;
  t << "seconds = 86400\nseed = " << seed << "\n[partner]\npush = 4.0\n";
  t << "stance_stiffness = " << c.follower.stance << "\ndelay = " << c.follower.delay << "\n";
  if (c.follower.tremor >= 0) t << "tremor = " << c.follower.tremor << "\n";
  double at = 0;
  for (const Loop& l : c.loops) {
    t << "[[segment]]\nat = " << at << "\nmode = \"lead\"\npath = \"" << l.path << "\"\n";
    t << "radius = " << l.radius << "\nperiod = " << l.period << "\ndirection = " << l.direction;
    t << "\ncenter = [" << l.centre.x() << ", " << l.centre.y() << ", " << l.centre.z() << "]\n";
    if (l.path == "torsion-loop") t << "height = " << l.height << "\n";
    if (l.path == "ellipse") t << "radius_y = " << l.radius_y << "\n";
    if (l.tilt != 0) t << "tilt = " << l.tilt << "\n";
    // a new loop after following grows in over a lap, as a person changes the game
    if (at > 0) t << "blend = " << l.period << "\n";
    at += l.lead;
    switches->push_back(at);
    t << "[[segment]]\nat = " << at << "\nmode = \"follow\"\npush = " << c.follower.press << "\n";
    at += c.follow;
  }
  return t.str();
}

// a follow phase and the lead before it
struct Phase {
  double at = 0, end = 0, lap = 0;  // the switch, the phase's end, the loop's lap (s)
  std::vector<Eigen::Vector3d> taught, followed;
  int steps = 0, contact = 0, losses = 0, freezes = 0;
  double margin = 1e9;  // rad: the arm joints' nearest approach to a limit while led
};

class PartnerZooTest : public ::testing::TestWithParam<std::tuple<int, int>> {
 protected:
  PartnerZooTest() : model_(sticky::testing::Humanoid()) {}
  robot::RobotModel model_;
};

TEST_P(PartnerZooTest, TheRobotCarriesTheLoopLedBeforeOn) {
  const Case& c = Zoo()[static_cast<size_t>(std::get<0>(GetParam()))];
  const auto seed = static_cast<uint64_t>(std::get<1>(GetParam()));
  std::vector<double> switches;
  SessionConfig cfg;
  cfg.scenario = scenarios::ParseScenario(Toml(c, seed, &switches), std::string(c.name) + ".toml");
  cfg.seed = seed;
  Session s(model_, cfg);
  std::vector<Phase> phases;
  for (size_t i = 0; i < c.loops.size(); ++i) {
    Phase p;
    p.at = switches[i];
    p.lap = c.loops[i].period;
    // whole laps from 3 s after the switch
    p.end = p.at + 3 + std::floor((c.follow - 3) / p.lap) * p.lap;
    phases.push_back(p);
  }
  const std::vector<int>& arm = s.Controller().ArmDofs();
  const Eigen::VectorXd lo = model_.LowerLimits(), hi = model_.UpperLimits();
  int losses = 0, freezes = 0;
  const double end = switches.back() + c.follow;
  while (s.Time() < end - 1e-9) {
    s.Step();
    const double t = s.Time();
    const control::ControlStatus& st = s.Controller().Status();
    for (size_t i = 0; i < phases.size(); ++i) {
      Phase& p = phases[i];
      const double lead_start = i == 0 ? 0.0 : phases[i - 1].at + c.follow;
      if (t > lead_start + 2 * p.lap && t < p.at) {
        const Eigen::VectorXd& q = s.World().JointPositions();
        for (const int k : arm) p.margin = std::min({p.margin, q(k) - lo(k), hi(k) - q(k)});
      }
      if (t >= p.at && t < p.at + c.follow) {
        p.losses += st.losses - losses;
        p.freezes += st.freezes - freezes;
      }
      if (t >= p.at + 3 && t < p.end) {
        ++p.steps;
        p.contact += s.Contact().in_contact ? 1 : 0;
        if (st.learned) p.followed.push_back(st.hand);
      }
      if (st.learned && t >= p.at - 2 * p.lap && t < p.at) p.taught.push_back(st.hand);
    }
    losses = st.losses;
    freezes = st.freezes;
  }
  for (size_t i = 0; i < phases.size(); ++i) {
    const Phase& p = phases[i];
    SCOPED_TRACE(std::string(c.name) + ", follow phase " + std::to_string(i + 1));
    ASSERT_GT(p.taught.size(), 10u);
    ASSERT_GT(p.followed.size(), 10u) << "the robot stopped leading (lost or frozen)";
    const double median = testing::Quantile(testing::SortedDistances(p.followed, p.taught), 0.5);
    const double speed = testing::PathSpeed(p.followed, 0.1) / testing::PathSpeed(p.taught, 0.1);
    const double contact = static_cast<double>(p.contact) / p.steps;
    std::printf(
        "%s seed %d phase %zu: median %.2f cm, speed %.0f%%, contact %.4f, margin %.2f rad\n",
        c.name, static_cast<int>(seed), i + 1, 100 * median, 100 * speed, contact, p.margin);
    EXPECT_GT(p.margin, 0.05) << "a loop the arm does not reach comfortably";
    EXPECT_LE(median, 0.02);
    EXPECT_GE(speed, 0.85);
    EXPECT_LE(speed, 1.15);
    EXPECT_GE(contact, 0.98);
    EXPECT_EQ(p.losses, 0);
    EXPECT_EQ(p.freezes, 0);
  }
}

// a follower who lets go while the robot leads is not chased: the robot stops within the
// rest of the half lap its loop draws the palm back in (a late follower's press lapses
// there, so the push is not read) and a quarter second, its hand no farther forward of the
// suggestion than the press it was set for over the stiffness along the normal, and 1 cm
TEST_F(PartnerZooTest, AFollowerWhoLetsGoWhileTheRobotLeadsIsNotChased) {
  for (const double delay : {0.0, 0.3}) {
    std::ostringstream t;
    t << "seconds = 60\nseed = 1\n[partner]\npush = 4.0\ndelay = " << delay << "\n";
    t << "[[segment]]\nat = 0\nmode = \"lead\"\npath = \"circle\"\nradius = 0.10\nperiod = 6\n";
    t << "center = [0.18, 0.28, 0.30]\n";
    t << "[[segment]]\nat = 36\nmode = \"follow\"\npush = 4\n";
    t << "[[segment]]\nat = 50\nmode = \"away\"\naway_distance = 0.25\n";
    SessionConfig cfg;
    cfg.scenario = scenarios::ParseScenario(t.str(), "let_go_led.toml");
    cfg.seed = 1;
    Session s(model_, cfg);
    double lost_at = -1, forward = 0, allowed = 0;
    Eigen::Vector3d at_loss = Eigen::Vector3d::Zero();
    while (s.Time() < 56.0 - 1e-9) {
      s.Step();
      const control::ControlStatus& st = s.Controller().Status();
      if (s.Time() < 50.0) {
        ASSERT_EQ(st.losses, 0) << "delay " << delay << ": lost before letting go";
        // the press over the normal stiffness the hand is set for, once the robot leads
        allowed = (st.target - st.suggested).dot(s.Controller().Forward());
        continue;
      }
      if (st.mode == control::Mode::kLost) {
        lost_at = s.Time();
        at_loss = st.hand;
        break;
      }
      forward = std::max(forward, (st.hand - st.suggested).dot(s.Controller().Forward()));
    }
    std::printf("delay %.1f s: lost %.2f s after letting go, hand %.1f cm forward (set %.1f)\n",
                delay, lost_at - 50.0, 100 * forward, 100 * allowed);
    ASSERT_GT(lost_at, 50.0) << "delay " << delay;
    EXPECT_LT(lost_at, 50.0 + 3.0 + 0.25 + 0.1) << "delay " << delay;
    EXPECT_LT(forward, allowed + 0.01) << "delay " << delay;
    // a loss told late holds where the loop has got, not where the push weakened far back
    // along it: no yank back there, no freeze
    double moved = 0;
    while (s.Time() < lost_at + 2.0) {
      s.Step();
      moved = std::max(moved, (s.Controller().Status().hand - at_loss).norm());
    }
    std::printf("  then held within %.1f cm of the hand at the loss\n", 100 * moved);
    EXPECT_EQ(s.Controller().Status().freezes, 0) << "delay " << delay;
    EXPECT_LT(moved, allowed + 0.02) << "delay " << delay;
  }
}

std::string Name(const ::testing::TestParamInfo<std::tuple<int, int>>& info) {
  return std::string(Zoo()[static_cast<size_t>(std::get<0>(info.param))].name) + "_seed" +
         std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Zoo, PartnerZooTest,
                         ::testing::Combine(::testing::Range(0, static_cast<int>(Zoo().size())),
                                            ::testing::Values(1, 2, 3)),
                         Name);

}  // namespace
}  // namespace sticky::game
