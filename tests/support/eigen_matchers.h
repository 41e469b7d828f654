// GoogleMock matchers for Eigen values: EXPECT_THAT(a, IsNear(b, tol)) holds when
// (a - b).norm() <= tol, the Euclidean norm of a vector's difference or the Frobenius norm of a
// matrix's (a transform is compared by its matrix()). A failure says what differs: the shapes
// when they differ, else the norm of the difference and the component that differs most, with
// its two values. gtest prints Eigen values on one line, "(0.1, 0.2, 0.3)", a matrix row by row.
#pragma once

#include <charconv>
#include <cmath>
#include <ostream>
#include <string>
#include <utility>

#include <gmock/gmock.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sticky::testing {

/// The shortest text that reads back as v (so two values that differ print differently).
template <typename Scalar>
std::string ShortestText(Scalar v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// A vector as "(x, y, z)", a matrix as its rows: "((a, b), (c, d))".
template <typename Derived>
std::string OneLine(const Eigen::DenseBase<Derived>& value) {
  const auto m = value.derived().eval();
  std::string s = "(";
  if (m.rows() == 1 || m.cols() == 1) {
    for (Eigen::Index i = 0; i < m.size(); ++i)
      s += (i ? ", " : "") + ShortestText(m.cols() == 1 ? m(i, 0) : m(0, i));
  } else {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      s += r ? ", (" : "(";
      for (Eigen::Index c = 0; c < m.cols(); ++c) s += (c ? ", " : "") + ShortestText(m(r, c));
      s += ")";
    }
  }
  return s + ")";
}

template <typename S, int D, int M, int O>
std::string OneLine(const Eigen::Transform<S, D, M, O>& value) {
  return OneLine(value.matrix());
}

/// An Eigen vector, matrix or transform (by its matrix()) as a matrix of doubles.
template <typename Derived>
Eigen::MatrixXd AsMatrixXd(const Eigen::MatrixBase<Derived>& value) {
  return value.template cast<double>();
}

template <typename S, int D, int M, int O>
Eigen::MatrixXd AsMatrixXd(const Eigen::Transform<S, D, M, O>& value) {
  return value.matrix().template cast<double>();
}

/// What IsNear compares with: the expected value and the largest norm of the difference.
class NearTo {
 public:
  NearTo(Eigen::MatrixXd expected, double tol) : expected_(std::move(expected)), tol_(tol) {}

  void DescribeTo(std::ostream* os) const {
    *os << "is within " << ShortestText(tol_) << " of " << OneLine(expected_);
  }
  void DescribeNegationTo(std::ostream* os) const {
    *os << "is farther than " << ShortestText(tol_) << " from " << OneLine(expected_);
  }

  bool MatchAndExplain(const Eigen::MatrixXd& a, ::testing::MatchResultListener* listener) const {
    const Eigen::MatrixXd& e = expected_;
    if (a.rows() != e.rows() || a.cols() != e.cols()) {
      *listener << "which is " << a.rows() << "x" << a.cols() << ", not " << e.rows() << "x"
                << e.cols() << " as expected";
      return false;
    }
    const double norm = (a - e).norm();
    const bool near = norm <= tol_;
    if (!listener->IsInterested()) return near;
    // the component that differs most, the first in row order of a tie or NaN
    Eigen::Index wr = 0, wc = 0;
    double worst = -1.0;
    for (Eigen::Index r = 0; r < a.rows(); ++r)
      for (Eigen::Index c = 0; c < a.cols(); ++c) {
        const double d = std::abs(a(r, c) - e(r, c));
        if (std::isnan(d) ? !std::isnan(worst) : d > worst) {
          worst = d;
          wr = r;
          wc = c;
        }
      }
    *listener << "whose difference has norm " << ShortestText(norm)
              << (near ? " (within " : " (more than ") << ShortestText(tol_) << ")";
    if (a.size() == 0) return near;
    *listener << ", most in component ";
    if (a.cols() == 1 || a.rows() == 1)
      *listener << wr + wc;
    else
      *listener << "(" << wr << ", " << wc << ")";
    *listener << ": " << ShortestText(a(wr, wc)) << " against " << ShortestText(e(wr, wc));
    return near;
  }

 private:
  Eigen::MatrixXd expected_;
  double tol_;
};

/// NearTo as the matcher of one type of value (T: what EXPECT_THAT passes, a const reference).
template <typename T>
class NearToMatcher : public ::testing::MatcherInterface<T> {
 public:
  explicit NearToMatcher(NearTo near) : near_(std::move(near)) {}
  bool MatchAndExplain(T actual, ::testing::MatchResultListener* listener) const override {
    return near_.MatchAndExplain(AsMatrixXd(actual), listener);
  }
  void DescribeTo(std::ostream* os) const override { near_.DescribeTo(os); }
  void DescribeNegationTo(std::ostream* os) const override { near_.DescribeNegationTo(os); }

 private:
  NearTo near_;
};

/// The matcher IsNear makes: it takes any value AsMatrixXd takes.
class IsNearMatcher {
 public:
  explicit IsNearMatcher(NearTo near) : near_(std::move(near)) {}

  // implicit: EXPECT_THAT converts it to the Matcher<T> its value needs
  template <typename T>
  operator ::testing::Matcher<T>() const {
    return ::testing::MakeMatcher(new NearToMatcher<T>(near_));
  }

 private:
  NearTo near_;
};

/// Matches an Eigen vector, matrix or transform whose difference from `expected` has a norm
/// of at most tol (the Euclidean norm, Frobenius for a matrix; a transform by its matrix()).
template <typename T>
IsNearMatcher IsNear(const T& expected, double tol) {
  return IsNearMatcher(NearTo(AsMatrixXd(expected), tol));
}

}  // namespace sticky::testing

// gtest finds these by argument-dependent lookup, so they are in Eigen's namespace: each is
// more specialised than gtest's own PrintTo, which would print a matrix over several lines
namespace Eigen {

template <typename S, int R, int C, int O, int MR, int MC>
void PrintTo(const Matrix<S, R, C, O, MR, MC>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

template <typename X, int R, int C, bool I>
void PrintTo(const Block<X, R, C, I>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

template <typename X, int O, typename S>
void PrintTo(const Map<X, O, S>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

template <typename Op, typename X>
void PrintTo(const CwiseUnaryOp<Op, X>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

template <typename Op, typename L, typename R>
void PrintTo(const CwiseBinaryOp<Op, L, R>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

template <typename Op, typename X>
void PrintTo(const CwiseNullaryOp<Op, X>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

template <typename L, typename R, int O>
void PrintTo(const Product<L, R, O>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

template <typename X>
void PrintTo(const Transpose<X>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

template <typename S, int D, int M, int O>
void PrintTo(const Transform<S, D, M, O>& value, std::ostream* os) {
  *os << sticky::testing::OneLine(value);
}

}  // namespace Eigen
