// Whole games in the Bullet world, the issue's numbers: the taught circle keeps contact at
// least 98% of the time with a mean force of 1 to 8 N and none above 20 N; a shove freezes the
// robot within 10 ms with every value finite; a partner that lets go is not chased and the
// game resumes when it comes back; a sideways jerk of the partner translates the knots
// without the suggested point jumping; the same seed gives the same game. lead-then-follow:
// once the partner follows, the robot carries the loop on within 2 cm; paper-session follows
// the partner's drift.
#include "sticky/game/session.h"
#include "humanoid.h"
#include "test_support.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace sticky::game {
namespace {

const std::string kAssets = std::string(STICKY_SOURCE_DIR) + "/assets";

class SessionTest : public ::testing::Test {
 protected:
  SessionTest() : model_(sticky::testing::Humanoid()) {}
  SessionConfig Config(const std::string& scenario) const {
    SessionConfig c;
    c.scenario = scenarios::LoadScenario(kAssets + "/scenarios/" + scenario + ".toml");
    return c;
  }
  robot::RobotModel model_;
};

TEST_F(SessionTest, TheTaughtCircleKeepsALightContact) {
  Session s(model_, Config("circle"));
  while (s.Time() < 120.0 - 1e-9) s.Step();
  const Summary sum = s.Summarize();
  std::printf(
      "circle, 120 s: contact %.4f, force mean %.2f N, rms %.2f N, max %.2f N, "
      "matched %.3f, %zu prototypes\n",
      sum.contact_fraction, sum.force_mean_n, sum.force_rms_n, sum.force_max_n,
      sum.matched_fraction, sum.prototypes);
  EXPECT_GE(sum.contact_fraction, 0.98);
  EXPECT_GE(sum.force_mean_n, 1.0);
  EXPECT_LE(sum.force_mean_n, 8.0);
  EXPECT_LT(sum.force_max_n, 20.0);
  EXPECT_EQ(sum.freezes, 0);
  EXPECT_EQ(sum.losses, 0);
  EXPECT_TRUE(sum.finite);
  // the learner learnt the circle: most predictions come from memory by the end
  EXPECT_GT(sum.matched_fraction, 0.8);
}

TEST_F(SessionTest, AShoveFreezesTheRobotWithin10ms) {
  const SessionConfig cfg = Config("shove");
  const double shove_at = cfg.scenario.segments.at(1).at;
  Session s(model_, cfg);
  double frozen_at = -1;
  bool finite = true;
  while (s.Time() < shove_at + 1.0) {
    s.Step();
    const auto& st = s.Controller().Status();
    finite = finite && st.hand.allFinite() && st.suggested.allFinite() &&
             std::isfinite(s.Contact().normal_force) && s.Hand().Position().allFinite() &&
             s.World().JointPositions().allFinite() && s.World().JointVelocities().allFinite();
    if (frozen_at < 0 && st.mode == control::Mode::kFrozen) frozen_at = st.t;
  }
  ASSERT_GT(frozen_at, 0.0) << "no freeze";
  const control::FreezeEvent& e = s.Controller().Status().freeze;
  std::printf("shove at %.3f s: frozen at %.3f s by %s\n", shove_at, frozen_at,
              e.Describe().c_str());
  EXPECT_GE(frozen_at, shove_at);  // not before
  EXPECT_LE(frozen_at - shove_at, 0.010 + 1e-9);
  EXPECT_NE(e.limit, control::SafetyLimit::kNone);
  EXPECT_GT(e.value, e.threshold);
  EXPECT_EQ(s.Summarize().freezes, 1);
  EXPECT_TRUE(finite);
  EXPECT_TRUE(s.Summarize().finite);
  // and it stays frozen, holding: the hand moves little while the shove goes on
  EXPECT_EQ(s.Controller().Status().mode, control::Mode::kFrozen);
}

// Resumed under the press that pushed the frozen hand back, the robot let its hand go from
// nothing and froze again within 0.1-0.25 s (8-12 N, the wrist spun); the target set for the
// push the frozen hand bore, it plays on. The press of a person who keeps holding the hand
// still (15 N) and of one who follows the robot (8 and 10 N) after the shove's freeze.
TEST_F(SessionTest, AResumeWhilePushedDoesNotFreezeAgainAtOnce) {
  struct Case {
    bool holds_still;
    double push, seconds;  // N; s without a freeze after the resume
  };
  for (const Case c : {Case{true, 15.0, 10.0}, Case{false, 8.0, 2.0}, Case{false, 10.0, 1.5}}) {
    Session s(model_, Config("shove"));
    while (s.Time() < 22 && s.Controller().Status().mode != control::Mode::kFrozen) s.Step();
    ASSERT_EQ(s.Controller().Status().mode, control::Mode::kFrozen);
    if (c.holds_still)
      s.UserLead(s.Controller().Status().hand);
    else
      s.UserFollow();
    s.SetPartnerPush(c.push);
    for (int i = 0; i < 1000; ++i) s.Step();  // 2 s pressing the frozen hand
    s.Controller().Resume();
    const double t0 = s.Time();
    double force = 0;
    int n = 0;
    while (s.Time() < t0 + c.seconds) {
      s.Step();
      force += s.Contact().normal_force;
      ++n;
    }
    std::printf("%s at %.0f N: %s %.1f s after the resume, mean force %.1f N\n",
                c.holds_still ? "held still" : "following", c.push,
                std::string(control::ModeName(s.Controller().Status().mode)).c_str(), c.seconds,
                force / n);
    EXPECT_EQ(s.Controller().Status().freezes, 1)
        << c.push << " N: " << s.Controller().Status().freeze.Plain();
    EXPECT_EQ(s.Controller().Status().mode, control::Mode::kPlaying) << c.push;
    EXPECT_TRUE(s.Contact().in_contact) << c.push;
  }
}

TEST_F(SessionTest, APartnerThatLetsGoIsNotChasedAndTheGameResumes) {
  const SessionConfig cfg = Config("let-go");
  // let-go: the circle to 30 s, away 30-35 s, back to the hand (following) from 35 s,
  // leading again from 38 s
  Session s(model_, cfg);
  const Eigen::Vector3d f = cfg.control.Forward();
  Eigen::Vector3d at_release = Eigen::Vector3d::Zero(), held = Eigen::Vector3d::Zero();
  double lost_at = -1, resumed_at = -1, out = 0;
  int contact_late = 0, steps_late = 0;
  while (s.Time() < cfg.scenario.seconds - 1e-9) {
    s.Step();
    const auto& st = s.Controller().Status();
    const double t = st.t;
    if (std::abs(t - 30.0) < 1e-9) at_release = st.hand;
    if (t > 30.0 && t < 35.0) out = std::max(out, (st.hand - at_release).dot(f));
    if (std::abs(t - 34.9) < 1e-9) held = st.hand;
    if (lost_at < 0 && st.mode == control::Mode::kLost) lost_at = t;
    if (lost_at > 0 && resumed_at < 0 && st.mode == control::Mode::kPlaying) resumed_at = t;
    if (t > 45.0) {
      ++steps_late;
      contact_late += s.Contact().in_contact ? 1 : 0;
    }
  }
  std::printf(
      "let-go: lost at %.2f s, hand out %.3f m at most, resumed at %.2f s, contact after "
      "45 s %.3f\n",
      lost_at, out, resumed_at, static_cast<double>(contact_late) / steps_late);
  EXPECT_GT(lost_at, 30.0);
  EXPECT_LT(lost_at, 31.5);
  // not chased: the hand goes out with the retreating hand, stops and comes back to hold
  // where the game was
  EXPECT_LT(out, cfg.control.offset + 0.10);
  EXPECT_LT((held - at_release).dot(f), cfg.control.offset + 0.03);
  // the game takes up again once the partner is back on the hand (from 35 s, 1.5 s blend)
  EXPECT_GT(resumed_at, 35.0);
  EXPECT_LT(resumed_at, 40.0);
  EXPECT_EQ(s.Summarize().losses, 1);
  EXPECT_EQ(s.Summarize().freezes, 0);
  EXPECT_GT(static_cast<double>(contact_late) / steps_late, 0.98);
}

// a jerk sideways of the partner's circle (its centre jumps 6 cm within 0.3 s): the hand is
// displaced past the threshold, the knots are translated, the suggested point glides
TEST_F(SessionTest, ADisplacedHandTranslatesTheKnotsWithoutAJump) {
  SessionConfig cfg;
  cfg.scenario = scenarios::ParseScenario(R"(
seconds = 30
[[segment]]
at = 0
mode = "lead"
path = "circle"
center = [0.18, 0.28, 0.30]
radius = 0.10
period = 6.0
[[segment]]
at = 20
mode = "lead"
blend = 0.3
center = [0.18, 0.22, 0.30]
)",
                                          "jerk.toml");
  Session s(model_, cfg);
  Eigen::Vector3d prev = Eigen::Vector3d::Zero();
  double max_step = 0, max_step_at_shift = 0;
  int shifts = 0;
  while (s.Time() < 24.0) {
    s.Step();
    const auto& st = s.Controller().Status();
    if (st.t > 1.0) {
      const double step = (st.suggested - prev).norm();
      max_step = std::max(max_step, step);
      if (st.shifted) {
        ++shifts;
        max_step_at_shift = std::max(max_step_at_shift, step);
      }
    }
    prev = st.suggested;
  }
  std::printf(
      "jerk: %d translations, largest step of the suggested point %.2f mm (%.2f mm at "
      "a translation)\n",
      shifts, 1e3 * max_step, 1e3 * max_step_at_shift);
  EXPECT_GE(shifts, 1);
  // no jump: the translations are 2 cm and more, the suggested point never moves more than
  // 1.5 mm in a cycle (0.75 m/s: it follows the jerked hand, at about its speed)
  EXPECT_LT(max_step, 1.5e-3);
  EXPECT_LT(max_step_at_shift, 1e-3);
  EXPECT_EQ(s.Summarize().freezes, 0);
}

