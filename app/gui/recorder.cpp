#include "sticky/gui/recorder.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <regex>
#include <stdexcept>

#include "sticky/core/error.h"
#include "sticky/io/outputs.h"
#include "sticky/io/trajectory.h"

namespace sticky::gui {

CsvRecorder::CsvRecorder() = default;
CsvRecorder::~CsvRecorder() = default;  // a running log's temporary goes with file_

void CsvRecorder::Start(const std::string& path) {
  if (Recording()) Stop();
  if (path.empty()) throw core::ArgumentError("no file name for the log");
  auto file = std::make_unique<io::AtomicFile>(path);
  file->Write(game::Session::CsvHeader());
  file_ = std::move(file);
  path_ = path;
  chunk_.clear();
  rows_ = 0;
}

void CsvRecorder::Add(const game::LogRow& row) {
  if (!file_) return;
  chunk_ += game::Session::CsvRow(row);
  ++rows_;
  // written in chunks, not per row
  if (chunk_.size() > (1 << 16)) {
    file_->Write(chunk_);
    chunk_.clear();
  }
}

void CsvRecorder::Stop() {
  if (!file_) return;
  // the recording ends whatever happens: a failed file is dropped with its temporary
  std::unique_ptr<io::AtomicFile> file = std::move(file_);
  file->Write(chunk_);
  chunk_.clear();
  file->Commit();
}

FrameSchedule::FrameSchedule(double hz, double dt)
    : hz_(hz), steps_per_frame_(std::max(1.0, 1.0 / (hz * dt))) {
  if (!(hz > 0) || !(dt > 0)) throw core::ArgumentError("FrameSchedule: hz and dt must be > 0");
}

bool FrameSchedule::AfterStep() {
  ++steps_;
  if (steps_ <
      static_cast<uint64_t>(std::llround(static_cast<double>(next_frame_) * steps_per_frame_)))
    return false;
  ++next_frame_;
  return true;
}

std::string NumberedPath(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  std::string stem = p.stem().string();
  // "log-2" goes on as "log-3", not "log-2-2"
  int n = 2;
  static const std::regex kNumbered("(.*)-([0-9]{1,6})");
  std::smatch m;
  if (std::regex_match(stem, m, kNumbered)) {
    stem = m[1].str();
    n = std::stoi(m[2].str()) + 1;
  }
  for (;; ++n) {
    const fs::path next =
        p.parent_path() / (stem + "-" + std::to_string(n) + p.extension().string());
    std::error_code ec;
    if (!fs::exists(next, ec)) return next.string();
  }
}

}  // namespace sticky::gui
