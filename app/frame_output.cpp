#include "sticky/app/frame_output.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include "sticky/app/cli_common.h"
#include "sticky/io/outputs.h"
#include "sticky/render/offscreen.h"
#include "sticky/render/renderer.h"

namespace sticky::app {
namespace {

namespace fs = std::filesystem;

// a path in single quotes for the shell
std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "'\\''";
    else
      out += c;
  }
  return out + "'";
}

std::string TempName(const std::string& path) {
  return io::TemporaryName(path);
}

}  // namespace

// Encodes and writes the PNGs on a thread of its own while the main thread simulates and
// draws (encoding a frame costs more than drawing it: tests/bench/RESULTS.md). The queue holds
// a few images: a writer slower than the game holds the game back instead of filling memory.
class PngWriter {
 public:
  PngWriter() : thread_([this] { Run(); }) {}
  ~PngWriter() {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;

  /// Queues the image for `path`, waiting while the queue is full. Throws UsageError with an
  /// earlier write's failure.
  void Push(std::string path, render::Image image) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return queue_.size() < kQueued || !error_.empty(); });
    ThrowError();
    queue_.emplace_back(std::move(path), std::move(image));
    lock.unlock();
    changed_.notify_all();
  }
  /// Waits until every queued image is written. Throws UsageError with a write's failure.
  void Finish() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return (queue_.empty() && !busy_) || !error_.empty(); });
    ThrowError();
  }

 private:
  static constexpr size_t kQueued = 3;

  // (under the lock) the first failure, at every call after it: the writer stops there
  void ThrowError() {
    if (!error_.empty()) throw UsageError(error_);
  }

  void Run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (true) {
      changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      std::pair<std::string, render::Image> job = std::move(queue_.front());
      queue_.pop_front();
      busy_ = true;
      lock.unlock();
      changed_.notify_all();
      std::string error;
      try {
        render::WritePng(job.first, job.second, render::kFastPng);
      } catch (const std::exception& e) {
        // RenderError's message names the file and the reason
        error = std::string("--frames: ") + e.what();
      }
      lock.lock();
      busy_ = false;
      if (!error.empty()) {
        error_ = error;
        queue_.clear();
      }
      changed_.notify_all();
      if (!error_.empty()) {
        changed_.wait(lock, [&] { return stop_; });
        return;
      }
    }
  }

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<std::string, render::Image>> queue_;
  bool busy_ = false, stop_ = false;
  std::string error_;
  std::thread thread_;  // last: it starts once the rest is ready
};

void ParseSize(const std::string& text, int* width, int* height) {
  const auto x = text.find('x');
  auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 5 || s.find_first_not_of("0123456789") != std::string::npos)
      throw UsageError("--size: \"" + text + "\" is not WIDTHxHEIGHT (e.g. 1280x720)");
    return std::stoi(s);
  };
  if (x == std::string::npos)
    throw UsageError("--size: \"" + text + "\" is not WIDTHxHEIGHT (e.g. 1280x720)");
  *width = number(text.substr(0, x));
  *height = number(text.substr(x + 1));
  if (*width < 16 || *height < 16 || *width > 8192 || *height > 8192)
    throw UsageError("--size: " + text + " is outside 16x16 to 8192x8192");
}

std::string FindFfmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (dir.empty()) continue;
    const std::string exe = dir + "/ffmpeg";
    if (access(exe.c_str(), X_OK) == 0 && fs::is_regular_file(exe)) return exe;
  }
  return "";
}

FrameSink::FrameSink(const FrameSettings& settings) : settings_(settings) {
  std::string ffmpeg;
  if (!settings_.video.empty()) {
    ffmpeg = FindFfmpeg();
    if (ffmpeg.empty())
      throw UsageError("--video: ffmpeg is not installed (apt-get install ffmpeg); --frames " +
                       std::string("HZ alone writes PNG frames"));
    if (settings_.width % 2 || settings_.height % 2)
      throw UsageError("--video: the size must be even in both directions (H.264), not " +
                       std::to_string(settings_.width) + "x" + std::to_string(settings_.height));
    CheckOutputFile(settings_.video, "--video");
  }
  if (!settings_.frames_dir.empty()) {
    if (fs::exists(settings_.frames_dir) && !fs::is_directory(settings_.frames_dir))
      throw UsageError(settings_.frames_dir + ": exists and is not a folder");
    tmp_dir_ = TempName(settings_.frames_dir);
    io::RegisterTemporary(tmp_dir_);
    std::error_code ec;
    fs::remove_all(tmp_dir_, ec);
    fs::create_directories(tmp_dir_, ec);
    if (ec) throw UsageError(tmp_dir_ + ": cannot create the folder: " + ec.message());
    writer_ = std::make_unique<PngWriter>();
  }
  if (!ffmpeg.empty()) {
    tmp_video_ = TempName(settings_.video);
    io::RegisterTemporary(tmp_video_);
    std::ostringstream cmd;
    cmd << Quoted(ffmpeg) << " -y -loglevel error -f rawvideo -pix_fmt rgba -s " << settings_.width
        << "x" << settings_.height << " -framerate " << settings_.hz
        << " -i - -c:v libx264 -pix_fmt yuv420p -f mp4 " << Quoted(tmp_video_);
    // a dead ffmpeg must fail the write, not kill the program
    std::signal(SIGPIPE, SIG_IGN);
    // ffmpeg inherits the signal mask: it must not inherit io::HandleInterrupts' blocking
    // (an interrupt in this instant ends the run without its cleanup; the next run does it)
    sigset_t interrupts, before;
    sigemptyset(&interrupts);
    for (const int s : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&interrupts, s);
    pthread_sigmask(SIG_UNBLOCK, &interrupts, &before);
    ffmpeg_ = popen(cmd.str().c_str(), "w");
    pthread_sigmask(SIG_SETMASK, &before, nullptr);
    if (!ffmpeg_) {
      // the folder made above goes too
      writer_.reset();
      std::error_code ec;
      if (!tmp_dir_.empty()) fs::remove_all(tmp_dir_, ec);
      throw UsageError("--video: cannot start ffmpeg");
    }
  }
}

