// End-to-end tests of the pictures of headless runs: `play --frames/--size/--view/--video`
// and `render --load-memory` (the paper's Fig. 6). They render through EGL with no display
// (label gl); they skip, saying why, only where no EGL context can be had.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_program.h"
#include "sticky/render/offscreen.h"

namespace {

namespace fs = std::filesystem;
using sticky::testing::Describe;
using sticky::testing::ExpectOneLineError;
using sticky::testing::ReadFile;
using sticky::testing::RunResult;
using sticky::testing::WriteFile;

class Frames : public sticky::testing::ProgramTest {
 protected:
  Frames() : ProgramTest("sticky_frames_") {}
  void SetUp() override {
    ProgramTest::SetUp();
    // no display: the program (which inherits this) must render through EGL alone
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    try {
      sticky::render::EglContext::Create();
    } catch (const sticky::render::RenderError& e) {
      GTEST_SKIP() << "no EGL here, so no pictures: " << e.what();
    }
  }
  RunResult Run(const std::string& cmd, std::vector<std::string> args) const {
    args.insert(args.begin(), cmd);
    if (cmd == "play") args.push_back("--quiet");
    return sticky::testing::RunProgram(io_, args);
  }
  // the size in a PNG's header
  static std::pair<int, int> PngSize(const std::string& path) {
    const sticky::render::Image im = sticky::render::ReadPng(path);
    return {im.width, im.height};
  }
  // no temporary file left in the folder or the one above
  void ExpectNoTemporaries(const fs::path& d) const {
    for (const auto& p : {d, d.parent_path()}) {
      if (!fs::is_directory(p)) continue;
      for (const auto& e : fs::directory_iterator(p))
        EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos)
            << "left behind: " << e.path();
    }
  }
};

TEST_F(Frames, PlayWritesPngFramesAtTheRateOfSimulatedTime) {
  const RunResult r = Run("play", {"--scenario", "circle", "--seconds", "2", "--frames", "5",
                                   "--size", "160x120", "--out", P("out")});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  // 2 s at 5 Hz: ten frames, 00000 to 00009, each 160x120
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(P("out/frames")))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 10u);
  EXPECT_EQ(names.front(), "00000.png");
  EXPECT_EQ(names.back(), "00009.png");
  for (const auto& n : names) EXPECT_EQ(PngSize(P("out/frames/" + n)), std::make_pair(160, 120));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 10);
  ExpectNoTemporaries(P("out/frames"));
  // the game moved between frames: the first and the last differ
  const auto a = sticky::render::ReadPng(P("out/frames/00000.png"));
  const auto b = sticky::render::ReadPng(P("out/frames/00009.png"));
  EXPECT_NE(a.rgba, b.rgba);
}

TEST_F(Frames, TheLogIsTheSameWithFramesAsWithout) {
  // drawing reads the game and never changes it
  ASSERT_EQ(Run("play", {"--scenario", "circle", "--seconds", "2", "--out", P("a")}).rc, 0);
  ASSERT_EQ(Run("play", {"--scenario", "circle", "--seconds", "2", "--frames", "10", "--size",
                         "64x48", "--out", P("b")})
                .rc,
            0);
  EXPECT_EQ(ReadFile(P("a/log.csv")), ReadFile(P("b/log.csv")));
}

TEST_F(Frames, ViewsGiveDifferentPictures) {
  ASSERT_EQ(Run("play", {"--scenario", "circle", "--seconds", "0.2", "--frames", "5", "--size",
                         "96x64", "--view", "front", "--out", P("f")})
                .rc,
            0);
  ASSERT_EQ(Run("play", {"--scenario", "circle", "--seconds", "0.2", "--frames", "5", "--size",
                         "96x64", "--view", "top", "--out", P("t")})
                .rc,
            0);
  EXPECT_NE(ReadFile(P("f/frames/00000.png")), ReadFile(P("t/frames/00000.png")));
}

TEST_F(Frames, BadSizeViewAndFramesAreOneLineErrorsAndWriteNothing) {
  for (const char* size : {"12x10", "1280", "axb", "99999x10", "640x-1"}) {
    const RunResult r = Run("play", {"--scenario", "circle", "--seconds", "1", "--frames", "5",
                                     "--size", size, "--out", P("out")});
    ExpectOneLineError(r, {"--size"});
    EXPECT_FALSE(fs::exists(P("out/log.csv"))) << size;
  }
  ExpectOneLineError(
      Run("play", {"--scenario", "circle", "--frames", "5", "--view", "back", "--out", P("out")}),
      {"--view", "back"});
  ExpectOneLineError(Run("play", {"--scenario", "circle", "--frames", "0", "--out", P("out")}),
                     {"--frames"});
  ExpectOneLineError(Run("play", {"--scenario", "circle", "--frames", "nan", "--out", P("out")}),
                     {"--frames"});
}

