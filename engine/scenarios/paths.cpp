#include "sticky/scenarios/paths.h"
#include "sticky/core/error.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace sticky::scenarios {
namespace {
constexpr double kTwoPi = 6.28318530717958647692;
}

Eigen::Vector3d TorsionLoop::At(double t) const {
  const double w = kTwoPi / period;
  return center + Eigen::Vector3d(radius * std::cos(w * t), radius * std::sin(w * t),
                                  height * std::sin(2.0 * w * t + 0.5));
}

double TorsionLoop::DistanceTo(const Eigen::Vector3d& p) const {
  // coarse scan, then golden-section refinement about the best sample
  const int n = 720;
  double best = 1e300, bt = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = period * k / n;
    const double d = (At(t) - p).squaredNorm();
    if (d < best) best = d, bt = t;
  }
  double a = bt - period / n, b = bt + period / n;
  for (int it = 0; it < 40; ++it) {
    const double m1 = a + (b - a) * 0.381966, m2 = a + (b - a) * 0.618034;
    if ((At(m1) - p).squaredNorm() < (At(m2) - p).squaredNorm())
      b = m2;
    else
      a = m1;
  }
  return std::min(std::sqrt(best), (At(0.5 * (a + b)) - p).norm());
}

double TorsionLoop::MeanSpeed() const {
  const int n = 2000;
  double len = 0.0;
  for (int k = 0; k < n; ++k) len += (At(period * (k + 1) / n) - At(period * k / n)).norm();
  return len / period;
}

Eigen::Vector3d Circle::At(double t) const {
  const double w = kTwoPi / period;
  return center + Eigen::Vector3d(radius * std::cos(w * t), radius * std::sin(w * t), 0.0);
}

Eigen::Vector3d Wander::At(double t) const {
  // incommensurate frequencies (ratios of square roots of primes) never close a loop
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  const double f[3][3] = {{0.071, 0.071 * std::sqrt(2.0), 0.071 * std::sqrt(5.0)},
                          {0.053, 0.053 * std::sqrt(3.0), 0.053 * std::sqrt(7.0)},
                          {0.047, 0.047 * std::sqrt(11.0), 0.047 * std::sqrt(13.0)}};
  const double amp[3] = {0.07, 0.04, 0.02};
  Eigen::Vector3d p = center;
  for (int axis = 0; axis < 3; ++axis)
    for (int k = 0; k < 3; ++k)
      p[axis] += amp[k] * std::sin(kTwoPi * f[axis][k] * tempo * t + phase(rng));
  p.x() += 0.05 * std::sin(kTwoPi * t / 400.0);  // slow drift
  return p;
}

std::vector<std::string> BuiltinNames() {
  return {"torsion-loop", "circle", "wander"};
}

io::Trajectory Builtin(const std::string& name, double seconds, double rate, double noise,
                       uint32_t seed) {
  if (name == "torsion-loop") return Sample(TorsionLoop{}, seconds, rate, noise, seed);
  if (name == "circle") return Sample(Circle{}, seconds, rate, noise, seed);
  if (name == "wander") return Sample(Wander{}, seconds, rate, noise, seed);
  throw core::ArgumentError("unknown built-in trajectory '" + name +
                            "' (torsion-loop, circle, wander)");
}

std::string ToCsv(const io::Trajectory& tr) {
  std::string out = "t,x,y,z\n";
  char buf[128];
  for (size_t i = 0; i < tr.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%.6f,%.9g,%.9g,%.9g\n", tr.t[i], tr.p[i].x(), tr.p[i].y(),
                  tr.p[i].z());
    out += buf;
  }
  return out;
}

}  // namespace sticky::scenarios