FrameSink::~FrameSink() {
  // not committed: stop writing, then take the temporary outputs away
  writer_.reset();
  if (ffmpeg_) pclose(ffmpeg_);
  std::error_code ec;
  for (const std::string* t : {&tmp_video_, &tmp_dir_})
    if (!t->empty()) {
      fs::remove_all(*t, ec);
      io::ForgetTemporary(*t);
    }
}

void FrameSink::Write(render::Image image) {
  if (image.width != settings_.width || image.height != settings_.height)
    throw UsageError("a frame of " + std::to_string(image.width) + "x" +
                     std::to_string(image.height) + " for a recording of " +
                     std::to_string(settings_.width) + "x" + std::to_string(settings_.height));
  if (ffmpeg_ && std::fwrite(image.rgba.data(), 1, image.rgba.size(), ffmpeg_) != image.rgba.size())
    throw UsageError("--video: ffmpeg stopped taking frames (see its message above)");
  if (writer_) {
    char name[32];
    std::snprintf(name, sizeof name, "/%05d.png", frames_);
    writer_->Push(tmp_dir_ + name, std::move(image));
  }
  ++frames_;
}

void FrameSink::Commit() {
  Finish();
  Rename();
}

void FrameSink::Finish() {
  if (writer_) {
    writer_->Finish();
    writer_.reset();
  }
  if (ffmpeg_) {
    const int status = pclose(ffmpeg_);
    ffmpeg_ = nullptr;
    if (status != 0)
      throw UsageError("--video: ffmpeg failed (exit status " + std::to_string(status) + ")");
  }
}

void FrameSink::Rename() {
  if (!tmp_video_.empty()) {
    std::error_code ec;
    fs::rename(tmp_video_, settings_.video, ec);
    if (ec) throw UsageError(settings_.video + ": cannot write: " + ec.message());
    io::ForgetTemporary(tmp_video_);
    tmp_video_.clear();
  }
  if (!tmp_dir_.empty()) {
    std::error_code ec;
    fs::remove_all(settings_.frames_dir, ec);
    fs::rename(tmp_dir_, settings_.frames_dir, ec);
    if (ec) throw UsageError(settings_.frames_dir + ": cannot write: " + ec.message());
    io::ForgetTemporary(tmp_dir_);
    tmp_dir_.clear();
  }
}

FrameOutput::FrameOutput(const robot::RobotModel& model, const FrameSettings& settings,
                         const std::string& title)
    : settings_(settings),
      title_(title),
      builder_(model),
      camera_(scene::Camera::Preset(settings.view)) {
  // the outputs first: a bad path or no ffmpeg fails before EGL starts
  sink_ = std::make_unique<FrameSink>(settings_);
  egl_ = render::EglContext::Create();
  renderer_ = std::make_unique<render::Renderer>();
  target_ = std::make_unique<render::OffscreenTarget>(settings_.width, settings_.height, 4);
}

FrameOutput::~FrameOutput() {
  // not committed: the sink takes its temporaries away
  sink_.reset();
  // the GL objects go while the context is current
  target_.reset();
  renderer_.reset();
  egl_.reset();
}

void FrameOutput::Capture(const game::Session& session) {
  const auto t0 = std::chrono::steady_clock::now();
  builder_.Fill(session, scene::SceneOptions{}, &frame_);
  target_->Bind();
  renderer_->Draw(frame_, camera_, settings_.width, settings_.height);
  scene::Overlay overlay;
  char line[160];
  // what a viewer needs to read the picture: the time, who leads, the contact force
  const control::ControlStatus& st = session.Controller().Status();
  std::snprintf(line, sizeof line, "%s   t = %.2f s   robot %s, partner %s   contact %.1f N",
                title_.c_str(), session.Time(), std::string(control::ModeName(st.mode)).c_str(),
                std::string(scenarios::ModeName(session.Partner().mode)).c_str(),
                frame_.contact ? frame_.force_n : 0.0);
  const float h = std::max(12.0f, settings_.height / 40.0f);
  // at the bottom: the frozen banner takes the top
  overlay.texts.push_back({{0.6f * h, static_cast<float>(settings_.height) - 1.0f * h},
                           line,
                           {0.1f, 0.1f, 0.12f, 1.0f},
                           h,
                           0.0f});
  renderer_->DrawOverlay(overlay, settings_.width, settings_.height);
  sink_->Write(target_->Read());
  render_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void FrameOutput::Commit() {
  sink_->Commit();
}
void FrameOutput::Finish() {
  sink_->Finish();
}
void FrameOutput::Rename() {
  sink_->Rename();
}

}  // namespace sticky::app
