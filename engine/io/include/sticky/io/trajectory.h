// Hand trajectories as CSV files (`t,x,y,z`), resampling, and writing files safely.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "sticky/io/files.h"

namespace sticky::io {

/// The largest coordinate a trajectory may hold, m: far beyond any workspace, small enough that
/// squared distances stay finite.
inline constexpr double kMaxCsvCoordinate = 1e5;
/// The most samples resampling may make (days of samples at the learner's rate).
inline constexpr size_t kMaxSamples = 10'000'000;

struct Trajectory {
  std::vector<double> t;           ///< seconds, strictly increasing
  std::vector<Eigen::Vector3d> p;  ///< metres
  size_t size() const { return t.size(); }
};

/// Reads a CSV whose header holds the columns t, x, y, z (others ignored, any order).
/// Throws InputError for a missing file or column, a non-numeric, NaN or infinite value,
/// a short row, a coordinate beyond kMaxCsvCoordinate, or time that does not increase.
Trajectory ReadTrajectoryCsv(const std::string& path);

/// Parses CSV text (what ReadTrajectoryCsv reads); `name` is used in messages.
Trajectory ParseTrajectoryCsv(const std::string& text, const std::string& name);

/// Linear resampling to `rate` Hz from the first time on. A trajectory already sampled at
/// that rate (every step within 1e-6 s of 1/rate) is returned unchanged. Throws InputError,
/// naming `name`, where the result would exceed kMaxSamples.
Trajectory Resample(const Trajectory& in, double rate, const std::string& name = "trajectory");

}  // namespace sticky::io
