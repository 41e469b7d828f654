// Prototypes (EQUATIONS.md section 1), their averages (section 5), the smoothing weights and
// the bend scaling of section 9.4.
#include "sticky/learning/prototype.h"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eigen_matchers.h"

namespace sticky::learning {
namespace {

using sticky::testing::IsNear;

constexpr double kPi = 3.14159265358979323846;

Vec3 RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (;;) {
    const Vec3 v(n(rng), n(rng), n(rng));
    if (v.norm() > 1e-3) return v.normalized();
  }
}

// a step of random direction and a length spread over four decades (0.1 mm to 1 m)
Vec3 RandomStep(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> e(-4.0, 0.0);
  return std::pow(10.0, e(rng)) * RandomUnit(rng);
}

// the rotation angle of a unit quaternion, in [0, pi]
double AngleOf(const Quat& q) {
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

TEST(MakePrototype, RebuildsOutgoingVelocityOnRandomTriples) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-1.0, 1.0);
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p0(pos(rng), pos(rng), pos(rng));
    const Vec3 p1 = p0 + RandomStep(rng);
    const Vec3 p2 = p1 + RandomStep(rng);
    const auto P = MakePrototype(p0, p1, p2);
    ASSERT_TRUE(P.has_value()) << i;
    const Vec3 v_in = p1 - p0, v_out = p2 - p1;
    // eqs 1-5: p_i, v_i, a_i = |v_i| / |v_{i-1}|, T_i unit
    EXPECT_EQ(P->p, p1);
    EXPECT_EQ(P->v, v_out);
    EXPECT_NEAR(P->a, v_out.norm() / v_in.norm(), 1e-12 * P->a);
    EXPECT_NEAR(P->T.norm(), 1.0, 1e-14);
    // v_i = a_i T_i v_{i-1}, and the incoming velocity comes back from the stored values
    const Vec3 rebuilt = P->a * (P->T * v_in);
    ASSERT_THAT(rebuilt, IsNear(v_out, 1e-12 * v_out.norm())) << i;
    ASSERT_THAT(P->VIn(), IsNear(v_in, 1e-12 * v_in.norm())) << i;
    // the turn is about v_{i-1} x v_i by the angle between them (no twist about either)
    const double phi = std::acos(std::clamp(v_in.normalized().dot(v_out.normalized()), -1.0, 1.0));
    ASSERT_NEAR(AngleOf(P->T), phi, 1e-7) << i;
    if (phi > 1e-3 && phi < kPi - 1e-3) {
      const Vec3 n = v_in.cross(v_out).normalized();
      ASSERT_NEAR(P->T.vec().normalized().dot(n), 1.0, 1e-9) << i;
    }
  }
}

TEST(MakePrototype, ParallelStepsGiveTheIdentity) {
  std::mt19937_64 rng(12);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 u = RandomUnit(rng);
    const Vec3 p0(0.1, 0.2, 0.3);
    const Vec3 p1 = p0 + 0.018 * u;
    const Vec3 p2 = p1 + 0.036 * u;  // same direction, twice as fast
    const auto P = MakePrototype(p0, p1, p2);
    ASSERT_TRUE(P.has_value());
    EXPECT_NEAR(P->a, 2.0, 1e-12);
    EXPECT_LT(P->T.angularDistance(Quat::Identity()), 1e-7);
    EXPECT_THAT(P->a * (P->T * (p1 - p0)), IsNear(p2 - p1, 1e-12));
  }
}

