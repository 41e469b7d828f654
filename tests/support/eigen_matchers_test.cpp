// The Eigen matchers themselves: IsNear's norm and its bound, what a failure says, and how
// gtest prints Eigen values.
#include "eigen_matchers.h"

#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace {

using sticky::testing::IsNear;
using ::testing::HasSubstr;
using ::testing::Not;

// IsNear's explanation of actual against expected, and whether it matched
template <typename A, typename E>
std::string Explain(const A& actual, const E& expected, double tol, bool* matched = nullptr) {
  ::testing::StringMatchResultListener listener;
  const bool m = ::testing::ExplainMatchResult(IsNear(expected, tol), actual, &listener);
  if (matched != nullptr) *matched = m;
  return listener.str();
}

TEST(IsNear, ANearPairMatchesAndAFarOneDoesNot) {
  const Eigen::Vector3d a(0.1, 0.2, 0.3);
  const Eigen::Vector3d b = a + Eigen::Vector3d(1e-10, 0, 0);
  EXPECT_THAT(a, IsNear(b, 1e-9));
  EXPECT_THAT(a, Not(IsNear(b, 1e-11)));
  EXPECT_THAT(a, IsNear(a, 0.0));
  EXPECT_THAT(a, Not(IsNear(Eigen::Vector3d(0.1, 0.2, 0.31), 1e-3)));
}

TEST(IsNear, TheNormIsEuclideanAndTheBoundIncluded) {
  // each component within 4 but the difference 5 long: not the largest component's norm
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  EXPECT_THAT(zero, IsNear(Eigen::Vector3d(3, 4, 0), 5.0));
  EXPECT_THAT(zero, Not(IsNear(Eigen::Vector3d(3, 4, 0), 4.999)));
  // a matrix: the Frobenius norm
  Eigen::Matrix2d m;
  m << 3, 0, 0, 4;
  EXPECT_THAT(Eigen::Matrix2d::Zero(), IsNear(m, 5.0));
  EXPECT_THAT(Eigen::Matrix2d::Zero(), Not(IsNear(m, 4.999)));
}

TEST(IsNear, AFailureNamesTheComponentThatDiffersMost) {
  bool matched = true;
  // component 0 differs first, component 2 most
  const std::string why =
      Explain(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1.375, 2, 2.5), 1e-9, &matched);
  EXPECT_FALSE(matched);
  EXPECT_THAT(why, HasSubstr("norm 0.625 (more than 1e-09)"));
  EXPECT_THAT(why, HasSubstr("most in component 2: 3 against 2.5"));
}

TEST(IsNear, AMatrixComponentIsNamedByRowAndColumn) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m(2, 1) = 0.5;
  m(0, 2) = 0.25;
  bool matched = true;
  const std::string why = Explain(m, Eigen::Matrix3d::Identity(), 1e-5, &matched);
  EXPECT_FALSE(matched);
  EXPECT_THAT(why, HasSubstr("most in component (2, 1): 0.5 against 0"));
}

TEST(IsNear, ATransformIsComparedByItsMatrix) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  Eigen::Isometry3d Y = X;
  EXPECT_THAT(X, IsNear(Y, 0.0));
  Y.translation().z() += 0.5;
  bool matched = true;
  const std::string why = Explain(X, Y, 1e-9, &matched);
  EXPECT_FALSE(matched);
  EXPECT_THAT(why, HasSubstr("most in component (2, 3): 0.3 against 0.8"));
}

TEST(IsNear, ShapesThatDifferAreSaid) {
  bool matched = true;
  EXPECT_EQ(Explain(Eigen::Vector3d(1, 2, 3), Eigen::Vector2d(1, 2), 1e9, &matched),
            "which is 3x1, not 2x1 as expected");
  EXPECT_FALSE(matched);
  EXPECT_THAT(Explain(Eigen::RowVector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3), 1e9),
              HasSubstr("which is 1x3, not 3x1"));
}

TEST(IsNear, NaNNeverMatchesAndIsTheWorstComponent) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  bool matched = true;
  const std::string why =
      Explain(Eigen::Vector3d(5, nan, 0), Eigen::Vector3d::Zero(), 1e9, &matched);
  EXPECT_FALSE(matched);
  EXPECT_THAT(why, HasSubstr("most in component 1: nan against 0"));
}

TEST(IsNear, FloatsAreComparedAsDoubles) {
  EXPECT_THAT(Eigen::Vector3f(0.5f, 0.25f, 1.0f), IsNear(Eigen::Vector3d(0.5, 0.25, 1.0), 0.0));
  EXPECT_THAT(Eigen::Vector3f(0.1f, 0.2f, 0.3f), IsNear(Eigen::Vector3d(0.1, 0.2, 0.3), 1e-7));
}

TEST(IsNear, TheAssertionsMessageHasBothValuesOnOneLine) {
  const Eigen::Vector3d a(0.1, 0.2, 0.3), b(0.1, 0.2, 0.31);
  EXPECT_NONFATAL_FAILURE(EXPECT_THAT(a, IsNear(b, 1e-9)),
                          "Expected: is within 1e-09 of (0.1, 0.2, 0.31)\n"
                          "  Actual: (0.1, 0.2, 0.3), whose difference has norm");
  EXPECT_NONFATAL_FAILURE(EXPECT_THAT(a, IsNear(b, 1e-9)), "most in component 2: 0.3 against 0.31");
}

TEST(EigenPrinting, VectorsAndMatricesPrintOnOneLine) {
  EXPECT_EQ(::testing::PrintToString(Eigen::Vector3d(0.1, 0.2, 0.3)), "(0.1, 0.2, 0.3)");
  EXPECT_EQ(::testing::PrintToString(Eigen::RowVector2d(-1, 1e-12)), "(-1, 1e-12)");
  EXPECT_EQ(::testing::PrintToString(Eigen::Vector3f(0.1f, 0, 0)), "(0.1, 0, 0)");
  Eigen::Matrix2d m;
  m << 1, 2, 3, 4;
  EXPECT_EQ(::testing::PrintToString(m), "((1, 2), (3, 4))");
  EXPECT_EQ(::testing::PrintToString(Eigen::VectorXd()), "()");
  // expressions and transforms too
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  EXPECT_EQ(::testing::PrintToString(X.translation()), "(1, 2, 3)");
  EXPECT_EQ(::testing::PrintToString(X),
            "((1, 0, 0, 1), (0, 1, 0, 2), (0, 0, 1, 3), (0, 0, 0, 1))");
  EXPECT_EQ(::testing::PrintToString(m.transpose()), "((1, 3), (2, 4))");
  EXPECT_EQ(::testing::PrintToString(m * m), "((7, 10), (15, 22))");
  EXPECT_EQ(::testing::PrintToString(m.col(1) + m.col(0)), "(3, 7)");
  EXPECT_EQ(::testing::PrintToString(Eigen::Vector3f(1, 2, 3).cast<double>()), "(1, 2, 3)");
  EXPECT_EQ(::testing::PrintToString(Eigen::Matrix2d::Identity()), "((1, 0), (0, 1))");
}

}  // namespace
