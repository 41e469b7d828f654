// The Record panel's frames: a FrameSchedule counts the frames due by simulated time as the
// game steps; once the frame's scene is drawn (before the panels) the app hands over the
// window's pixels, written once per frame due (none when none is due, twice when the game
// ran two frame periods in one display frame), so the video's time is the game's. An
// app::FrameSink writes them (PNGs or ffmpeg, renamed into place when the recording stops).
// No drawing of its own: reading the back buffer is cheap, while drawing the scene again per
// frame stalled the window (llvmpipe).
// Errors come back as Outcomes, never as exceptions.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "sticky/gui/data_panels.h"
#include "sticky/gui/recorder.h"

namespace sticky::render {
struct Image;
}
namespace sticky::app {
class FrameSink;
}

namespace sticky::gui {

class FrameRecorder {
 public:
  FrameRecorder();
  ~FrameRecorder();  // a recording not stopped is thrown away (the old outputs stay)
  FrameRecorder(const FrameRecorder&) = delete;
  FrameRecorder& operator=(const FrameRecorder&) = delete;

  /// Starts frames at state.frames_hz per simulated second (dt: the simulation's step) of
  /// width x height (made even for an mp4) to the state's folder or video.
  Outcome Start(const RecordPanelState& state, int width, int height, double dt);
  /// After each simulation step: counts a frame when one is due.
  void AfterStep();
  /// A frame is due: the app should read its pixels (of Width() x Height()) for Write.
  bool Due() const { return Active() && due_ > 0; }
  int Width() const { return width_; }
  int Height() const { return height_; }
  /// Writes the picture once per frame due (at most a second's worth: a window minimised for
  /// long does not flood the output). A failure stops the recording (its outputs discarded)
  /// and is kept for TakeError().
  void Write(const render::Image& image);
  /// Finishes the outputs and moves them into place.
  Outcome Stop();
  /// A failure of Write since the last call (empty message: none).
  Outcome TakeError();

  bool Active() const { return sink_ != nullptr; }
  FrameRecordingInfo Info() const;

 private:
  std::unique_ptr<app::FrameSink> sink_;
  std::optional<FrameSchedule> schedule_;
  int width_ = 0, height_ = 0, due_ = 0;
  std::string target_name_;
  Outcome error_;
};

}  // namespace sticky::gui