TEST(MakePrototype, AntiParallelStepsGiveAHalfTurnAboutAnOrthogonalAxis) {
  std::mt19937_64 rng(13);
  std::vector<Vec3> dirs = {Vec3::UnitX(),
                            Vec3::UnitY(),
                            Vec3::UnitZ(),
                            -Vec3::UnitX(),
                            Vec3(1, 1, 1).normalized(),
                            Vec3(1, -1, 0).normalized()};
  for (int i = 0; i < 1000; ++i) dirs.push_back(RandomUnit(rng));
  for (const Vec3& u : dirs) {
    const Vec3 p0(0.0, 0.4, 0.6);
    const Vec3 p1 = p0 + 0.02 * u;
    const Vec3 p2 = p1 - 0.01 * u;  // a reversal at half the speed
    const auto P = MakePrototype(p0, p1, p2);
    ASSERT_TRUE(P.has_value());
    EXPECT_NEAR(P->a, 0.5, 1e-12);
    EXPECT_NEAR(AngleOf(P->T), kPi, 1e-7);
    EXPECT_NEAR(P->T.norm(), 1.0, 1e-14);
    // the axis of a half turn is the vector part; it must be orthogonal to v
    EXPECT_NEAR(P->T.vec().normalized().dot(u), 0.0, 1e-12);
    EXPECT_THAT(P->a * (P->T * (p1 - p0)), IsNear(p2 - p1, 1e-12 * 0.01));
    EXPECT_THAT(P->VIn(), IsNear(p1 - p0, 1e-12 * 0.02));
  }
}

TEST(MakePrototype, RestAndNonFiniteInputGiveNothing) {
  const Vec3 p0(0.1, 0.2, 0.3), u = Vec3(1, 2, 2) / 3.0;
  // a step below kMinStep on either side: the hand is at rest
  EXPECT_FALSE(MakePrototype(p0, p0, p0 + 0.01 * u));
  EXPECT_FALSE(MakePrototype(p0, p0 + 0.01 * u, p0 + 0.01 * u));
  EXPECT_FALSE(MakePrototype(p0, p0 + 0.9 * kMinStep * u, p0 + 0.01 * u));
  EXPECT_FALSE(MakePrototype(p0, p0 + 0.01 * u, p0 + (0.01 + 0.9 * kMinStep) * u));
  // just above the threshold there is a prototype
  EXPECT_TRUE(MakePrototype(p0, p0 + 1.1 * kMinStep * u, p0 + 2.2 * kMinStep * u));
  // NaN in any sample, in any coordinate
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int which = 0; which < 3; ++which)
    for (int k = 0; k < 3; ++k) {
      Vec3 p[3] = {p0, p0 + 0.01 * u, p0 + 0.02 * u};
      p[which][k] = nan;
      EXPECT_FALSE(MakePrototype(p[0], p[1], p[2])) << which << " " << k;
    }
}

TEST(FromVelocities, MatchesMakePrototype) {
  std::mt19937_64 rng(14);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p0(0.1, 0.2, 0.3), p1 = p0 + RandomStep(rng), p2 = p1 + RandomStep(rng);
    const auto A = MakePrototype(p0, p1, p2);
    const auto B = FromVelocities(p1, p1 - p0, p2 - p1);
    ASSERT_TRUE(A && B);
    EXPECT_EQ(*A, *B);
  }
  EXPECT_FALSE(FromVelocities(Vec3::Zero(), Vec3::Zero(), Vec3::UnitX()));
  EXPECT_FALSE(FromVelocities(Vec3::Constant(std::numeric_limits<double>::quiet_NaN()),
                              Vec3::UnitX(), Vec3::UnitX()));
}

// a random prototype: a random triple of samples
Prototype RandomPrototype(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> pos(-0.5, 0.5), len(0.005, 0.03);
  const Vec3 p0(pos(rng), pos(rng), pos(rng));
  const Vec3 p1 = p0 + len(rng) * RandomUnit(rng);
  const Vec3 p2 = p1 + len(rng) * RandomUnit(rng);
  return *MakePrototype(p0, p1, p2);
}

std::vector<double> RandomWeights(std::mt19937_64& rng, size_t n) {
  std::uniform_real_distribution<double> u(0.05, 1.0);
  std::vector<double> w(n);
  double sum = 0;
  for (auto& x : w) sum += (x = u(rng));
  for (auto& x : w) x /= sum;
  return w;
}

