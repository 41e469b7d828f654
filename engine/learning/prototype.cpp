#include "sticky/learning/prototype.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace sticky::learning {

Quat RotationBetween(const Vec3& u, const Vec3& w) {
  const double c = u.dot(w);
  if (c < -1.0 + 1e-12) {
    // half turn about an axis orthogonal to u: cross with the least aligned basis vector
    Eigen::Index k = 0;
    u.cwiseAbs().minCoeff(&k);
    const Vec3 axis = u.cross(Vec3::Unit(k)).normalized();
    return Quat(0.0, axis.x(), axis.y(), axis.z());
  }
  // q = (1 + c, u x w) normalised is the half-angle form, accurate away from c = -1
  const Vec3 x = u.cross(w);
  Quat q(1.0 + c, x.x(), x.y(), x.z());
  q.normalize();
  return q;
}

std::optional<Prototype> FromVelocities(const Vec3& p, const Vec3& v_in, const Vec3& v_out) {
  const double n_in = v_in.norm(), n_out = v_out.norm();
  if (!(n_in >= kMinStep) || !(n_out >= kMinStep) || !std::isfinite(n_in) ||
      !std::isfinite(n_out) || !p.allFinite())
    return std::nullopt;
  Prototype P;
  P.p = p;
  P.v = v_out;
  P.a = n_out / n_in;
  P.T = RotationBetween(v_in / n_in, v_out / n_out);
  return P;
}

std::optional<Prototype> MakePrototype(const Vec3& p0, const Vec3& p1, const Vec3& p2) {
  return FromVelocities(p1, p1 - p0, p2 - p1);
}

std::optional<Prototype> AveragePrototypes(std::span<const Prototype> protos,
                                           std::span<const double> weights, bool vector_average) {
  if (protos.empty() || protos.size() != weights.size()) return std::nullopt;
  Vec3 p = Vec3::Zero();
  for (size_t i = 0; i < protos.size(); ++i) p += weights[i] * protos[i].p;
  if (vector_average) {
    Vec3 v_in = Vec3::Zero(), v_out = Vec3::Zero();
    for (size_t i = 0; i < protos.size(); ++i) {
      v_in += weights[i] * protos[i].VIn();
      v_out += weights[i] * protos[i].v;
    }
    return FromVelocities(p, v_in, v_out);
  }
  Vec3 v = Vec3::Zero();
  double a = 0.0;
  Eigen::Vector4d q = Eigen::Vector4d::Zero();
  const Eigen::Vector4d q0 = protos[0].T.coeffs();
  for (size_t i = 0; i < protos.size(); ++i) {
    v += weights[i] * protos[i].v;
    a += weights[i] * protos[i].a;
    Eigen::Vector4d qi = protos[i].T.coeffs();
    if (qi.dot(q0) < 0.0) qi = -qi;
    q += weights[i] * qi;
  }
  const double qn = q.norm();
  if (!(qn > 1e-12) || !std::isfinite(qn) || !(v.norm() >= kMinStep) || !v.allFinite() ||
      !(a > 0.0) || !std::isfinite(a) || !p.allFinite()) {
    return std::nullopt;
  }
  Prototype P;
  P.p = p;
  P.v = v;
  P.a = a;
  P.T.coeffs() = q / qn;
  return P;
}

std::vector<double> SmoothingWeights(int n, bool quadratic) {
  std::vector<double> w(static_cast<size_t>(std::max(n, 1)), 1.0 / std::max(n, 1));
  if (!quadratic || n < 4) return w;  // a quadratic through 3 points would not smooth at all
  // least-squares fit of c0 + c1 t + c2 t^2 at t = k - (n-1)/2; the value at t = 0 is c0,
  // whose weights are the first row of (A^T A)^-1 A^T
  Eigen::MatrixXd A(n, 3);
  for (int k = 0; k < n; ++k) {
    const double t = k - (n - 1) / 2.0;
    A(k, 0) = 1.0;
    A(k, 1) = t;
    A(k, 2) = t * t;
  }
  const Eigen::MatrixXd pinv = (A.transpose() * A).inverse() * A.transpose();
  for (int k = 0; k < n; ++k) w[static_cast<size_t>(k)] = pinv(0, k);
  return w;
}

Quat ScaleRotation(const Quat& q_in, double factor) {
  // q and -q are one rotation: take the one with w >= 0, whose angle is at most pi
  const Quat q = q_in.w() < 0.0 ? Quat(-q_in.w(), -q_in.x(), -q_in.y(), -q_in.z()) : q_in;
  const Vec3 xyz = q.vec();
  const double s = xyz.norm();
  if (s < 1e-15) return Quat::Identity();
  const double half = std::atan2(s, q.w());  // half angle in [0, pi]
  double angle = std::clamp(2.0 * half * factor, 0.0, M_PI);
  const Vec3 axis = xyz / s;
  return Quat(Eigen::AngleAxisd(angle, axis));
}

}  // namespace sticky::learning
