// The test scene against a committed picture (tests/data/golden), and a moved solid changing
// the picture only where it was and is.
#include "gl_test_util.h"
#include "test_scenes.h"

namespace sticky::render {
namespace {

namespace fs = std::filesystem;
using testing::GlTest;

constexpr int kWidth = 320, kHeight = 240;
using testing::ExpectMatchesGolden;

struct Box2 {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  bool Empty() const { return x1 < x0; }
  void Add(int x, int y) {
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
};

// the pixels a box solid covers: its corners projected (a box's outline is their hull)
void AddProjectedBox(const scene::Solid& s, const scene::Camera& camera, Box2* box) {
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d corner(i & 1 ? 0.5 : -0.5, i & 2 ? 0.5 : -0.5, i & 4 ? 0.5 : -0.5);
    Eigen::Vector3d px;
    ASSERT_TRUE(camera.Project(s.X_WS * corner.cwiseProduct(s.scale), kWidth, kHeight, &px));
    box->Add(static_cast<int>(std::floor(px.x())), static_cast<int>(std::floor(px.y())));
  }
}

using GoldenTest = GlTest;

TEST_F(GoldenTest, SceneMatchesGolden) {
  const scene::SceneFrame frame = testing::TestScene();
  const Image image = Render(frame, testing::TestCamera(), kWidth, kHeight);
  WritePng((testing::OutputDir() / "scene.png").string(), image);
  const DrawStats& stats = SharedRenderer().Stats();
  EXPECT_EQ(stats.solids, 5);
  EXPECT_EQ(stats.points, 300);
  EXPECT_EQ(stats.line_vertices, 2 * 60 + 2);
  ExpectMatchesGolden("scene", image);
}

TEST_F(GoldenTest, FrozenSceneMatchesGolden) {
  scene::SceneFrame frame = testing::TestScene();
  frame.frozen = true;
  frame.banner = "FROZEN: hand_speed 0.61 m/s > 0.6";
  const Image image = Render(frame, testing::TestCamera(), kWidth, kHeight);
  WritePng((testing::OutputDir() / "scene_frozen.png").string(), image);
  ExpectMatchesGolden("scene_frozen", image);
}

TEST_F(GoldenTest, MovingOneSolidChangesOnlyWhereItWasAndIs) {
  const scene::Camera camera = testing::TestCamera();
  const scene::SceneFrame before = testing::TestScene();
  scene::SceneFrame after = before;
  after.solids[0].X_WS.translation() += Eigen::Vector3d(-0.06, 0.1, 0.0);
  const Image a = Render(before, camera, kWidth, kHeight);
  const Image b = Render(after, camera, kWidth, kHeight);
  WritePng((testing::OutputDir() / "scene_moved.png").string(), b);

  Box2 changed;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const uint8_t* p = a.At(x, y);
      if (testing::Distance(b.At(x, y), p[0], p[1], p[2]) > 4) changed.Add(x, y);
    }
  }
  Box2 expected;
  AddProjectedBox(before.solids[0], camera, &expected);
  AddProjectedBox(after.solids[0], camera, &expected);
  ASSERT_FALSE(changed.Empty()) << "moving the box changed nothing";
  std::cout << "changed x " << changed.x0 << ".." << changed.x1 << ", y " << changed.y0 << ".."
            << changed.y1 << "; projected x " << expected.x0 << ".." << expected.x1 << ", y "
            << expected.y0 << ".." << expected.y1 << "\n";
  // the changed pixels are the two outlines' bounding box, give or take the edge's
  // antialiasing
  constexpr int kSlack = 2;
  EXPECT_NEAR(changed.x0, expected.x0, kSlack);
  EXPECT_NEAR(changed.x1, expected.x1, kSlack);
  EXPECT_NEAR(changed.y0, expected.y0, kSlack);
  EXPECT_NEAR(changed.y1, expected.y1, kSlack);
}

TEST_F(GoldenTest, RoundSolidsGetTheFacetsTheirSizeOnTheImageNeeds) {
  // one sphere at the scene's centre, a few pixels across and then most of the image high
  auto triangles = [&](double diameter) {
    scene::SceneFrame frame;
    frame.solids.push_back(testing::MakeSolid(scene::Primitive::kSphere, Eigen::Vector3d::Zero(),
                                              Eigen::Vector3d::Constant(diameter),
                                              {0.2f, 0.4f, 0.8f, 1.0f}));
    Render(frame, testing::TestCamera(), kWidth, kHeight);
    return SharedRenderer().Stats().triangles;
  };
  const int small = triangles(0.01), large = triangles(0.8);
  EXPECT_LT(small, 200) << "a sphere a few pixels across";
  EXPECT_GT(large, 1000) << "a sphere most of the image high";
  EXPECT_LT(small, large);
}

}  // namespace
}  // namespace sticky::render