TEST_F(Frames, VideoWithoutFfmpegSaysSoBeforeTheRun) {
  // no ffmpeg on the PATH the program sees
  const RunResult r =
      sticky::testing::RunProgram(io_,
                                  {"play", "--scenario", "circle", "--seconds", "86400", "--video",
                                   P("game.mp4"), "--out", P("out"), "--quiet"},
                                  {"PATH=" + P("empty-path")});
  ExpectOneLineError(r, {"--video", "ffmpeg"});
  EXPECT_FALSE(fs::exists(P("game.mp4")));
  EXPECT_FALSE(fs::exists(P("out/log.csv")));
}

TEST_F(Frames, VideoThroughFfmpegHoldsTheFrames) {
  bool have_ffmpeg = false;
  for (const char* dir : {"/usr/bin", "/usr/local/bin", "/bin"})
    have_ffmpeg = have_ffmpeg || access((std::string(dir) + "/ffmpeg").c_str(), X_OK) == 0;
  if (!have_ffmpeg) GTEST_SKIP() << "ffmpeg is not installed here (apt-get install ffmpeg)";
  const RunResult r = Run("play", {"--scenario", "circle", "--seconds", "1", "--video",
                                   P("game.mp4"), "--size", "64x48", "--out", P("out")});
  ASSERT_EQ(r.rc, 0) << Describe(r);
  // an MP4 (its first box is ftyp), 30 frames, no PNGs asked for, no temporaries
  const std::string mp4 = ReadFile(P("game.mp4"));
  ASSERT_GT(mp4.size(), 100u);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");
  EXPECT_EQ(nlohmann::json::parse(r.out)["frames"], 30);
  EXPECT_FALSE(fs::exists(P("out/frames")));
  ExpectNoTemporaries(P("game.mp4"));
  // an odd size cannot be H.264: refused before the run
  ExpectOneLineError(Run("play", {"--scenario", "circle", "--seconds", "86400", "--video",
                                  P("odd.mp4"), "--size", "65x48", "--out", P("out2")}),
                     {"--video", "65x48"});
}

TEST_F(Frames, AFailedRunLeavesThePreviousFramesAsTheyWere) {
  fs::create_directories(P("out/frames"));
  WriteFile(P("out/frames/00000.png"), "the previous run's frame");
  // a bad parameter fails before the run
  const RunResult r = Run(
      "play", {"--scenario", "circle", "--frames", "5", "--set", "offset=-1", "--out", P("out")});
  EXPECT_EQ(r.rc, 2) << Describe(r);
  EXPECT_EQ(ReadFile(P("out/frames/00000.png")), "the previous run's frame");
  ExpectNoTemporaries(P("out/frames"));
  // a good run replaces them whole
  ASSERT_EQ(Run("play", {"--scenario", "circle", "--seconds", "0.4", "--frames", "5", "--size",
                         "32x32", "--out", P("out")})
                .rc,
            0);
  EXPECT_EQ(PngSize(P("out/frames/00000.png")), std::make_pair(32, 32));
  EXPECT_FALSE(fs::exists(P("out/frames/00002.png")));
}

TEST_F(Frames, RenderDrawsASavedMemoryInTwoViews) {
  ASSERT_EQ(Run("play", {"--scenario", "circle", "--seconds", "20", "--save-memory", P("m.bin"),
                         "--out", P("out")})
                .rc,
            0);
  const RunResult both = Run("render", {"--load-memory", P("m.bin"), "--out", P("fig.png")});
  ASSERT_EQ(both.rc, 0) << Describe(both);
  EXPECT_EQ(PngSize(P("fig.png")), std::make_pair(1600, 800));
  EXPECT_NE(both.out.find("prototypes"), std::string::npos) << both.out;
  const RunResult one = Run("render", {"--load-memory", P("m.bin"), "--out", P("front.png"),
                                       "--view", "front", "--size", "640x480"});
  ASSERT_EQ(one.rc, 0) << Describe(one);
  EXPECT_EQ(PngSize(P("front.png")), std::make_pair(640, 480));
  ExpectNoTemporaries(P("fig.png"));
}

TEST_F(Frames, RenderRefusesABadMemoryAndABadOutput) {
  WriteFile(P("junk.bin"), "not a memory");
  ExpectOneLineError(Run("render", {"--load-memory", P("junk.bin"), "--out", P("fig.png")}),
                     {P("junk.bin")});
  EXPECT_FALSE(fs::exists(P("fig.png")));
  ASSERT_EQ(Run("play", {"--scenario", "circle", "--seconds", "2", "--save-memory", P("m.bin"),
                         "--out", P("out")})
                .rc,
            0);
  ExpectOneLineError(Run("render", {"--load-memory", P("m.bin"), "--out", P("no/such/fig.png")}),
                     {P("no/such/fig.png")});
  ExpectOneLineError(Run("render", {"--load-memory", P("m.bin"), "--view", "under"}), {"--view"});
  ExpectOneLineError(
      Run("render", {"--load-memory", P("m.bin"), "--out", P("f.png"), "--size", "100x100"}),
      {"--size"});
}

}  // namespace
