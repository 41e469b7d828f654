// Shared test helpers: where the shared recordings are, and loading them into the robot frame.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "sticky/io/trajectory.h"

namespace sticky::testing {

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

}  // namespace sticky::testing
