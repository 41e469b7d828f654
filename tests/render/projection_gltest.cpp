// Where the renderer draws a point is where Camera::Project says it is: small coloured
// spheres at known points, perspective and orthographic, from several sides.
#include "gl_test_util.h"
#include "test_scenes.h"

namespace sticky::render {
namespace {

using testing::GlTest;

constexpr int kWidth = 320, kHeight = 240;

struct Marker {
  Eigen::Vector3d p_W;
  int r, g, b;  // the pure colour (0 or 255 a channel)
};

void ExpectMarkersWhereProjected(const scene::Camera& camera, const std::string& label) {
  const std::vector<Marker> markers = {{{0.0, 0.0, 0.0}, 255, 0, 0},
                                       {{0.3, 0.2, -0.1}, 0, 255, 0},
                                       {{-0.25, -0.15, 0.2}, 0, 0, 255},
                                       {{0.2, -0.2, 0.25}, 255, 0, 255}};
  scene::SceneFrame frame;
  for (const Marker& m : markers) {
    frame.solids.push_back(testing::MakeSolid(scene::Primitive::kSphere, m.p_W,
                                              Eigen::Vector3d::Constant(0.05),
                                              {m.r / 255.0f, m.g / 255.0f, m.b / 255.0f, 1.0f}));
  }
  const Image image = GlTest::Render(frame, camera, kWidth, kHeight);
  WritePng((testing::OutputDir() / ("projection_" + label + ".png")).string(), image);
  for (const Marker& m : markers) {
    Eigen::Vector3d px;
    ASSERT_TRUE(camera.Project(m.p_W, kWidth, kHeight, &px));
    // the pixel Project names and its neighbours are the marker's hue: its channels well
    // lit, the others dark (the sphere is ~10 px across, shading dims it a little)
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = static_cast<int>(px.x()) + dx, y = static_cast<int>(px.y()) + dy;
        ASSERT_TRUE(x >= 0 && x < kWidth && y >= 0 && y < kHeight) << label;
        const uint8_t* c = image.At(x, y);
        for (int ch = 0; ch < 3; ++ch) {
          const int want = ch == 0 ? m.r : ch == 1 ? m.g : m.b;
          if (want > 0) {
            EXPECT_GT(c[ch], 120) << label << " marker at " << m.p_W.transpose() << " pixel " << x
                                  << "," << y << " channel " << ch;
          } else {
            EXPECT_LT(c[ch], 60) << label << " marker at " << m.p_W.transpose() << " pixel " << x
                                 << "," << y << " channel " << ch;
          }
        }
      }
    }
  }
}

using ProjectionTest = GlTest;

TEST_F(ProjectionTest, PerspectiveMarkersAtTheirProjection) {
  scene::Camera camera = testing::TestCamera();
  ExpectMarkersWhereProjected(camera, "perspective_three_quarter");
  camera.yaw = -1.2;
  camera.pitch = -0.3;
  camera.distance = 1.2;
  ExpectMarkersWhereProjected(camera, "perspective_low");
}

TEST_F(ProjectionTest, OrthographicMarkersAtTheirProjection) {
  scene::Camera camera = testing::TestCamera();
  camera.orthographic = true;
  camera.ortho_height = 0.8;
  ExpectMarkersWhereProjected(camera, "orthographic");
  camera.pitch = std::numbers::pi / 2;  // from straight above
  ExpectMarkersWhereProjected(camera, "orthographic_top");
}

}  // namespace
}  // namespace sticky::render
