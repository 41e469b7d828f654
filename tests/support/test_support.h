// Shared test helpers: where the shared recordings are, and loading them into the robot frame.
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sticky/io/trajectory.h"

namespace sticky::testing {

/// The humanoid every game test plays with: the repository's assets/robots/humanoid.urdf.
inline std::string HumanoidUrdf() {
  return std::string(STICKY_SOURCE_DIR) + "/assets/robots/humanoid.urdf";
}

/// The folder of the shared hand recordings (../shared/data from the source tree).
inline std::filesystem::path SharedData() {
  return STICKY_SHARED_DATA_DIR;
}

/// The recording's path; the calling test skips, saying why, when the folder is absent.
#define STICKY_REQUIRE_SHARED(rel, out)                                                  \
  const std::filesystem::path out = ::sticky::testing::SharedData() / (rel);             \
  if (!std::filesystem::exists(out)) {                                                   \
    GTEST_SKIP() << "shared recording " << out                                           \
                 << " is absent (the ../shared/data folder beside the repository holds " \
                    "it; CI has it)";                                                    \
  }

/// A recording moved into the robot's workspace: centred at `center` (its mean position)
/// and resampled to `rate` Hz, optionally slowed down by `time_scale`.
inline io::Trajectory InWorkspace(const io::Trajectory& in, const Eigen::Vector3d& center,
                                  double rate, double time_scale = 1.0) {
  io::Trajectory tr = in;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : tr.p) mean += p;
  mean /= static_cast<double>(tr.p.size());
  for (auto& p : tr.p) p += center - mean;
  for (auto& t : tr.t) t *= time_scale;
  return io::Resample(tr, rate);
}

/// Each point of `path`'s distance to the nearest point of `to` (m), sorted.
inline std::vector<double> SortedDistances(const std::vector<Eigen::Vector3d>& path,
                                           const std::vector<Eigen::Vector3d>& to) {
  std::vector<double> d;
  d.reserve(path.size());
  for (const Eigen::Vector3d& p : path) {
    double best = 1e9;
    for (const Eigen::Vector3d& q : to) best = std::min(best, (p - q).norm());
    d.push_back(best);
  }
  std::sort(d.begin(), d.end());
  return d;
}

/// The element at q (0-1) of the way through sorted values (q = 0.5: the median); 1e9 when
/// there are none.
inline double Quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 1e9;
  const auto i = static_cast<size_t>(q * static_cast<double>(sorted.size()) + 1e-9);
  return sorted[std::min(i, sorted.size() - 1)];
}

/// The mean speed along points sampled `dt` seconds apart (m/s); 0 for fewer than two.
inline double PathSpeed(const std::vector<Eigen::Vector3d>& p, double dt) {
  if (p.size() < 2) return 0.0;
  double len = 0.0;
  for (size_t i = 1; i < p.size(); ++i) len += (p[i] - p[i - 1]).norm();
  return len / (dt * static_cast<double>(p.size() - 1));
}

}  // namespace sticky::testing