TEST(AveragePrototypes, VectorAverageKeepsVelocityRelation) {
  std::mt19937_64 rng(21);
  for (int i = 0; i < 2000; ++i) {
    const size_t n = 1 + i % 6;
    std::vector<Prototype> ps;
    for (size_t k = 0; k < n; ++k) ps.push_back(RandomPrototype(rng));
    const auto w = RandomWeights(rng, n);
    // nearly parallel inputs (a smoothing buffer along a path) as well as arbitrary ones
    if (i % 2) {
      const Vec3 d = RandomUnit(rng);
      for (auto& P : ps)
        P = *FromVelocities(P.p, 0.02 * d + 0.002 * RandomUnit(rng),
                            0.02 * d + 0.002 * RandomUnit(rng));
    }
    Vec3 p = Vec3::Zero(), v_in = Vec3::Zero(), v_out = Vec3::Zero();
    for (size_t k = 0; k < n; ++k) {
      p += w[k] * ps[k].p;
      v_in += w[k] * ps[k].VIn();
      v_out += w[k] * ps[k].v;
    }
    const auto A = AveragePrototypes(ps, w, true);
    if (v_in.norm() < kMinStep || v_out.norm() < kMinStep) {
      EXPECT_FALSE(A);
      continue;
    }
    ASSERT_TRUE(A.has_value()) << i;
    EXPECT_THAT(A->p, IsNear(p, 1e-15));
    EXPECT_THAT(A->v, IsNear(v_out, 1e-15));
    // v = a T v_in holds for the average
    ASSERT_THAT(A->a * (A->T * v_in), IsNear(A->v, 1e-12 * A->v.norm())) << i;
    ASSERT_THAT(A->VIn(), IsNear(v_in, 1e-12 * v_in.norm())) << i;
    EXPECT_NEAR(A->a, v_out.norm() / v_in.norm(), 1e-12 * A->a);
  }
}

TEST(AveragePrototypes, ComponentAverageIsThePapers) {
  std::mt19937_64 rng(22);
  for (int i = 0; i < 500; ++i) {
    std::vector<Prototype> ps = {RandomPrototype(rng), RandomPrototype(rng), RandomPrototype(rng)};
    const auto w = RandomWeights(rng, ps.size());
    // q and -q are one rotation: the sign of an input must not matter
    std::vector<Prototype> flipped = ps;
    flipped[1].T.coeffs() = -flipped[1].T.coeffs();
    const auto A = AveragePrototypes(ps, w, false);
    const auto B = AveragePrototypes(flipped, w, false);
    ASSERT_TRUE(A && B);
    Vec3 p = Vec3::Zero(), v = Vec3::Zero();
    double a = 0.0;
    for (size_t k = 0; k < ps.size(); ++k) {
      p += w[k] * ps[k].p;
      v += w[k] * ps[k].v;
      a += w[k] * ps[k].a;
    }
    EXPECT_THAT(A->p, IsNear(p, 1e-15));
    EXPECT_THAT(A->v, IsNear(v, 1e-15));
    EXPECT_NEAR(A->a, a, 1e-14);
    EXPECT_NEAR(A->T.norm(), 1.0, 1e-14);
    EXPECT_LT(A->T.angularDistance(B->T), 1e-12);
    // the average of one rotation with itself is that rotation
    const std::vector<Prototype> same = {ps[0], ps[0]};
    const double half[2] = {0.5, 0.5};
    const auto C = AveragePrototypes(same, half, false);
    ASSERT_TRUE(C);
    EXPECT_LT(C->T.angularDistance(ps[0].T), 1e-12);
  }
  // weights and prototypes must pair up
  std::vector<Prototype> two = {RandomPrototype(rng), RandomPrototype(rng)};
  const double one[1] = {1.0};
  EXPECT_FALSE(AveragePrototypes(two, one, true));
  EXPECT_FALSE(AveragePrototypes(two, one, false));
  EXPECT_FALSE(AveragePrototypes({}, {}, true));
}

