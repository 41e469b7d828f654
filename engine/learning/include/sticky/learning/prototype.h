// The instantaneous prototype P_i = (p_i, v_i, a_i, T_i) of eqs 1-5, and how to average them.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sticky::learning {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

/// Steps shorter than this (m per sample) carry no direction: the hand is at rest.
inline constexpr double kMinStep = 1e-6;
/// Samples farther than this from the origin (m) are refused like non-finite ones: no hand
/// gets there, and squared lengths of far larger values overflow.
inline constexpr double kMaxCoordinate = 1e6;

struct Prototype {
  Vec3 p = Vec3::Zero();      ///< position p_i
  Vec3 v = Vec3::Zero();      ///< outgoing velocity v_i = p_{i+1} - p_i (m per sample)
  double a = 1.0;             ///< speed ratio |v_i| / |v_{i-1}|
  Quat T = Quat::Identity();  ///< rotates the direction of v_{i-1} onto that of v_i

  /// The incoming velocity v_{i-1} = T^-1 v_i / a.
  Vec3 VIn() const { return (T.conjugate() * v) / a; }
  bool operator==(const Prototype& o) const {
    return p == o.p && v == o.v && a == o.a && T.coeffs() == o.T.coeffs();
  }
};

/// The unit quaternion rotating unit vector u onto unit vector w about u x w.
/// Parallel vectors give the identity; anti-parallel ones a half turn about an axis
/// orthogonal to u (chosen deterministically).
Quat RotationBetween(const Vec3& u, const Vec3& w);

/// The prototype at p1 built from three consecutive samples, or nothing when either step
/// is shorter than kMinStep or any value is not finite.
std::optional<Prototype> MakePrototype(const Vec3& p0, const Vec3& p1, const Vec3& p2);

/// The prototype whose incoming and outgoing velocities are v_in and v_out at p
/// (a and T rebuilt from them), or nothing for a step shorter than kMinStep.
std::optional<Prototype> FromVelocities(const Vec3& p, const Vec3& v_in, const Vec3& v_out);

/// Weighted average of prototypes, weights summing to 1.
/// vector_average: average p, v_in and v_out as vectors and rebuild a and T (keeps
/// v = a T v_in). Otherwise the paper's component average: p, v and a arithmetically and T as a
/// sign-aligned normalised quaternion sum. Returns nothing if the result is degenerate.
std::optional<Prototype> AveragePrototypes(std::span<const Prototype> protos,
                                           std::span<const double> weights, bool vector_average);

/// Weights of a cyclic smoothing buffer of n entries, oldest first: uniform, or the
/// quadratic least-squares (Savitzky-Golay) smoother evaluated at the window's centre,
/// which leaves a circle's radius and speed unbiased where the uniform mean shrinks them.
std::vector<double> SmoothingWeights(int n, bool quadratic);

/// Rotation q with its angle multiplied by factor (axis kept), angle capped at pi.
Quat ScaleRotation(const Quat& q, double factor);

}  // namespace sticky::learning
