// Synthetic hand paths shared by the demo, the tests and the benchmarks.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sticky/io/trajectory.h"

namespace sticky::scenarios {

/// A closed 3D loop with non-zero torsion, a sum of orthogonal sinusoids (the paper's Fig. 5):
/// x = r cos(wt), y = r sin(wt), z = h sin(2wt + phase), about a centre.
struct TorsionLoop {
  Eigen::Vector3d center{0.18, 0.28, 0.30};
  double radius = 0.10;  ///< m
  double height = 0.04;  ///< z amplitude, m
  double period = 6.0;   ///< s per lap
  Eigen::Vector3d At(double t) const;
  /// The point of the loop nearest to p (dense sampling plus refinement), and its distance.
  double DistanceTo(const Eigen::Vector3d& p) const;
  /// Mean speed along the loop, m/s.
  double MeanSpeed() const;
};

/// A circle in the frontal plane (x, y) about a centre, radius r, one lap per period.
struct Circle {
  Eigen::Vector3d center{0.18, 0.28, 0.30};
  double radius = 0.10;
  double period = 6.0;
  Eigen::Vector3d At(double t) const;
};

/// A smooth motion that never repeats: a sum of incommensurate sinusoids plus a slow drift.
struct Wander {
  Eigen::Vector3d center{0.10, 0.30, 0.35};
  uint32_t seed = 1;
  double tempo = 2.0;  ///< frequency scale of the sinusoids: the default gives hand-like speeds
  Eigen::Vector3d At(double t) const;
};

/// Samples path(t) at `rate` Hz for `seconds`, adding isotropic Gaussian noise of `noise` m
/// (standard deviation per axis) from a generator seeded with `seed`.
template <class Path>
io::Trajectory Sample(const Path& path, double seconds, double rate, double noise, uint32_t seed,
                      double t0 = 0.0) {
  io::Trajectory tr;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const int count = static_cast<int>(seconds * rate + 0.5);
  for (int k = 0; k < count; ++k) {
    const double t = t0 + k / rate;
    Eigen::Vector3d p = path.At(t);
    if (noise > 0) p += noise * Eigen::Vector3d(n(rng), n(rng), n(rng));
    tr.t.push_back(t - t0);
    tr.p.push_back(p);
  }
  return tr;
}

/// The built-in trajectory names (for the demo and `learn --builtin`).
std::vector<std::string> BuiltinNames();
/// A built-in trajectory by name: "torsion-loop", "circle", "wander"; throws for others.
io::Trajectory Builtin(const std::string& name, double seconds, double rate, double noise,
                       uint32_t seed);

/// The trajectory as CSV text with the header t,x,y,z.
std::string ToCsv(const io::Trajectory& tr);

}  // namespace sticky::scenarios
