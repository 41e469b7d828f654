// Overlays: text inks its box and nothing else, rectangles fill exactly theirs, and the
// frozen banner (a red band) shows only on a frozen frame.
#include "gl_test_util.h"
#include "test_scenes.h"

namespace sticky::render {
namespace {

using testing::GlTest;

constexpr int kWidth = 320, kHeight = 240;

bool Dark(const uint8_t* p) {
  return p[0] < 110 && p[1] < 110 && p[2] < 110;
}
bool Red(const uint8_t* p) {
  return p[0] > 150 && p[1] < 70 && p[2] < 70;
}

using OverlayTest = GlTest;

TEST_F(OverlayTest, TextInksItsBoxAndNothingElse) {
  scene::Overlay overlay;
  scene::Text2D text;
  text.text = "Sticky Hands 42";
  text.at = {160.0f, 100.0f};
  text.height_px = 20.0f;
  text.align = 0.5f;
  overlay.texts.push_back(text);
  const Image image = Render(scene::SceneFrame{}, testing::TestCamera(), kWidth, kHeight, &overlay);
  WritePng((testing::OutputDir() / "overlay_text.png").string(), image);
  // ProggyClean advances ~0.54 of its height a character: the box, a few pixels generous
  const float half_w = 0.5f * 0.56f * text.height_px * static_cast<float>(text.text.size());
  const int x0 = static_cast<int>(text.at.x() - half_w) - 2;
  const int x1 = static_cast<int>(text.at.x() + half_w) + 2;
  const int y0 = static_cast<int>(text.at.y() - 0.5f * text.height_px) - 1;
  const int y1 = static_cast<int>(text.at.y() + 0.5f * text.height_px) + 1;
  int inside = 0, outside = 0, left_half = 0, right_half = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (!Dark(image.At(x, y))) continue;
      if (x >= x0 && x <= x1 && y >= y0 && y <= y1) {
        ++inside;
        ++(x < text.at.x() ? left_half : right_half);
      } else {
        ++outside;
      }
    }
  }
  EXPECT_GT(inside, 150) << "the text left too little ink";
  EXPECT_EQ(outside, 0) << "ink outside the text's box";
  // centred: about as much ink either side of the anchor
  EXPECT_GT(left_half, inside / 4);
  EXPECT_GT(right_half, inside / 4);
}

TEST_F(OverlayTest, RectanglesAndLinesFillTheirPlace) {
  scene::Overlay overlay;
  scene::Rect2D rect;
  rect.min = {20.0f, 30.0f};
  rect.max = {60.0f, 50.0f};
  rect.colour = {0.0f, 0.0f, 1.0f, 1.0f};
  overlay.rects.push_back(rect);
  scene::Line2D line;
  line.a = {100.0f, 200.0f};
  line.b = {300.0f, 200.0f};
  line.width_px = 4.0f;
  line.colour = {1.0f, 0.0f, 0.0f, 1.0f};
  overlay.lines.push_back(line);
  const Image image = Render(scene::SceneFrame{}, testing::TestCamera(), kWidth, kHeight, &overlay);
  EXPECT_EQ(testing::Distance(image.At(21, 31), 0, 0, 255), 0);
  EXPECT_EQ(testing::Distance(image.At(59, 49), 0, 0, 255), 0);
  EXPECT_GT(testing::Distance(image.At(61, 40), 0, 0, 255), 100);
  EXPECT_GT(testing::Distance(image.At(40, 51), 0, 0, 255), 100);
  EXPECT_EQ(testing::Distance(image.At(200, 199), 255, 0, 0), 0);
  EXPECT_EQ(testing::Distance(image.At(200, 200), 255, 0, 0), 0);
  EXPECT_GT(testing::Distance(image.At(200, 204), 255, 0, 0), 100);
  EXPECT_GT(testing::Distance(image.At(200, 195), 255, 0, 0), 100);
}

int RedInTopRows(const Image& image, int rows) {
  int red = 0;
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < image.width; ++x) red += Red(image.At(x, y)) ? 1 : 0;
  }
  return red;
}

TEST_F(OverlayTest, FrozenBannerOnlyWhenFrozen) {
  scene::SceneFrame frame = testing::TestScene();
  frame.lines.clear();  // the test scene's red ray is not the banner
  frame.banner = "FROZEN: joint_speed 3.2 rad/s > 3";
  const Image calm = Render(frame, testing::TestCamera(), kWidth, kHeight);
  frame.frozen = true;
  const Image frozen = Render(frame, testing::TestCamera(), kWidth, kHeight);
  WritePng((testing::OutputDir() / "overlay_frozen.png").string(), frozen);
  EXPECT_EQ(RedInTopRows(calm, 24), 0);
  // the band is red but for its text
  EXPECT_GT(RedInTopRows(frozen, 24), kWidth * 24 * 6 / 10);
  int white = 0;
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const uint8_t* p = frozen.At(x, y);
      white += p[0] > 200 && p[1] > 200 && p[2] > 200 ? 1 : 0;
    }
  }
  EXPECT_GT(white, 50) << "no banner text";
  // below the band the two pictures are the same
  for (int y = 40; y < kHeight; y += 7) {
    for (int x = 0; x < kWidth; x += 5) {
      const uint8_t* p = calm.At(x, y);
      ASSERT_EQ(testing::Distance(frozen.At(x, y), p[0], p[1], p[2]), 0) << x << "," << y;
    }
  }
}

}  // namespace
}  // namespace sticky::render
