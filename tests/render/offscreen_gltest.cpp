// The offscreen half: PNG files, the EGL context, the framebuffer's size and orientation,
// and the errors that say what went wrong.
#include <epoxy/gl.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>

#include "gl_test_util.h"

namespace sticky::render {
namespace {

namespace fs = std::filesystem;
using testing::GlTest;

Image Noise(int w, int h, uint32_t seed) {
  Image image;
  image.width = w;
  image.height = h;
  image.rgba.resize(4 * static_cast<size_t>(w) * h);
  std::mt19937 rng(seed);
  for (auto& byte : image.rgba) byte = static_cast<uint8_t>(rng() >> 24);
  return image;
}

TEST(PngTest, RoundTripIsExact) {
  const fs::path path = testing::OutputDir() / "round_trip.png";
  const Image image = Noise(37, 23, 7);
  WritePng(path.string(), image);
  const Image back = ReadPng(path.string());
  EXPECT_EQ(back.width, 37);
  EXPECT_EQ(back.height, 23);
  EXPECT_EQ(back.rgba, image.rgba);
  // nothing but the file itself is left beside it
  for (const auto& entry : fs::directory_iterator(path.parent_path())) {
    EXPECT_EQ(entry.path().string().find("round_trip.png.tmp"), std::string::npos) << entry.path();
  }
}

TEST(PngTest, WriteIntoAMissingFolderThrowsNamingThePathAndLeavesNothing) {
  const fs::path dir = testing::OutputDir() / "no_such_folder";
  fs::remove_all(dir);
  const std::string path = (dir / "x.png").string();
  try {
    WritePng(path, Noise(4, 4, 1));
    FAIL() << "WritePng into a missing folder did not throw";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
}

TEST(PngTest, AFailedWriteKeepsTheOldFile) {
  const fs::path path = testing::OutputDir() / "kept.png";
  const Image old = Noise(5, 5, 2);
  WritePng(path.string(), old);
  Image bad;
  bad.width = 3;
  bad.height = 3;  // and no pixels
  EXPECT_THROW(WritePng(path.string(), bad), RenderError);
  EXPECT_EQ(ReadPng(path.string()).rgba, old.rgba);
}

TEST(PngTest, ReadingANonPngThrowsNamingThePath) {
  const fs::path path = testing::OutputDir() / "not_a.png";
  std::ofstream(path) << "these are not the pixels you are looking for\n";
  try {
    ReadPng(path.string());
    FAIL() << "ReadPng of a text file did not throw";
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(ReadPng((testing::OutputDir() / "absent.png").string()), RenderError);
}

using OffscreenTest = GlTest;

TEST_F(OffscreenTest, ContextIsCoreProfileWithNoDisplay) {
  EXPECT_EQ(std::getenv("DISPLAY"), nullptr);
  std::string why;
  const std::string description = testing::SharedContext(&why)->Describe();
  std::cout << "context: " << description << "\n";
  EXPECT_EQ(description.rfind("OpenGL ", 0), 0u) << description;
  EXPECT_GE(epoxy_gl_version(), 33);
}

TEST_F(OffscreenTest, ReadGivesTheSizeAndTheTopRowFirst) {
  OffscreenTarget target(64, 48, 4);
  EXPECT_EQ(target.Width(), 64);
  EXPECT_EQ(target.Height(), 48);
  target.Bind();
  glDisable(GL_SCISSOR_TEST);
  glClearColor(0.0f, 0.0f, 1.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  // GL's y runs up: rows 24..47 from the bottom are the picture's top half
  glEnable(GL_SCISSOR_TEST);
  glScissor(0, 24, 64, 24);
  glClearColor(1.0f, 0.0f, 0.0f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT);
  glDisable(GL_SCISSOR_TEST);
  const Image image = target.Read();
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 48);
  ASSERT_EQ(image.rgba.size(), 64u * 48u * 4u);
  for (int y : {0, 10, 23}) EXPECT_EQ(testing::Distance(image.At(5, y), 255, 0, 0), 0) << y;
  for (int y : {24, 40, 47}) EXPECT_EQ(testing::Distance(image.At(60, y), 0, 0, 255), 0) << y;
}

TEST_F(OffscreenTest, BadSizesThrow) {
  EXPECT_THROW(OffscreenTarget(0, 10), RenderError);
  EXPECT_THROW(OffscreenTarget(10, -1), RenderError);
  EXPECT_THROW(OffscreenTarget(1 << 20, 4), RenderError);
  try {
    OffscreenTarget target(0, 0);
  } catch (const RenderError& e) {
    EXPECT_NE(std::string(e.what()).find("0 x 0"), std::string::npos) << e.what();
  }
  scene::SceneFrame frame;
  EXPECT_THROW(SharedRenderer().Draw(frame, scene::Camera{}, 0, 100), RenderError);
  EXPECT_THROW(SharedRenderer().DrawOverlay(scene::Overlay{}, 100, 0), RenderError);
  // and the context is still good after them
  OffscreenTarget fine(8, 8, 0);
  fine.Bind();
  SharedRenderer().Draw(frame, scene::Camera{}, 8, 8);
  EXPECT_EQ(fine.Read().width, 8);
}

}  // namespace
}  // namespace sticky::render