// 2 mm sensor noise on 1.8 cm steps along a straight line (true a = 1), averaged over a
// uniform five-entry smoothing buffer as in the paper (EQUATIONS.md section 5)
TEST(AveragePrototypes, ComponentAverageBiasesSpeedRatioUpward) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Vec3 dir = Vec3(1, 2, -2) / 3.0;
  const int count = 40000;
  std::vector<Vec3> samples;
  for (int k = 0; k < count; ++k)
    samples.push_back(Vec3(0, 0.4, 0.6) + 0.018 * k * dir +
                      Vec3(noise(rng), noise(rng), noise(rng)));
  std::vector<Prototype> protos;
  for (int k = 1; k + 1 < count; ++k) {
    const auto P = MakePrototype(samples[k - 1], samples[k], samples[k + 1]);
    ASSERT_TRUE(P);
    protos.push_back(*P);
  }
  const auto w = SmoothingWeights(5, false);
  double sum_vec = 0, sum_comp = 0, sum_raw = 0;
  size_t n = 0;
  for (size_t k = 0; k + 5 <= protos.size(); k += 5) {
    const std::span<const Prototype> window(protos.data() + k, 5);
    const auto V = AveragePrototypes(window, w, true);
    const auto C = AveragePrototypes(window, w, false);
    ASSERT_TRUE(V && C);
    sum_vec += V->a;
    sum_comp += C->a;
    sum_raw += protos[k].a;
    ++n;
  }
  const double mean_vec = sum_vec / n, mean_comp = sum_comp / n, mean_raw = sum_raw / n;
  // the raw and the separately averaged ratios are biased upward (section 5: 1.03 to 1.09)
  EXPECT_GT(mean_raw, 1.02);
  EXPECT_GT(mean_comp, 1.02);
  EXPECT_LT(mean_comp, 1.10);
  EXPECT_GT(mean_comp, mean_vec + 0.02);
  // averaging the velocities first leaves it unbiased
  EXPECT_NEAR(mean_vec, 1.0, 0.005);
}

TEST(SmoothingWeights, UniformWeightsSumToOne) {
  for (int n = 1; n <= 12; ++n) {
    const auto w = SmoothingWeights(n, false);
    ASSERT_EQ(w.size(), static_cast<size_t>(n));
    double sum = 0;
    for (double x : w) {
      EXPECT_DOUBLE_EQ(x, 1.0 / n);
      sum += x;
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
  }
}

TEST(SmoothingWeights, QuadraticFiveIsSavitzkyGolay) {
  const auto w = SmoothingWeights(5, true);
  const double expect[5] = {-3.0 / 35, 12.0 / 35, 17.0 / 35, 12.0 / 35, -3.0 / 35};
  ASSERT_EQ(w.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(w[static_cast<size_t>(k)], expect[k], 1e-14) << k;
  // too few points for a smoothing quadratic: uniform
  for (int n = 1; n <= 3; ++n) EXPECT_EQ(SmoothingWeights(n, true), SmoothingWeights(n, false));
}

TEST(SmoothingWeights, QuadraticReproducesQuadratics) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> c(-2.0, 2.0);
  for (int n = 4; n <= 16; ++n) {
    const auto w = SmoothingWeights(n, true);
    ASSERT_EQ(w.size(), static_cast<size_t>(n));
    double sum = 0;
    for (double x : w) sum += x;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    for (int trial = 0; trial < 20; ++trial) {
      const double c0 = c(rng), c1 = c(rng), c2 = c(rng), t0 = c(rng);
      auto f = [&](double t) { return c0 + c1 * t + c2 * t * t; };
      double smoothed = 0;
      for (int k = 0; k < n; ++k) smoothed += w[static_cast<size_t>(k)] * f(t0 + k);
      // the value at the window's centre
      EXPECT_NEAR(smoothed, f(t0 + (n - 1) / 2.0), 1e-10) << n;
    }
  }
}

TEST(SmoothingWeights, QuadraticKeepsCircleRadiusWhereUniformShrinksIt) {
  // five consecutive points of a 10 cm circle sampled 60 times per lap (the paper's loop)
  const double r = 0.1, step = 2 * kPi / 60;
  auto radius = [&](const std::vector<double>& w) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    for (size_t k = 0; k < w.size(); ++k) {
      const double t = (static_cast<double>(k) - 2.0) * step;
      c += w[k] * r * Eigen::Vector2d(std::cos(t), std::sin(t));
    }
    return c.norm();
  };
  const double uniform = radius(SmoothingWeights(5, false));
  const double quadratic = radius(SmoothingWeights(5, true));
  // the uniform mean shrinks by (1 + 2 cos s + 2 cos 2s) / 5
  EXPECT_NEAR(uniform, r * (1 + 2 * std::cos(step) + 2 * std::cos(2 * step)) / 5, 1e-15);
  EXPECT_LT(uniform, r - 1e-3);
  EXPECT_NEAR(quadratic, r, 2e-5);
}