// The partner leads the torsion loop for 60 s, then follows: the hand within 2 cm (median) of
// the taught loop at about the taught speed. The follower presses
// steadily, at the scenario's 4 N and at 5.5 N: both differ from the robot's own 5 N (K x
// offset), which without the depth filter would move the pair until an arm runs out.
TEST_F(SessionTest, WhenThePartnerFollowsTheRobotCarriesTheLoopOn) {
  for (const double push : {4.0, 5.5}) {
    SessionConfig cfg = Config("lead-then-follow");
    ASSERT_EQ(cfg.scenario.stance_stiffness, 0.0);
    ASSERT_EQ(cfg.scenario.segments.at(1).mode, scenarios::PartnerMode::kFollow);
    cfg.scenario.segments.at(1).push = push;
    Session s(model_, cfg);
    std::vector<Eigen::Vector3d> taught, followed;
    while (s.Time() < 120.0 - 1e-9) {
      s.Step();
      if (!s.Controller().Status().learned) continue;  // 10 Hz
      const double t = s.Time();
      if (t >= 42.0 && t < 60.0) taught.push_back(s.Controller().Status().hand);  // 3 laps
      if (t >= 62.0) followed.push_back(s.Controller().Status().hand);
    }
    ASSERT_GT(taught.size(), 150u);
    ASSERT_GT(followed.size(), 500u);
    const std::vector<double> d = testing::SortedDistances(followed, taught);
    const double median = testing::Quantile(d, 0.5), p90 = testing::Quantile(d, 0.9);
    const double v_taught = testing::PathSpeed(taught, 0.1);
    const double v_follow = testing::PathSpeed(followed, 0.1);
    const Summary sum = s.Summarize();
    std::printf(
        "lead-then-follow, a %.1f N press: from the taught loop median %.1f cm, p90 %.1f cm; "
        "speed %.3f m/s against %.3f taught (%.0f%%); contact %.4f\n",
        push, 100 * median, 100 * p90, v_follow, v_taught, 100 * v_follow / v_taught,
        sum.contact_fraction);
    SCOPED_TRACE(push);
    EXPECT_LT(median, 0.02);
    EXPECT_GT(v_follow, 0.85 * v_taught);
    EXPECT_LT(v_follow, 1.15 * v_taught);
    EXPECT_GE(sum.contact_fraction, 0.98);
    EXPECT_EQ(sum.freezes, 0);
    EXPECT_EQ(sum.losses, 0);
  }
}

