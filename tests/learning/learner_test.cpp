// The online learner (EQUATIONS.md sections 2 and 5): the buffers between a sample and memory,
// prediction by eqs 6-7 and extrapolation, degenerate input, the memory bound, determinism.
#include "sticky/learning/learner.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sticky/scenarios/paths.h"

#include "eigen_matchers.h"

namespace sticky::learning {
namespace {

using sticky::testing::IsNear;

constexpr double kPi = 3.14159265358979323846;

LearnerParams Paper() {
  LearnerParams p;
  p.ApplyVariant(Variant::kPaper);
  return p;
}

std::vector<Vec3> Loop(double seconds, double noise, uint32_t seed) {
  return scenarios::Sample(scenarios::TorsionLoop{}, seconds, 10.0, noise, seed).p;
}

bool Finite(const std::vector<Prediction>& ps) {
  for (const auto& p : ps)
    if (!p.p.allFinite() || !std::isfinite(p.d)) return false;
  return true;
}

// samples needed before the first prototype reaches memory: a prototype needs 3 samples,
// the smoothing buffer `smoothing` prototypes, and the delay buffer must overflow
int FirstStore(const LearnerParams& p) {
  return 2 + p.smoothing + p.delay;
}

struct BufferCase {
  const char* name;
  LearnerParams params;
};

class DelayBuffer : public ::testing::TestWithParam<BufferCase> {};

TEST_P(DelayBuffer, FreshTrajectoryCannotMatchItselfBeforeTheDelay) {
  const LearnerParams& params = GetParam().params;
  Learner L(params);
  const auto samples = Loop(40.0, 0.002, 3);
  const int first = FirstStore(params);
  size_t matched_later = 0;
  for (int k = 1; k <= static_cast<int>(samples.size()); ++k) {
    ASSERT_TRUE(L.Observe(samples[static_cast<size_t>(k - 1)]));
    const auto rollout = L.Predict(10);
    ASSERT_EQ(rollout.size(), 10u);
    if (k < first) {
      ASSERT_EQ(L.Memory().Size(), 0u) << "sample " << k;
      ASSERT_EQ(L.Stats().inserted + L.Stats().blended, 0u) << "sample " << k;
      for (const auto& p : rollout) ASSERT_FALSE(p.matched) << "sample " << k;
    } else if (k == first) {
      // exactly one prototype now: the smoothed one around samples 2..smoothing+1
      ASSERT_EQ(L.Memory().Size(), 1u);
      ASSERT_EQ(L.Stats().inserted, 1u);
      const auto w = SmoothingWeights(params.smoothing, params.sg_smoothing);
      Vec3 p = Vec3::Zero();
      for (int i = 0; i < params.smoothing; ++i)
        p += w[static_cast<size_t>(i)] * samples[static_cast<size_t>(i + 1)];
      EXPECT_THAT(L.Memory().Get(L.Memory().HeapTop()).proto.p, IsNear(p, 1e-6));
    } else {
      // from then on one prototype leaves the delay buffer per sample
      ASSERT_EQ(L.Stats().inserted + L.Stats().blended + L.Stats().outside,
                static_cast<uint64_t>(k - first + 1));
      for (const auto& p : rollout) matched_later += p.matched;
    }
  }
  // once memory holds the earlier laps, the loop is recognised
  EXPECT_GT(matched_later, samples.size() * 5);
  EXPECT_EQ(L.Stats().samples, samples.size());
  EXPECT_EQ(L.Stats().at_rest, 0u);
}

INSTANTIATE_TEST_SUITE_P(Buffers, DelayBuffer,
                         ::testing::Values(BufferCase{"improved", LearnerParams()},
                                           BufferCase{"paper", Paper()},
                                           BufferCase{"short",
                                                      [] {
                                                        LearnerParams p;
                                                        p.smoothing = 3;
                                                        p.delay = 10;
                                                        return p;
                                                      }()},
                                           BufferCase{"long",
                                                      [] {
                                                        LearnerParams p = Paper();
                                                        p.smoothing = 6;
                                                        p.delay = 80;
                                                        return p;
                                                      }()}),
                         [](const ::testing::TestParamInfo<BufferCase>& info) {
                           return std::string(info.param.name);
                         });

TEST(Learner, ShiftMovesTheTrajectoryNotTheMemory) {
  // with no memory yet (the delay buffer holds it all), the rollout extrapolates: shifted,
  // it is the same rollout moved
  LearnerParams params;
  Learner a(params), b(params);
  const auto samples = Loop(10.0, 0.0, 1);
  for (size_t k = 0; k < 20; ++k) {
    a.Observe(samples[k]);
    b.Observe(samples[k]);
  }
  ASSERT_EQ(a.Memory().Size(), 0u);
  const Vec3 d(0.01, -0.02, 0.03);
  b.Shift(d);
  const std::vector<Prediction> ra = a.Rollout(5), rb = b.Rollout(5);
  ASSERT_EQ(ra.size(), rb.size());
  for (size_t h = 0; h < ra.size(); ++h) EXPECT_THAT(rb[h].p, IsNear(ra[h].p + d, 1e-12)) << h;
  EXPECT_THAT(b.Start().p0, IsNear(a.Start().p0 + d, 1e-12));
  // the samples after it go on from there; a non-finite shift changes nothing
  const Learner before = b;
  b.Shift(Vec3(std::nan(""), 0, 0));
  EXPECT_TRUE(b == before);
}

TEST(Learner, GapRestartsTheBuffers) {
  // with no delay, each sample after the smoothing buffer fills stores one prototype
  LearnerParams params;
  params.delay = 0;
  Learner L(params);
  const auto samples = Loop(10.0, 0.0, 1);
  size_t k = 0;
  auto stored = [&] { return L.Stats().inserted + L.Stats().blended; };
  for (; k < 6; ++k) L.Observe(samples[k]);
  EXPECT_EQ(stored(), 0u);
  L.Observe(samples[k++]);  // sample 7 = 2 + smoothing
  EXPECT_EQ(stored(), 1u);
  L.Observe(samples[k++]);
  EXPECT_EQ(stored(), 2u);
  // a lost sample: refused and counted, and learning restarts from scratch
  EXPECT_FALSE(L.Observe(Vec3(std::nan(""), 0.3, 0.3)));
  EXPECT_EQ(L.Stats().rejected, 1u);
  for (int i = 0; i < 6; ++i) L.Observe(samples[k++]);
  EXPECT_EQ(stored(), 2u);
  L.Observe(samples[k++]);
  EXPECT_EQ(stored(), 3u);
  EXPECT_EQ(L.Stats().samples, k);
  // a hand at rest for one step empties the smoothing buffer too, and the next sample's
  // incoming step is the rest step: no prototype either
  L.Observe(samples[k - 1]);
  EXPECT_EQ(L.Stats().at_rest, 1u);
  L.Observe(samples[k++]);
  EXPECT_EQ(L.Stats().at_rest, 2u);
  for (int i = 0; i < 4; ++i) L.Observe(samples[k++]);
  EXPECT_EQ(stored(), 3u);
  L.Observe(samples[k++]);
  EXPECT_EQ(stored(), 4u);
  EXPECT_EQ(L.Stats().at_rest, 2u);
}

// degenerate motion of every kind, with non-finite samples mixed in
std::vector<Vec3> Degenerate() {
  std::vector<Vec3> s;
  const Vec3 c(0.1, 0.3, 0.4);
  for (int i = 0; i < 30; ++i) s.push_back(c);                                   // at rest
  for (int i = 0; i < 40; ++i) s.push_back(c + 0.01 * i * Vec3(1, 0, 0));        // straight
  for (int i = 0; i < 40; ++i) s.push_back(c + 0.02 * (i % 2) * Vec3(0, 1, 0));  // reversals
  for (int i = 0; i < 40; ++i) s.push_back(c + 0.015 * std::abs(i % 8 - 4) * Vec3(0, 0, 1));
  for (int i = 0; i < 20; ++i) s.push_back(c + 1e-8 * i * Vec3(1, 1, 1));             // creeping
  for (int i = 0; i < 20; ++i) s.push_back(Vec3(5.0 + 0.01 * i, 0.3, 0.4));           // outside
  for (int i = 0; i < 20; ++i) s.push_back(Vec3(0.1, -3.0, 100.0 + 0.02 * i));        // far outside
  for (int i = 0; i < 10; ++i) s.push_back(Vec3(1e5 * (i % 2 ? 1 : -1), 0.0, 0.0));   // wild jumps
  for (int i = 0; i < 6; ++i) s.push_back(Vec3(0.1, 1e200 * (i % 2 ? 1 : -1), 0.4));  // absurd
  for (int i = 0; i < 30; ++i) s.push_back(c + 0.01 * (i % 3 == 0 ? -1.0 : 1.0) * Vec3(1, 1, 0));
  for (int i = 0; i < 30; ++i)
    s.push_back(c + 0.05 * Vec3(std::cos(i), std::sin(i), 0.0));  // jumps
  // non-finite samples interleaved
  const double nan = std::numeric_limits<double>::quiet_NaN(),
               inf = std::numeric_limits<double>::infinity();
  std::vector<Vec3> out;
  for (size_t i = 0; i < s.size(); ++i) {
    out.push_back(s[i]);
    if (i % 17 == 3) out.push_back(Vec3(nan, 0.3, 0.4));
    if (i % 23 == 5) out.push_back(Vec3(0.1, inf, 0.4));
    if (i % 37 == 7) out.push_back(Vec3(0.1, 0.3, -inf));
    if (i % 41 == 0) out.push_back(Vec3(nan, nan, nan));
    if (i % 61 == 9) {  // a run of lost samples
      for (int k = 0; k < 5; ++k) out.push_back(Vec3(nan, 0, 0));
    }
  }
  return out;
}

class Variants : public ::testing::TestWithParam<bool> {
 protected:
  LearnerParams Params() const { return GetParam() ? LearnerParams() : Paper(); }
};

TEST_P(Variants, DegenerateInputNeverGivesNaN) {
  Learner L(Params());
  const auto bad = Degenerate();
  const auto loop = Loop(20.0, 0.002, 5);
  uint64_t nonfinite = 0, accepted = 0;
  // three passes with a clean loop between them, so that memory holds all of it
  for (int pass = 0; pass < 3; ++pass) {
    for (const auto* seq : {&bad, &loop}) {
      for (const Vec3& x : *seq) {
        // beyond kMaxCoordinate a sample is refused like a non-finite one
        const bool finite = x.allFinite() && x.cwiseAbs().maxCoeff() <= kMaxCoordinate;
        ASSERT_EQ(L.Observe(x), finite);
        (finite ? accepted : nonfinite) += 1;
        const Prediction next = L.PredictNext();
        ASSERT_TRUE(next.p.allFinite()) << "after " << x.transpose();
        ASSERT_TRUE(Finite(L.Predict(10))) << "after " << x.transpose();
        const TrajectoryState s = L.Start();
        ASSERT_TRUE(s.p0.allFinite() && s.p1.allFinite() && s.p2.allFinite());
      }
    }
  }
  // NaN, Inf and absurd coordinates are refused and counted; everything else is a sample
  EXPECT_EQ(L.Stats().rejected, nonfinite);
  EXPECT_EQ(L.Stats().samples, accepted);
  EXPECT_GT(L.Stats().at_rest, 50u);
  EXPECT_GT(L.Stats().outside, 20u);
  EXPECT_GT(L.Stats().inserted + L.Stats().blended, 300u);
  EXPECT_TRUE(L.Memory().CheckInvariants());
  // stored prototypes are all finite and inside the cube
  for (uint32_t s = 0; s < L.Memory().SlotCount(); ++s) {
    if (!L.Memory().Alive(s)) continue;
    const StoredPrototype sp = L.Memory().Get(s);
    ASSERT_TRUE(sp.proto.p.allFinite() && sp.proto.v.allFinite() && std::isfinite(sp.proto.a));
    ASSERT_TRUE(L.Memory().Inside(sp.proto.p));
    ASSERT_GT(sp.proto.a, 0.0);
  }
}

TEST_P(Variants, StepHandlesDegenerateStates) {
  Learner L(Params());
  for (const Vec3& x : Loop(12.0, 0.0, 1)) L.Observe(x);  // some memory
  const Vec3 c(0.18, 0.38, 0.3);
  // fewer than two points, or at rest: the prediction stays where it is
  for (int points = 0; points < 2; ++points) {
    const Prediction p = L.Step({c, c - Vec3(0.01, 0, 0), c, points});
    EXPECT_EQ(p.p, c);
    EXPECT_FALSE(p.matched);
  }
  EXPECT_EQ(L.Step({c, c, c - Vec3(0.01, 0, 0), 3}).p, c);
  // a straight line at constant speed extrapolates along itself; a reversal turns back
  const Vec3 d(0.005, 0.004, -0.003);
  const Prediction line = L.Step({Vec3(5, 5, 5), Vec3(5, 5, 5) - d, Vec3(5, 5, 5) - 2 * d, 3});
  EXPECT_FALSE(line.matched);
  EXPECT_THAT(line.p, IsNear(Vec3(5, 5, 5) + d, 1e-12));
  const Prediction back = L.Step({Vec3(5, 5, 5), Vec3(5, 5, 5) - d, Vec3(5, 5, 5), 3});
  EXPECT_TRUE(back.p.allFinite());
  EXPECT_THAT(back.p, IsNear(Vec3(5, 5, 5) - d, 1e-12));  // reversed again by the half turn
  // no prediction before the first sample
  Learner fresh(Params());
  EXPECT_TRUE(fresh.Predict(10).empty());
  EXPECT_EQ(fresh.PredictNext().p, Vec3::Zero());
  EXPECT_TRUE(L.Predict(0).empty());
}

TEST_P(Variants, ExtrapolationFollowsACircle) {
  // empty memory: the trajectory's own last prototype bends the path; on a circle of constant
  // speed that is exactly the next point, and repeated extrapolation stays on the circle
  Learner L(Params());
  const double r = 0.1, w = 2 * kPi / 60;
  const Vec3 c(0.1, 0.3, 0.4), e1 = Vec3(1, 1, 0).normalized();
  const Vec3 e2 = 0.6 * Vec3(-1, 1, 0).normalized() + 0.8 * Vec3::UnitZ();
  auto at = [&](int k) { return c + r * (std::cos(w * k) * e1 + std::sin(w * k) * e2); };
  TrajectoryState s{at(2), at(1), at(0), 3};
  for (int k = 3; k < 200; ++k) {
    const Prediction p = L.Step(s);
    ASSERT_FALSE(p.matched);
    ASSERT_THAT(p.p, IsNear(at(k), 1e-11)) << k;
    s = {p.p, s.p0, s.p1, 3};
  }
  // with two points only, constant velocity
  const Prediction two = L.Step({at(1), at(0), Vec3::Zero(), 2});
  EXPECT_THAT(two.p, IsNear(2 * at(1) - at(0), 1e-15));
}

// eqs 6-7 as written: the paper variant, and the improved one without its damping terms and
// arbiter (the bend scaling of 9.4 stays on there, and speeds 1.4 times the learned one reach
// its cap)
TEST(Learner, MatchedStepFollowsEqs6And7) {
  LearnerParams plain;
  plain.gd = 0.0;
  plain.gs = 0.0;
  plain.arbiter = false;
  for (const LearnerParams& params : {Paper(), plain}) {
    SCOPED_TRACE(params.bend_scale ? "improved, undamped" : "paper");
    Learner L(params);
    for (const Vec3& x : Loop(30.0, 0.002, 7)) L.Observe(x);
    ASSERT_GT(L.Memory().Size(), 25u);
    // states near the loop at several speeds
    const auto loop = Loop(12.0, 0.0, 1);
    size_t matched = 0;
    for (size_t k = 2; k < loop.size(); ++k) {
      for (const double speed : {0.7, 1.0, 1.4, 2.0}) {
        const Vec3 p0 = loop[k] + Vec3(0.004, -0.003, 0.002);
        const TrajectoryState s{p0, p0 - speed * (loop[k] - loop[k - 1]),
                                p0 - speed * (loop[k] - loop[k - 2]), 3};
        const Prediction got = L.Step(s);
        if (!got.matched) continue;
        ++matched;
        const Prototype P = L.Memory().Get(got.slot).proto;
        const Vec3 step = s.p0 - s.p1;
        const Vec3 u = step.normalized();
        const double vi = P.v.norm();
        const double s_j = (1 - params.gv) * P.a * step.norm() + params.gv * vi;  // eq 7
        // 9.4: the bend scaled by s_j / |v_i|, at most bend_scale_max
        const Quat T =
            params.bend_scale ? ScaleRotation(P.T, std::min(params.bend_scale_max, s_j / vi)) : P.T;
        const Vec3 expect = s.p0 + s_j * (T * u) + params.gp * (P.p - s.p0);  // eq 6
        ASSERT_THAT(got.p, IsNear(expect, 1e-12)) << k << " at speed " << speed;
        ASSERT_LE(got.d, 1.0f);
        // the match is the memory's best prototype for (p'_j, direction of p'_j - p'_{j-1})
        const SearchResult r = L.Memory().BruteForce(s.p0, u, Bounds::kPredict);
        ASSERT_EQ(r.slot, got.slot);
        ASSERT_EQ(r.d, got.d);
      }
    }
    EXPECT_GT(matched, 2 * loop.size());
  }
}

TEST_P(Variants, LearnedLoopIsPredicted) {
  const bool improved = GetParam();
  Learner L(Params());
  const auto samples = Loop(60.0, 0.002, 9);
  const size_t test_from = 360;  // the last 24 s, after six laps of 6 s
  double err1 = 0, cv1 = 0, err10 = 0, cv10 = 0;
  size_t matched = 0, n = 0;
  for (size_t k = 0; k + 10 < samples.size(); ++k) {
    L.Observe(samples[k]);
    if (k < test_from) continue;
    const auto p = L.Predict(10);
    ASSERT_TRUE(Finite(p));
    matched += p[0].matched;
    // against constant-velocity extrapolation of the noisy samples, 1 and 10 samples ahead
    const Vec3 step = samples[k] - samples[k - 1];
    err1 += (p[0].p - samples[k + 1]).norm();
    cv1 += (samples[k] + step - samples[k + 1]).norm();
    err10 += (p[9].p - samples[k + 10]).norm();
    cv10 += (samples[k] + 10 * step - samples[k + 10]).norm();
    ++n;
  }
  // (nearly) every step of a repeated loop finds a stored prototype
  EXPECT_GT(matched, 0.97 * n);
  EXPECT_GT(L.Stats().blended, L.Stats().inserted);  // laps merge into the first lap's prototypes
  if (improved) {
    // measured: 0.54 one sample ahead, 0.11 one second ahead (EQUATIONS.md 9: 0.04-0.10)
    EXPECT_LT(err1, 0.7 * cv1) << err1 / n << " m vs " << cv1 / n << " m";
    EXPECT_LT(err10, 0.2 * cv10) << err10 / n << " m vs " << cv10 / n << " m";
  } else {
    // the paper's method starts each rollout from the raw noisy step, which memory never
    // corrects: about constant velocity (measured 1.04 and 0.93)
    EXPECT_LT(err1, 1.2 * cv1) << err1 / n << " m vs " << cv1 / n << " m";
    EXPECT_LT(err10, 1.05 * cv10) << err10 / n << " m vs " << cv10 / n << " m";
  }
}

INSTANTIATE_TEST_SUITE_P(Learner, Variants, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return std::string(info.param ? "improved" : "paper");
                         });

TEST(Learner, VariantsPredictDifferently) {
  Learner a(Paper()), b{LearnerParams()};
  size_t differ = 0;
  for (const Vec3& x : Loop(20.0, 0.002, 11)) {
    a.Observe(x);
    b.Observe(x);
    differ += a.PredictNext().p != b.PredictNext().p;
  }
  EXPECT_GT(differ, 150u);
}

TEST(Learner, MemoryStaysWithinASmallBound) {
  LearnerParams params;
  params.max_prototypes = 50;
  Learner L(params);
  const auto samples = scenarios::Sample(scenarios::Wander{}, 300.0, 10.0, 0.002, 4).p;
  size_t largest = 0;
  for (const Vec3& x : samples) {
    L.Observe(x);
    ASSERT_LE(L.Memory().Size(), 50u);
    largest = std::max(largest, L.Memory().Size());
  }
  EXPECT_EQ(largest, 50u);
  EXPECT_GT(L.Memory().Deletions(), 500u);
  EXPECT_EQ(L.Stats().inserted, L.Memory().Size() + L.Memory().Deletions());
  EXPECT_TRUE(L.Memory().CheckInvariants());
}

TEST(Learner, IsDeterministic) {
  std::vector<Vec3> input = scenarios::Sample(scenarios::Wander{}, 60.0, 10.0, 0.002, 2).p;
  const auto loop = Loop(30.0, 0.002, 3);
  input.insert(input.end(), loop.begin(), loop.end());
  input.insert(input.begin() + 300, Vec3(std::nan(""), 0, 0));
  LearnerParams params;
  params.max_prototypes = 200;  // deletions too
  Learner a(params), b(params);
  std::vector<Prediction> first;
  for (size_t k = 0; k < input.size(); ++k) {
    a.Observe(input[k]);
    b.Observe(input[k]);
    const auto pa = a.Predict(10), pb = b.Predict(10);
    ASSERT_EQ(pa.size(), pb.size());
    for (size_t h = 0; h < pa.size(); ++h) {
      // bit-identical
      ASSERT_EQ(pa[h].p, pb[h].p) << k << " " << h;
      ASSERT_EQ(pa[h].matched, pb[h].matched);
      ASSERT_EQ(pa[h].slot, pb[h].slot);
      ASSERT_EQ(pa[h].d, pb[h].d);
    }
    ASSERT_TRUE(a == b) << k;
  }
  EXPECT_GT(a.Memory().Deletions(), 0u);
  // a copy made mid-stream continues in step; a different input parts them
  Learner c = a;
  EXPECT_TRUE(c == a);
  for (size_t k = 0; k < 50; ++k) {
    a.Observe(loop[k]);
    c.Observe(loop[k]);
    ASSERT_EQ(a.PredictNext().p, c.PredictNext().p);
  }
  EXPECT_TRUE(a == c);
  c.Observe(loop[50]);
  EXPECT_FALSE(a == c);
  a.Observe(loop[50] + Vec3(1e-9, 0, 0));
  EXPECT_FALSE(a == c);
}

// the const rollout (for drawing the path ahead) gives what Predict gives and changes nothing:
// not the search counters, not the cached prediction; with and without a cached first step
TEST_P(Variants, RolloutIsPredictWithoutTheSideEffects) {
  Learner L(Params());
  EXPECT_TRUE(L.Rollout(10).empty());
  const auto loop = Loop(40.0, 0.002, 5);
  int compared = 0, matched = 0, counted = 0;
  for (size_t k = 0; k < loop.size(); ++k) {
    L.Observe(loop[k]);
    if (k % 7 == 3) L.PredictNext();  // sometimes a cached first step
    if (k % 5 != 0) continue;
    const Learner before = L;
    const std::vector<Prediction> r = L.Rollout(20);
    ASSERT_TRUE(L == before) << k;
    Learner copy = L;
    const std::vector<Prediction> p = copy.Predict(20);
    ASSERT_EQ(r.size(), 20u);
    ASSERT_EQ(r, p) << k;
    ++compared;
    matched += r.back().matched ? 1 : 0;
    // Predict itself does count its searches (so the comparison above means something)
    counted += copy.Stats().searches > L.Stats().searches ? 1 : 0;
  }
  EXPECT_GT(compared, 50);
  EXPECT_GT(matched, 0);  // memory was used along the rollouts
  EXPECT_GT(counted, 0);
  EXPECT_TRUE(L.Rollout(0).empty());
}

TEST(Learner, SetParamsRefusesStructuralChanges) {
  Learner L{LearnerParams()};
  const auto samples = Loop(20.0, 0.002, 13);
  for (const Vec3& x : samples) L.Observe(x);
  const Learner before = L;
  for (const char* name :
       {"voxel", "grid", "center_x", "center_y", "center_z", "mp", "ma", "mp_merge", "ma_merge",
        "smoothing", "delay", "max_prototypes", "literal_match"}) {
    LearnerParams p = L.Params();
    const std::string old = p.Get(name);
    p.Set(name, name == std::string("literal_match") ? "1"
                : name == std::string("grid")        ? "40"
                : name == std::string("smoothing") || name == std::string("delay") ||
                        name == std::string("max_prototypes")
                    ? "7"
                    : "0.1");
    ASSERT_NE(p.Get(name), old) << name;
    try {
      L.SetParams(p);
      ADD_FAILURE() << name << " changed on a running learner";
    } catch (const ParamError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    EXPECT_TRUE(L == before) << name;
  }
  // an out-of-range value is refused too
  LearnerParams bad = L.Params();
  bad.gp = -1;
  EXPECT_THROW(L.SetParams(bad), ParamError);
  EXPECT_TRUE(L == before);
  // g_p can change: the next matched step pulls toward the stored position with the new g_p
  const Prediction p0 = L.PredictNext();
  ASSERT_TRUE(p0.matched);
  LearnerParams p = L.Params();
  p.gp = 0.01;
  p.tracker_alpha = 0.3;
  L.SetParams(p);
  EXPECT_EQ(L.Params().gp, 0.01);
  EXPECT_EQ(L.Params().tracker_alpha, 0.3);
  const Prediction p1 = L.PredictNext();
  ASSERT_TRUE(p1.matched);
  ASSERT_EQ(p1.slot, p0.slot);
  // eq 6: the difference is (g_p' - g_p)(p_i - p'_j)
  const Vec3 pull = L.Memory().Get(p0.slot).proto.p - L.Start().p0;
  EXPECT_THAT(p1.p - p0.p, IsNear((0.01 - 0.0025) * pull, 1e-12));
  EXPECT_GT(pull.norm(), 1e-4);
  // the time bound can change too
  p.search_budget = 8;
  L.SetParams(p);
  const uint64_t cut = L.Stats().cut;
  L.Observe(samples[0]);
  L.PredictNext();
  EXPECT_GT(L.Stats().cut, cut);
}

TEST(Learner, ConstructorValidates) {
  LearnerParams p;
  p.delay = -1;
  EXPECT_THROW(Learner{p}, ParamError);
  p = LearnerParams();
  p.max_prototypes = 0;
  EXPECT_THROW(Learner{p}, ParamError);
}

}  // namespace
}  // namespace sticky::learning

