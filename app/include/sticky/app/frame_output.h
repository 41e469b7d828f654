// Pictures from a headless run: `play --frames HZ [--size WxH] [--view NAME] [--video F]`.
// An EGL context with no display, the renderer, and where the frames go: PNGs into a
// temporary folder renamed to DIR/frames at the end, and/or raw frames piped into ffmpeg
// writing a temporary file renamed to the video's name at the end. A run that fails leaves
// the previous frames and video as they were.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "sticky/game/session.h"
#include "sticky/io/outputs.h"
#include "sticky/scene/builder.h"
#include "sticky/scene/camera.h"
#include "sticky/scene/scene.h"

namespace sticky::render {
struct Image;
class EglContext;
class Renderer;
class OffscreenTarget;
}  // namespace sticky::render

namespace sticky::app {

class PngWriter;

struct FrameSettings {
  double hz = 0;  ///< frames per simulated second; 0: no frames
  int width = 1280, height = 720;
  scene::ViewPreset view = scene::ViewPreset::kThreeQuarter;
  std::string frames_dir;  ///< "" : no PNGs (video only)
  std::string video;       ///< "" : no video
};

/// "1280x720" -> (1280, 720); throws UsageError naming the option for anything else or a
/// size outside [16, 8192].
void ParseSize(const std::string& text, int* width, int* height);
/// The ffmpeg program on PATH, or "" when there is none.
std::string FindFfmpeg();

/// Where frames go, whoever draws them (`play`'s EGL context, the window's Record panel):
/// PNGs (00000.png, ...) into a temporary folder renamed to frames_dir by Commit(), and/or
/// the raw frames piped into ffmpeg writing a temporary video renamed to `video` by Commit().
/// Destroyed without Commit() (an error, a cancel), it removes the temporaries: the previous
/// frames and video stay as they were. Needs no GL.
class FrameSink {
 public:
  /// Checks and prepares the outputs (a bad path, a size ffmpeg refuses, no ffmpeg: UsageError).
  explicit FrameSink(const FrameSettings& settings);
  ~FrameSink();
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  /// Writes one frame of the settings' size (the PNG on a writer thread). Throws UsageError
  /// when ffmpeg stopped, or naming the file when an earlier PNG could not be written.
  void Write(render::Image image);
  /// Finish() then Rename().
  void Commit();
  /// Waits for the last PNGs and for ffmpeg (UsageError when either failed).
  void Finish();
  /// Moves the finished frames and video into place (UsageError).
  void Rename();
  int Frames() const { return frames_; }

 private:
  FrameSettings settings_;
  std::string tmp_dir_, tmp_video_;
  std::unique_ptr<PngWriter> writer_;  // null without PNG frames
  FILE* ffmpeg_ = nullptr;
  int frames_ = 0;
};

class FrameOutput : public io::Output {
 public:
  /// Starts EGL and the renderer and prepares the outputs (checked now: a bad path or a
  /// missing ffmpeg fails before the run). Throws UsageError (bad input) or
  /// render::RenderError (no EGL).
  FrameOutput(const robot::RobotModel& model, const FrameSettings& settings,
              const std::string& title);
  ~FrameOutput() override;
  FrameOutput(const FrameOutput&) = delete;
  FrameOutput& operator=(const FrameOutput&) = delete;

  /// Renders the session as it is now and writes the frame: the PNG on a writer thread
  /// (at most a few frames behind, so memory stays bounded). Throws UsageError naming the
  /// file when an earlier frame's PNG could not be written.
  void Capture(const game::Session& session);
  /// Waits for the last PNGs and moves the frames and the video into place. Throws
  /// UsageError when that fails (a PNG's failure names the file).
  void Commit();
  /// The two halves of Commit, for a run that finishes all its outputs before any rename.
  void Finish() override;
  void Rename() override;

  int Frames() const { return sink_->Frames(); }
  double RenderSeconds() const { return render_seconds_; }

 private:
  FrameSettings settings_;
  std::string title_;
  std::unique_ptr<render::EglContext> egl_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<render::OffscreenTarget> target_;
  scene::SceneBuilder builder_;
  scene::SceneFrame frame_;
  scene::Camera camera_;
  std::unique_ptr<FrameSink> sink_;
  double render_seconds_ = 0;
};

}  // namespace sticky::app