// The paper's session: the partner leads the circle and drifts it toward the left shoulder,
// then toward the right, always pressing the same: the robot follows the drift in and out
// along the normal (the partner never stops leading, so the robot never keeps the depth
// against it) with a light contact and few knot translations.
TEST_F(SessionTest, ThePaperSessionFollowsTheDriftWithFewTranslations) {
  Session s(model_, Config("paper-session"));
  while (s.Time() < 300.0 - 1e-9) s.Step();
  const Summary sum = s.Summarize();
  std::printf(
      "paper-session, 300 s: contact %.4f, force mean %.2f N, max %.2f N, %d knot "
      "translations, %d losses, %d freezes\n",
      sum.contact_fraction, sum.force_mean_n, sum.force_max_n, sum.knot_shifts, sum.losses,
      sum.freezes);
  EXPECT_GE(sum.contact_fraction, 0.98);
  EXPECT_GE(sum.force_mean_n, 1.0);
  EXPECT_LE(sum.force_mean_n, 8.0);
  EXPECT_LE(sum.knot_shifts, 10);
  EXPECT_EQ(sum.losses, 0);
  EXPECT_EQ(sum.freezes, 0);
}

TEST_F(SessionTest, TheSameSeedGivesTheSameGame) {
  auto log = [&](uint64_t seed) {
    SessionConfig cfg = Config("figure-eight");
    cfg.seed = seed;
    Session s(model_, cfg);
    std::string text;
    while (s.Time() < 8.0 - 1e-9)
      if (s.Step()) text += Session::CsvRow(s.LastRow());
    return text;
  };
  const std::string a = log(7), b = log(7), c = log(8);
  EXPECT_EQ(a.size(), b.size());
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);  // the partner's tremor comes from the seed
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 80);
}

// a scenario's partner may have a tremor of its own: none, and the seed changes nothing
TEST_F(SessionTest, TheScenariosTremorIsThePartners) {
  auto log = [&](uint64_t seed, const char* tremor) {
    SessionConfig cfg = Config("figure-eight");
    cfg.scenario = scenarios::ParseScenario(
        std::string("[partner]\ntremor = ") + tremor +
            "\n[[segment]]\nat = 0\nmode = \"lead\"\npath = \"figure-eight\"\n",
        "t.toml");
    cfg.seed = seed;
    Session s(model_, cfg);
    EXPECT_EQ(s.Config().tremor, std::stod(tremor));
    std::string text;
    while (s.Time() < 4.0 - 1e-9)
      if (s.Step()) text += Session::CsvRow(s.LastRow());
    return text;
  };
  EXPECT_TRUE(log(7, "0") == log(8, "0"));
  EXPECT_FALSE(log(7, "0.002") == log(8, "0.002"));
}

}  // namespace
}  // namespace sticky::game
