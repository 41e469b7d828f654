#include "recorder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sticky/io/trajectory.h"

namespace sticky::gui {

CsvRecorder::CsvRecorder() = default;
CsvRecorder::~CsvRecorder() = default;  // a running log's temporary goes with file_

bool CsvRecorder::Start(const std::string& path, std::string* error) {
  if (Recording() && !Stop(error)) return false;
  if (path.empty()) {
    *error = "no file name for the log";
    return false;
  }
  try {
    auto file = std::make_unique<io::AtomicFile>(path);
    file->Write(game::Session::CsvHeader());
    file_ = std::move(file);
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  path_ = path;
  chunk_.clear();
  rows_ = 0;
  return true;
}

void CsvRecorder::Add(const game::LogRow& row) {
  if (!file_) return;
  chunk_ += game::Session::CsvRow(row);
  ++rows_;
  // written in chunks: one write per about 64 kB, not per row
  if (chunk_.size() > (1 << 16)) {
    file_->Write(chunk_);
    chunk_.clear();
  }
}

bool CsvRecorder::Stop(std::string* error) {
  if (!file_) return true;
  std::unique_ptr<io::AtomicFile> file = std::move(file_);
  try {
    file->Write(chunk_);
    chunk_.clear();
    file->Commit();
  } catch (const std::exception& e) {
    *error = e.what();
    return false;
  }
  return true;
}

FrameSchedule::FrameSchedule(double hz, double dt)
    : hz_(hz), steps_per_frame_(std::max(1.0, 1.0 / (hz * dt))) {
  if (!(hz > 0) || !(dt > 0)) throw std::invalid_argument("FrameSchedule: hz and dt must be > 0");
}

bool FrameSchedule::AfterStep() {
  ++steps_;
  if (steps_ <
      static_cast<uint64_t>(std::llround(static_cast<double>(next_frame_) * steps_per_frame_)))
    return false;
  ++next_frame_;
  return true;
}

}  // namespace sticky::gui