namespace sticky::learning {
namespace {

// found while writing these tests: an infinite sample must give no prototype
TEST(LearnerRegression, MakePrototypeWithInfiniteSampleGivesNothing) {
  const double inf = std::numeric_limits<double>::infinity();
  const Vec3 p0(0.1, 0.2, 0.3), p1(0.11, 0.2, 0.3);
  EXPECT_FALSE(MakePrototype(p0, p1, Vec3(inf, 0.2, 0.3)));
  EXPECT_FALSE(MakePrototype(Vec3(-inf, 0.2, 0.3), p0, p1));
}

// a finite but absurd sample (its squared length overflows) is refused and poisons nothing
TEST(LearnerRegression, AbsurdSampleIsRefusedAndPoisonsNothing) {
  Learner L{LearnerParams()};
  const auto loop = scenarios::Sample(scenarios::TorsionLoop{}, 10.0, 10.0, 0.002, 1).p;
  for (const Vec3& x : loop) L.Observe(x);
  EXPECT_FALSE(L.Observe(Vec3(1e200, 0.4, 0.6)));
  EXPECT_EQ(L.Stats().rejected, 1u);
  for (const Vec3& x : loop) L.Observe(x);
  EXPECT_TRUE(L.PredictNext().p.allFinite());
  EXPECT_TRUE(L.Start().p0.allFinite());
  EXPECT_NO_THROW(Learner::Deserialize(L.Serialize()));
}

// the cached one-step prediction is state: a loaded copy searches exactly when the original does
TEST(LearnerRegression, EqualLearnersStayEqualAfterLoadWithACachedPrediction) {
  Learner L{LearnerParams()};
  const auto loop = scenarios::Sample(scenarios::TorsionLoop{}, 20.0, 10.0, 0.002, 1).p;
  for (const Vec3& x : loop) L.Observe(x);
  L.PredictNext();  // caches
  Learner M = Learner::Deserialize(L.Serialize());
  ASSERT_TRUE(M == L);
  for (int k = 0; k < 5; ++k) {
    L.Observe(loop[static_cast<size_t>(k)]);
    M.Observe(loop[static_cast<size_t>(k)]);
    EXPECT_TRUE(M == L);
    EXPECT_EQ(M.Stats().searches, L.Stats().searches);
  }
}

// a flat circle of 10 cm about (0, 0.4, 0.6) in the x-y plane, a lap every 6 s at 10 Hz
std::vector<Vec3> FlatCircle(int samples, const Vec3& centre = Vec3(0.0, 0.4, 0.6)) {
  std::vector<Vec3> out;
  for (int k = 0; k < samples; ++k) {
    const double a = 2.0 * kPi * k / 60.0;
    out.push_back(centre + 0.1 * Vec3(std::cos(a), std::sin(a), 0.0));
  }
  return out;
}

TEST(Learner, AFullMemoryMovesToTheLoopPlayedNow) {
  // a bound of 30 (a circle takes 20): 3 minutes of one circle, then 3 minutes of the same
  // circle 8 cm to the side. With eq 14 alone the first circle's prototypes, blended dozens
  // of times, stay 28 minutes past their last blend and the new circle churns through what
  // is left; with the cap (10 x 30 samples past the last blend) the memory moves to the
  // circle played now
  auto run = [](double cap) {
    LearnerParams p;
    p.max_prototypes = 30;
    p.retention_cap = cap;
    Learner L(p);
    for (const Vec3& x : FlatCircle(1800)) L.Observe(x);
    const Vec3 moved(0.08, 0.4, 0.6);
    for (const Vec3& x : FlatCircle(1800, moved)) L.Observe(x);
    // the prototypes within 2 cm of the new circle's rim
    int near_new = 0;
    for (uint32_t s = 0; s < L.Memory().SlotCount(); ++s) {
      if (!L.Memory().Alive(s)) continue;
      const Vec3 q = L.Memory().Get(s).proto.p - moved;
      if (std::abs(std::hypot(q.x(), q.y()) - 0.1) < 0.02 && std::abs(q.z()) < 0.02) ++near_new;
    }
    return near_new;
  };
  // alone, the circle takes 20
  const int paper = run(0.0), capped = run(10.0);
  std::printf("prototypes on the circle played now: eq 14 alone %d, capped %d of 30\n", paper,
              capped);
  EXPECT_GE(capped, 19);
  EXPECT_LE(paper, 14);
  EXPECT_EQ(Paper().retention_cap, 0.0);
  EXPECT_EQ(LearnerParams{}.retention_cap, 10.0);
}

}  // namespace
}  // namespace sticky::learning
