// The suggested point of section 1.2: the knots are translated exactly when the hand is
// displaced past the threshold, by the displacement; the suggested point never jumps and the
// smoothing vector carries it to its new place, decaying by `decay` every cycle.
#include "sticky/control/knots.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eigen_matchers.h"

namespace sticky::control {
namespace {

using sticky::testing::IsNear;

constexpr double kDt = 0.002;

// knots along x at 0.1 m/s: (t, 0.1 t, 0, 0) for t = 0, 0.1, ..., 1
KnotPath Moving(double threshold = 0.02, double decay = 0.99) {
  KnotPath k(threshold, decay, kDt);
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i <= 10; ++i) {
    t.push_back(0.1 * i);
    p.emplace_back(0.01 * i, 0, 0);
  }
  k.SetKnots(t, p, 0.0);
  return k;
}

TEST(KnotPath, SplineIsPiecewiseLinearAndHeldBeyondItsEnds) {
  KnotPath k(0.02, 0.99, kDt);
  k.SetKnots({1.0, 2.0, 4.0},
             {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(1, 2, 0)}, 1.0);
  EXPECT_EQ(k.Spline(0.0), Eigen::Vector3d(0, 0, 0));
  EXPECT_THAT(k.Spline(1.5), IsNear(Eigen::Vector3d(0.5, 0, 0), 1e-13));
  EXPECT_THAT(k.Spline(3.0), IsNear(Eigen::Vector3d(1, 1, 0), 1e-12));
  EXPECT_EQ(k.Spline(9.0), Eigen::Vector3d(1, 2, 0));
  EXPECT_THAT(k.SplineVelocity(1.5), IsNear(Eigen::Vector3d(1, 0, 0), 1e-12));
  EXPECT_THAT(k.SplineVelocity(3.0), IsNear(Eigen::Vector3d(0, 1, 0), 1e-12));
  EXPECT_EQ(k.SplineVelocity(5.0), Eigen::Vector3d::Zero());
}

TEST(KnotPath, TranslatesExactlyWhenTheDisplacementPassesTheThreshold) {
  for (double d : {0.0199, 0.02, 0.0201, 0.05}) {
    KnotPath k = Moving();
    const double t = 0.3;
    const Eigen::Vector3d on = k.Spline(t);
    const Eigen::Vector3d dir = Eigen::Vector3d(0, 1, 1).normalized();
    const Suggestion s = k.Update(t, on + d * dir);
    EXPECT_EQ(s.shifted, d > 0.02) << d;
    EXPECT_EQ(k.Shifts(), d > 0.02 ? 1 : 0) << d;
    if (s.shifted) {
      // by the displacement: the spline now runs through the hand
      EXPECT_THAT(s.displacement, IsNear(d * dir, 1e-15));
      EXPECT_THAT(k.Spline(t), IsNear(on + d * dir, 1e-15));
      EXPECT_THAT(k.Knots().back(), IsNear(Eigen::Vector3d(0.1, 0, 0) + d * dir, 1e-15));
    }
    // and the suggested point stays where it was
    EXPECT_THAT(s.p, IsNear(on, 1e-15)) << d;
  }
}

TEST(KnotPath, TheSmoothingVectorCarriesTheSuggestionWithoutAJump) {
  const double decay = 0.99;
  KnotPath k = Moving(0.02, decay);
  double t = 0.2;
  Eigen::Vector3d prev = k.Update(t, k.Spline(t)).p;
  const Eigen::Vector3d push(0, 0.03, 0);
  int shifted_at = -1;
  for (int i = 1; i < 400; ++i) {
    t += kDt;
    // the hand is held 3 cm off the moving spline from cycle 10 on (once translated, it
    // stays on the translated spline)
    const Eigen::Vector3d hand = i < 10 ? k.Spline(t) : Eigen::Vector3d(0.1 * t, 0, 0) + push;
    const Suggestion s = k.Update(t, hand);
    if (s.shifted) {
      EXPECT_EQ(shifted_at, -1) << "translated twice";
      shifted_at = i;
    }
    // no jump: a cycle moves it by at most the spline's step plus the smoothing's decay
    const double bound = 0.1 * kDt + (1 - decay) * push.norm() + 1e-12;
    EXPECT_THAT(s.p, IsNear(prev, bound)) << i;
    prev = s.p;
  }
  EXPECT_EQ(shifted_at, 10);
  // after n cycles the smoothing vector is decay^n of the displacement
  const int n = 399 - 10;
  EXPECT_NEAR(k.Smoothing().norm(), std::pow(decay, n + 1) * push.norm(), 1e-12);
  EXPECT_THAT(prev,
              IsNear(Eigen::Vector3d(0.1 * t, 0, 0) + push, 0.03 * std::pow(decay, n) + 1e-9));
}

TEST(KnotPath, NewKnotsKeepTheSuggestionInPlace) {
  KnotPath k = Moving();
  const double t = 0.45;
  const Eigen::Vector3d before = k.Update(t, k.Spline(t)).p;
  k.SetKnots({t, t + 0.1}, {Eigen::Vector3d(0.3, 0.2, 0.1), Eigen::Vector3d(0.31, 0.2, 0.1)}, t);
  EXPECT_THAT(k.Spline(t) + k.Smoothing(), IsNear(before, 1e-15));
}

TEST(KnotPath, OutwardDisplacementsAreNotChasedUnlessAskedTo) {
  const Eigen::Vector3d f = Eigen::Vector3d::UnitZ();
  for (bool chase : {false, true}) {
    KnotPath k = Moving();
    k.SetOutward(f, chase);
    const double t = 0.3;
    // 4 cm outward (the hand running out because nobody pushes it back)
    EXPECT_EQ(k.Update(t, k.Spline(t) + 0.04 * f).shifted, chase);
    // inward and sideways count either way
    KnotPath in = Moving();
    in.SetOutward(f, chase);
    EXPECT_TRUE(in.Update(t, in.Spline(t) - 0.03 * f).shifted);
    KnotPath side = Moving();
    side.SetOutward(f, chase);
    const Suggestion s = side.Update(t, side.Spline(t) + Eigen::Vector3d(0, 0.025, 0.05));
    EXPECT_TRUE(s.shifted);
    // without chasing, only the sideways part translates
    if (!chase) {
      EXPECT_THAT(s.displacement, IsNear(Eigen::Vector3d(0, 0.025, 0), 1e-15));
    }
  }
}

// a depth that is the partner's press is no move: with normal_share 0 only the sideways part
// of a displacement counts, with 1 all of it (inward)
TEST(KnotPath, TheNormalShareOfADisplacementCountsAsGiven) {
  const Eigen::Vector3d f = Eigen::Vector3d::UnitZ();
  for (const double share : {0.0, 0.5, 1.0}) {
    KnotPath k = Moving();
    k.SetOutward(f, false);
    const double t = 0.3;
    const Suggestion s = k.Update(t, k.Spline(t) + Eigen::Vector3d(0, 0.015, -0.04), true, share);
    // 1.5 cm sideways and 4 cm inward: past the threshold unless the depth is left out
    EXPECT_EQ(s.shifted, share > 0.3) << share;
    if (s.shifted) {
      EXPECT_THAT(s.displacement, IsNear(Eigen::Vector3d(0, 0.015, -0.04 * share), 1e-15));
    }
  }
}

TEST(KnotPath, TranslateMovesTheKnotsAndTheSuggestionGlidesAfter) {
  KnotPath k = Moving();
  const double t = 0.3;
  const Eigen::Vector3d before = k.Update(t, k.Spline(t)).p;
  const Eigen::Vector3d d(0, 0, -0.02);
  const Eigen::Vector3d spline = k.Spline(t);
  k.Translate(d);
  EXPECT_THAT(k.Spline(t), IsNear(spline + d, 1e-15));
  // no jump: the smoothing vector takes the translation up, then decays
  EXPECT_THAT(k.Spline(t) + k.Smoothing(), IsNear(before, 1e-15));
  Suggestion s;
  for (int i = 0; i < 2000; ++i) s = k.Update(t, k.Spline(t), false);
  EXPECT_THAT(s.p, IsNear(k.Spline(t), 1e-6));
}

}  // namespace
}  // namespace sticky::control