TEST(ScaleRotation, ScalesTheAngleAndKeepsTheAxis) {
  std::mt19937_64 rng(41);
  std::uniform_real_distribution<double> ang(0.0, kPi), fac(0.0, 3.0);
  for (int i = 0; i < 5000; ++i) {
    const Vec3 axis = RandomUnit(rng);
    const double angle = ang(rng), factor = fac(rng);
    const Quat q(Eigen::AngleAxisd(angle, axis));
    const Quat s = ScaleRotation(q, factor);
    const double expect = std::min(angle * factor, kPi);
    EXPECT_NEAR(s.norm(), 1.0, 1e-14);
    EXPECT_NEAR(AngleOf(s), expect, 1e-9) << angle << " x " << factor;
    if (expect > 1e-6) {
      // the same axis (sign of an axis of a half turn is immaterial)
      const double dot = s.vec().normalized().dot(axis);
      EXPECT_NEAR(expect < kPi - 1e-9 ? dot : std::abs(dot), 1.0, 1e-9);
    }
    EXPECT_LT(s.angularDistance(Quat(Eigen::AngleAxisd(expect, axis))), 1e-9);
    // q and -q are the same rotation and scale the same
    const Quat neg(-q.w(), -q.x(), -q.y(), -q.z());
    EXPECT_LT(ScaleRotation(neg, factor).angularDistance(s), 1e-12);
  }
}

TEST(ScaleRotation, CapsAtHalfTurnAndHandlesEdges) {
  const Vec3 axis = Vec3(0, 0, 1);
  // 2 rad scaled by 3 would be 6 rad: capped at pi, not wrapped around to -0.28 rad
  const Quat s = ScaleRotation(Quat(Eigen::AngleAxisd(2.0, axis)), 3.0);
  EXPECT_NEAR(AngleOf(s), kPi, 1e-12);
  EXPECT_NEAR(std::abs(s.z()), 1.0, 1e-12);
  // factor 1 leaves it, 0 gives the identity, the identity stays
  const Quat q(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()));
  EXPECT_LT(ScaleRotation(q, 1.0).angularDistance(q), 1e-12);
  EXPECT_LT(ScaleRotation(q, 0.0).angularDistance(Quat::Identity()), 1e-12);
  EXPECT_LT(ScaleRotation(Quat::Identity(), 5.0).angularDistance(Quat::Identity()), 1e-15);
  // a q with w < 0 whose stored form reads as an angle above pi: still 2*pi - that angle
  const Quat big(Eigen::AngleAxisd(1.5 * kPi, axis));  // w = cos(0.75 pi) < 0
  ASSERT_LT(big.w(), 0.0);
  const Quat half = ScaleRotation(big, 0.5);  // the rotation is -0.5 pi about z: -0.25 pi
  EXPECT_NEAR(AngleOf(half), 0.25 * kPi, 1e-12);
  EXPECT_THAT(half * Vec3::UnitX(),
              IsNear(Vec3(std::cos(-0.25 * kPi), std::sin(-0.25 * kPi), 0), 1e-12));
}

}  // namespace
}  // namespace sticky::learning
