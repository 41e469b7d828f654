// Hand trajectories as CSV files (`t,x,y,z`), resampling, and writing files safely.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "sticky/io/files.h"
#include "sticky/io/outputs.h"

namespace sticky::io {

/// The largest coordinate a trajectory may hold, m: far beyond any workspace, small enough that
/// squared distances stay finite.
inline constexpr double kMaxCsvCoordinate = 1e5;
/// The most samples resampling may make (a day and more at the learner's 10 Hz).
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

/// A file written under a temporary name (io::TemporaryName, registered for an interrupt to
/// remove) and renamed into place by Commit(); destroyed before its rename (an error on the
/// way) it removes the temporary and leaves path untouched. A run with several outputs
/// finishes them all, then renames them all (the outputs' transaction).
class AtomicFile : public Output {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile() override;
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void Write(std::string_view data);
  /// Finish() then Rename().
  void Commit();
  /// Flushes and closes the temporary; throws std::runtime_error (with the reason) if any
  /// write failed. The path is not touched yet.
  void Finish() override;
  /// Renames the finished temporary into place; throws std::runtime_error on failure.
  void Rename() override;

 private:
  std::string path_, tmp_;
  std::FILE* f_ = nullptr;
  bool failed_ = false;
  int errno_ = 0;  // why the first failed write failed
};

/// Writes content to path through a temporary file in the same folder and a rename, so that
/// a reader never sees a partial file and an existing file is replaced only on success.
void WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace sticky::io
