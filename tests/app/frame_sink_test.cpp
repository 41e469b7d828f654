// Where frames go (app::FrameSink, shared by `play --frames` and the window's Record panel):
// PNGs in place only at the commit, a sink dropped without a commit leaves the old frames,
// an mp4 through ffmpeg (when installed), and a clear message without ffmpeg.
#include "sticky/app/frame_output.h"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sticky/app/cli_common.h"
#include "sticky/render/offscreen.h"

namespace {

namespace fs = std::filesystem;
using sticky::app::FrameSettings;
using sticky::app::FrameSink;
using sticky::app::UsageError;

class FrameSinkTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sticky_frame_sink_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static sticky::render::Image Picture(int w, int h, uint8_t shade) {
    sticky::render::Image im;
    im.width = w;
    im.height = h;
    im.rgba.assign(static_cast<size_t>(w) * h * 4, shade);
    return im;
  }
  FrameSettings Settings() const {
    FrameSettings s;
    s.hz = 30;
    s.width = 32;
    s.height = 24;
    return s;
  }
  size_t Files(const std::string& dir) const {
    return static_cast<size_t>(std::distance(fs::directory_iterator(dir), {}));
  }
  fs::path dir_;
};

TEST_F(FrameSinkTest, PngsAreInPlaceAtTheCommit) {
  const std::string frames = Path("frames");
  fs::create_directories(frames);
  std::ofstream(frames + "/old.txt") << "an older run";
  FrameSettings s = Settings();
  s.frames_dir = frames;
  {
    FrameSink sink(s);
    for (int i = 0; i < 3; ++i) sink.Write(Picture(32, 24, static_cast<uint8_t>(40 * i)));
    EXPECT_EQ(sink.Frames(), 3);
    EXPECT_TRUE(fs::exists(frames + "/old.txt")) << "the old frames until the commit";
    sink.Commit();
  }
  EXPECT_FALSE(fs::exists(frames + "/old.txt"));
  ASSERT_EQ(Files(frames), 3u);
  const sticky::render::Image second = sticky::render::ReadPng(frames + "/00001.png");
  EXPECT_EQ(second.width, 32);
  EXPECT_EQ(second.At(5, 5)[0], 40);
  EXPECT_EQ(Files(dir_.string()), 1u) << "no temporary folder left";
}

TEST_F(FrameSinkTest, ASinkNotCommittedLeavesTheOldFrames) {
  const std::string frames = Path("frames");
  fs::create_directories(frames);
  std::ofstream(frames + "/old.txt") << "an older run";
  FrameSettings s = Settings();
  s.frames_dir = frames;
  {
    FrameSink sink(s);
    sink.Write(Picture(32, 24, 9));
    EXPECT_THROW(sink.Write(Picture(30, 24, 9)), UsageError) << "a frame of another size";
  }
  EXPECT_TRUE(fs::exists(frames + "/old.txt"));
  EXPECT_EQ(Files(frames), 1u);
  EXPECT_EQ(Files(dir_.string()), 1u) << "no temporary folder left";
}

// (without ffmpeg: the next test, which hides it)
TEST_F(FrameSinkTest, AnMp4ThroughFfmpeg) {
  FrameSettings s = Settings();
  s.video = Path("video.mp4");
  // scripts/setup.sh installs ffmpeg (CI has it): this skips only on a machine set up otherwise
  if (sticky::app::FindFfmpeg().empty())
    GTEST_SKIP() << "ffmpeg is not installed (apt-get install ffmpeg, or scripts/setup.sh): "
                    "no mp4 to write here";
  {
    FrameSink sink(s);
    for (int i = 0; i < 10; ++i) sink.Write(Picture(32, 24, static_cast<uint8_t>(20 * i)));
    EXPECT_FALSE(fs::exists(s.video)) << "in place only at the commit";
    sink.Commit();
  }
  EXPECT_GT(fs::file_size(s.video), 100u);
  EXPECT_EQ(Files(dir_.string()), 1u);
}

TEST_F(FrameSinkTest, WithoutFfmpegAnMp4IsRefusedAndNothingIsWritten) {
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", Path("empty").c_str(), 1);  // no ffmpeg on it
  FrameSettings s = Settings();
  s.video = Path("video.mp4");
  try {
    FrameSink sink(s);
    ADD_FAILURE() << "an mp4 without ffmpeg";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("ffmpeg is not installed"), std::string::npos) << e.what();
  }
  setenv("PATH", saved.c_str(), 1);
  EXPECT_EQ(Files(dir_.string()), 0u);
}

}  // namespace
