// What the learner must do on whole trajectories: the behavioural targets, with the
// paper's numbers (Table 1 defaults) and the measurements of EQUATIONS.md section 9.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "sticky/learning/evaluate.h"
#include "sticky/learning/learner.h"
#include "sticky/scenarios/paths.h"
#include "test_support.h"

namespace sticky::learning {
namespace {

using scenarios::Sample;
using scenarios::TorsionLoop;

constexpr double kRate = 10.0;
constexpr double kNoise = 0.002;  // 2 mm sensor noise

LearnerParams Improved() {
  return LearnerParams{};
}
LearnerParams Paper() {
  LearnerParams p;
  p.ApplyVariant(Variant::kPaper);
  return p;
}

std::vector<Vec3> Concat(std::vector<Vec3> a, const std::vector<Vec3>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// error one second ahead over the scored span, as a fraction of constant velocity's
struct Ratio {
  double learner, cv;
  double value() const { return learner / cv; }
};
Ratio OneSecondRatio(const LearnerParams& params, const std::vector<Vec3>& samples,
                     size_t score_from, size_t score_to = 0) {
  Learner learner(params);
  StreamOptions opt;
  opt.score_from = score_from;
  const std::vector<Vec3> scored_part(samples.begin(),
                                      score_to ? samples.begin() + score_to : samples.end());
  // score only up to score_to: stream the prefix scored, the rest unscored
  auto res = Stream(learner, scored_part, opt);
  return {res.MeanError(10), ConstantVelocityError(scored_part, 10, score_from)};
}

// the generation test of Fig. 5: distance to the loop and speed over the last half
struct GenerationStats {
  double median_m, max_m, speed_ratio;
};
GenerationStats Generation(const LearnerParams& params, uint32_t seed, double learn_s, double gen_s,
                           const TorsionLoop& loop = {}) {
  Learner learner(params);
  const auto input = Sample(loop, learn_s, kRate, kNoise, seed);
  StreamOptions opt;
  opt.horizon = 0;
  Stream(learner, input.p, opt);
  const auto gen = Generate(learner, static_cast<size_t>(gen_s * kRate));
  std::vector<double> dist;
  double path = 0.0;
  const size_t from = gen.size() / 2;
  for (size_t k = from; k < gen.size(); ++k) {
    dist.push_back(loop.DistanceTo(gen[k]));
    if (k > from) path += (gen[k] - gen[k - 1]).norm();
  }
  const double seconds = static_cast<double>(gen.size() - from - 1) / kRate;
  GenerationStats s;
  s.median_m = Quantile(dist, 0.5);
  s.max_m = *std::max_element(dist.begin(), dist.end());
  s.speed_ratio = path / seconds / loop.MeanSpeed();
  return s;
}

// after ten laps of a 3D loop with torsion, predictions 1 s ahead are at most 0.15 of
// constant velocity's error (a reference with the section 9 fixes reached 0.04-0.10)
TEST(Behaviour, LearnedLoopPredictsOneSecondAhead) {
  const TorsionLoop loop;
  for (uint32_t seed : {1u, 2u, 3u}) {
    const auto input = Sample(loop, 13 * loop.period, kRate, kNoise, seed);
    const size_t ten_laps = static_cast<size_t>(10 * loop.period * kRate);
    const Ratio r = OneSecondRatio(Improved(), input.p, ten_laps);
    std::cout << "seed " << seed << ": 1 s error " << r.learner * 100 << " cm, const-v "
              << r.cv * 100 << " cm, ratio " << r.value() << "\n";
    EXPECT_LE(r.value(), 0.15) << "seed " << seed;
    EXPECT_GT(r.cv, 0.05) << "the loop must bend enough to make constant velocity fail";
  }
}

// the same loop performed 5 cm away is predicted from the memory of the first, before its
// own prototypes have passed the delay buffer
TEST(Behaviour, LoopGeneralisesToAShiftedCopy) {
  const TorsionLoop loop;
  for (const Vec3& shift : {Vec3(0.05, 0.0, 0.0), Vec3(0.0, -0.05, 0.0), Vec3(0.0, 0.0, 0.05)}) {
    TorsionLoop shifted = loop;
    shifted.center += shift;
    const double t_end = 10 * loop.period;
    const auto learned = Sample(loop, t_end, kRate, kNoise, 7);
    const auto copy = Sample(shifted, 2 * loop.period, kRate, kNoise, 8, t_end);
    const auto all = Concat(learned.p, copy.p);
    const size_t from = learned.p.size() + 10;  // the tracker takes a few samples to re-settle
    const size_t to = learned.p.size() + 50;    // own prototypes arrive after about 5.6 s
    const Ratio r = OneSecondRatio(Improved(), all, from, to);
    std::cout << "shifted copy " << shift.transpose() << ": " << r.learner * 100
              << " cm vs const-v " << r.cv * 100 << " cm, ratio " << r.value() << "\n";
    EXPECT_LE(r.value(), 0.3) << "shift " << shift.transpose();
  }
}

// ... and the loop performed at another speed
TEST(Behaviour, LoopGeneralisesToAnotherSpeed) {
  const TorsionLoop loop;
  for (double period : {4.0, 9.0}) {
    TorsionLoop other = loop;
    other.period = period;
    const double t_end = 10 * loop.period;
    const auto learned = Sample(loop, t_end, kRate, kNoise, 11);
    // start the copy at the same phase the learned loop ended on (t_end is a whole lap)
    const auto copy = Sample(other, 2 * period, kRate, kNoise, 12);
    const auto all = Concat(learned.p, copy.p);
    const Ratio r = OneSecondRatio(Improved(), all, learned.p.size() + 10, learned.p.size() + 50);
    std::cout << "period " << period << " s: " << r.learner * 100 << " cm vs const-v " << r.cv * 100
              << " cm, ratio " << r.value() << "\n";
    EXPECT_LE(r.value(), 0.35) << "period " << period;
  }
}

// Fig. 5: feeding predictions back (learning on, g_p = 0.01) for 120 s neither diverges nor
// collapses, whatever the noise seed
TEST(Behaviour, GenerationFromMemoryRepeatsTheLoop) {
  LearnerParams p = Improved();
  p.gp = 0.01;
  for (uint32_t seed = 1; seed <= 5; ++seed) {
    const GenerationStats g = Generation(p, seed, 90.0, 120.0);
    std::cout << "seed " << seed << ": median " << g.median_m * 100 << " cm, max " << g.max_m * 100
              << " cm, speed " << g.speed_ratio * 100 << "%\n";
    EXPECT_LT(g.median_m, 0.025) << "seed " << seed;
    EXPECT_LT(g.max_m, 0.05) << "seed " << seed;
    EXPECT_NEAR(g.speed_ratio, 1.0, 0.15) << "seed " << seed;
  }
}

// every g_p of Fig. 5 keeps the loop; a larger g_p holds it at least as tightly
TEST(Behaviour, GenerationTightensWithPositionalGravity) {
  std::vector<double> medians;
  for (double gp : {0.001, 0.0025, 0.01}) {
    LearnerParams p = Improved();
    p.gp = gp;
    double sum = 0.0;
    for (uint32_t seed = 1; seed <= 3; ++seed) sum += Generation(p, seed, 90.0, 120.0).median_m;
    medians.push_back(sum / 3.0);
    std::cout << "gp " << gp << ": mean median distance " << medians.back() * 100 << " cm\n";
    EXPECT_LT(medians.back(), 0.025) << "gp " << gp;
  }
  EXPECT_LE(medians[2], medians[0] * 1.1);
}

// on motion that never repeats, memory must not make it worse than constant velocity
TEST(Behaviour, NeverRepeatingMotionIsNoWorseThanConstantVelocity) {
  for (double tempo : {1.0, 2.0, 3.0}) {
    for (uint32_t seed : {1u, 2u, 3u}) {
      scenarios::Wander w;
      w.seed = seed;
      w.tempo = tempo;
      const auto input = Sample(w, 300.0, kRate, kNoise, seed + 100);
      const Ratio r = OneSecondRatio(Improved(), input.p, input.p.size() / 2);
      std::cout << "wander tempo " << tempo << " seed " << seed << ": " << r.learner * 100
                << " cm vs const-v " << r.cv * 100 << " cm, ratio " << r.value() << "\n";
      EXPECT_LE(r.value(), 1.0) << "tempo " << tempo << " seed " << seed;
    }
  }
}

// the paper variant as written: its flaws reproduce (section 9.1: averaging a and T apart
// biases a upward, and generation runs away for every g_p)
TEST(Behaviour, PaperVariantReproducesItsFlaws) {
  const TorsionLoop loop;
  const auto input = Sample(loop, 90.0, kRate, kNoise, 1);
  Learner paper(Paper());
  StreamOptions opt;
  opt.horizon = 0;
  Stream(paper, input.p, opt);
  double a_sum = 0.0;
  size_t n = 0;
  for (uint32_t s = 0; s < paper.Memory().SlotCount(); ++s) {
    if (!paper.Memory().Alive(s)) continue;
    a_sum += paper.Memory().Get(s).proto.a;
    ++n;
  }
  ASSERT_GT(n, 20u);
  const double mean_a = a_sum / static_cast<double>(n);
  std::cout << "paper: mean stored a " << mean_a << " over " << n << " prototypes\n";
  EXPECT_GT(mean_a, 1.02) << "component averaging under noise biases a upward";
  for (double gp : {0.001, 0.0025, 0.01}) {
    LearnerParams p = Paper();
    p.gp = gp;
    const GenerationStats g = Generation(p, 1, 90.0, 120.0);
    std::cout << "paper gp " << gp << ": generation max distance " << g.max_m * 100 << " cm, speed "
              << g.speed_ratio * 100 << "%\n";
    EXPECT_TRUE(g.max_m > 0.05 || std::abs(g.speed_ratio - 1.0) > 0.15)
        << "the paper's literal method was measured to run away (gp " << gp << ")";
    EXPECT_TRUE(std::isfinite(g.max_m));
  }
  // and its predictions are clearly worse than the improved variant's on the same loop
  const size_t half = input.p.size() / 2;
  const double paper_ratio = OneSecondRatio(Paper(), input.p, half).value();
  const double improved_ratio = OneSecondRatio(Improved(), input.p, half).value();
  std::cout << "1 s ratio: paper " << paper_ratio << ", improved " << improved_ratio << "\n";
  EXPECT_GT(paper_ratio, 2.0 * improved_ratio);
}

// section 2: the paper's literal query (P'_{j-1} against outgoing velocity) applies the
// prototype one sample late; matching the incoming direction at p'_j reproduces a loop better
TEST(Behaviour, IncomingMatchReproducesALoopBetterThanTheLiteralQuery) {
  const TorsionLoop loop;
  const auto input = Sample(loop, 90.0, kRate, kNoise, 3);
  LearnerParams literal = Improved();
  literal.literal_match = true;
  const size_t half = input.p.size() / 2;
  const double r_in = OneSecondRatio(Improved(), input.p, half).value();
  const double r_lit = OneSecondRatio(literal, input.p, half).value();
  LearnerParams lit_gen = literal;
  lit_gen.gp = 0.01;
  LearnerParams in_gen = Improved();
  in_gen.gp = 0.01;
  const GenerationStats g_in = Generation(in_gen, 3, 90.0, 120.0);
  const GenerationStats g_lit = Generation(lit_gen, 3, 90.0, 120.0);
  std::cout << "incoming: ratio " << r_in << ", gen median " << g_in.median_m * 100
            << " cm; literal: ratio " << r_lit << ", gen median " << g_lit.median_m * 100
            << " cm, speed " << g_lit.speed_ratio * 100 << "%\n";
  EXPECT_LT(r_in, r_lit);
  EXPECT_LT(g_in.median_m, g_lit.median_m);
}

// each fix of section 9 is its own option: switched on alone in the paper variant, vector
// averaging (9.1) stops the a-bias runaway of the prediction
TEST(Behaviour, VectorAveragingAloneStopsTheSpeedBias) {
  const TorsionLoop loop;
  const auto input = Sample(loop, 90.0, kRate, kNoise, 5);
  LearnerParams p = Paper();
  p.vector_average = true;
  const size_t half = input.p.size() / 2;
  const double with = OneSecondRatio(p, input.p, half).value();
  const double without = OneSecondRatio(Paper(), input.p, half).value();
  std::cout << "paper 1 s ratio " << without << ", with vector averaging " << with << "\n";
  EXPECT_LT(with, 0.8 * without);
}

// real recorded motion (../shared/data): a right hand reaching to a pillow, back and forth,
// moved into the robot's workspace; the learner must beat constant velocity one second ahead
TEST(Behaviour, RealReachingMotion) {
  STICKY_REQUIRE_SHARED("dfki-hand-embodiment/recording_hand_top.csv", path);
  const auto tr =
      testing::InWorkspace(io::ReadTrajectoryCsv(path.string()), Vec3(0.18, 0.28, 0.30), kRate);
  ASSERT_GT(tr.size(), 500u);
  const size_t half = tr.size() / 2;
  const Ratio r = OneSecondRatio(Improved(), tr.p, half);
  const Ratio paper = OneSecondRatio(Paper(), tr.p, half);
  std::cout << "reaching: improved " << r.learner * 100 << " cm, paper " << paper.learner * 100
            << " cm, const-v " << r.cv * 100 << " cm\n";
  EXPECT_LT(r.value(), 0.65);  // the reference with the section 9 fixes reached 0.65
  EXPECT_LT(r.learner, paper.learner);
}

// real dance motion (CMU salsa, slowed three times) that never repeats: the reference reached
// 0.7-0.85 of constant velocity's error
TEST(Behaviour, RealDanceMotion) {
  for (const char* take :
       {"cmu-salsa/60_01_scaled_rHand_rootrel.csv", "cmu-salsa/61_02_scaled_lHand_rootrel.csv"}) {
    STICKY_REQUIRE_SHARED(take, path);
    const auto tr = testing::InWorkspace(io::ReadTrajectoryCsv(path.string()),
                                         Vec3(0.18, 0.28, 0.30), kRate, 3.0);
    ASSERT_GT(tr.size(), 400u);
    const Ratio r = OneSecondRatio(Improved(), tr.p, tr.size() / 2);
    std::cout << take << ": improved " << r.learner * 100 << " cm, const-v " << r.cv * 100
              << " cm, ratio " << r.value() << "\n";
    EXPECT_LT(r.value(), 0.85) << take;
  }
}

}  // namespace
}  // namespace sticky::learning
