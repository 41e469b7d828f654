#include "sticky/gui/frame_recorder.h"

#include <algorithm>
#include <exception>
#include <stdexcept>
#include <string>

#include "sticky/app/frame_output.h"
#include "sticky/core/error.h"
#include "sticky/render/offscreen.h"

namespace sticky::gui {

FrameRecorder::FrameRecorder() = default;
FrameRecorder::~FrameRecorder() = default;

Outcome FrameRecorder::Start(const RecordPanelState& state, int width, int height, double dt) {
  if (Active()) return {false, "frames: already recording"};
  app::FrameSettings s;
  s.hz = state.frames_hz;
  s.width = width;
  s.height = height;
  if (state.video) {
    // H.264 wants even sizes: the picture loses a row or a column
    s.width -= s.width % 2;
    s.height -= s.height % 2;
    s.video = state.video_path;
  } else {
    s.frames_dir = state.frames_dir;
  }
  if (s.width < 16 || s.height < 16) return {false, "frames: the window is too small"};
  try {
    sink_ = std::make_unique<app::FrameSink>(s);
  } catch (const std::exception& e) {
    return {false, std::string("frames: ") + e.what()};
  }
  schedule_.emplace(s.hz, dt);
  width_ = s.width;
  height_ = s.height;
  due_ = 0;
  target_name_ = state.video ? s.video : s.frames_dir;
  error_ = {};
  return {true, "recording frames to " + target_name_};
}

void FrameRecorder::AfterStep() {
  if (Active() && schedule_->AfterStep()) ++due_;
}

void FrameRecorder::Write(const render::Image& image) {
  if (!Due()) return;
  const int n = std::min(due_, static_cast<int>(schedule_->Hz()));
  due_ = 0;
  try {
    if (image.width != width_ || image.height != height_)
      throw core::Error("the window's size changed (the frames are " + std::to_string(width_) +
                        "x" + std::to_string(height_) + ")");
    for (int i = 0; i < n; ++i) sink_->Write(image);
  } catch (const std::exception& e) {
    error_ = {false, std::string("frames stopped, none kept: ") + e.what()};
    sink_.reset();  // the temporaries go, the old outputs stay
  }
}

Outcome FrameRecorder::Stop() {
  if (!Active()) return {true, ""};
  const int frames = sink_->Frames();
  Outcome out;
  try {
    sink_->Commit();
    out = {true, "wrote " + std::to_string(frames) + " frames to " + target_name_};
  } catch (const std::exception& e) {
    out = {false, std::string("frames failed: ") + e.what()};
  }
  sink_.reset();
  return out;
}

Outcome FrameRecorder::TakeError() {
  Outcome e = std::move(error_);
  error_ = {};
  return e;
}

FrameRecordingInfo FrameRecorder::Info() const {
  FrameRecordingInfo i;
  i.active = Active();
  i.frames = sink_ ? sink_->Frames() : 0;
  i.target = target_name_;
  return i;
}

}  // namespace sticky::gui
