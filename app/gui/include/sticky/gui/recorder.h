// The Record panel's pieces that need no GL: the CSV log of a running game (the headless
// format, written under a temporary name and renamed into place when it stops) and the
// choice of which simulation steps a frame recording takes (by simulated time).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "sticky/game/session.h"

namespace sticky::io {
class AtomicFile;
}

namespace sticky::gui {

/// Writes Session::CsvHeader() then one Session::CsvRow() per log row, exactly what
/// `sticky-hands play` writes, to a temporary file beside the target; Stop() renames it into
/// place. Destroyed while recording (no Stop), the temporary goes and the target stays.
/// Errors come back as text (the panel's status line), never as exceptions.
class CsvRecorder {
 public:
  CsvRecorder();
  ~CsvRecorder();
  CsvRecorder(const CsvRecorder&) = delete;
  CsvRecorder& operator=(const CsvRecorder&) = delete;

  /// Starts a log at path (stopping and keeping any running one first); io::OutputError when
  /// the file cannot be written, core::ArgumentError for an empty path.
  void Start(const std::string& path);
  /// Adds one row (nothing when not recording).
  void Add(const game::LogRow& row);
  /// Writes the rest and renames the file into place; io::OutputError when that fails (the
  /// temporary is removed and an older file at path is left as it was).
  void Stop();

  bool Recording() const { return file_ != nullptr; }
  const std::string& Path() const { return path_; }
  uint64_t Rows() const { return rows_; }

 private:
  std::unique_ptr<io::AtomicFile> file_;
  std::string path_, chunk_;
  uint64_t rows_ = 0;
};

/// The first of dir/stem-2.ext, stem-3.ext, ... that does not exist ("log.csv" ->
/// "log-2.csv"; "log-2.csv" -> "log-3.csv"): where a log goes on after a reset, or a new
/// log goes instead of replacing a file.
std::string NumberedPath(const std::string& path);

/// Frames at `hz` per simulated second from the step a recording starts: frame n (from 1)
/// is due at the step nearest n / hz s after it, whatever the display rate or the game's
/// speed (what `play --frames` does).
class FrameSchedule {
 public:
  FrameSchedule(double hz, double dt);
  /// Call after each simulation step: true when a frame is due now.
  bool AfterStep();
  uint64_t Steps() const { return steps_; }
  double Hz() const { return hz_; }

 private:
  double hz_, steps_per_frame_;
  uint64_t steps_ = 0, next_frame_ = 1;
};

}  // namespace sticky::gui
