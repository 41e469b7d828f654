// Pictures of the game itself: the cloud's cached layer against drawing it afresh, the
// robot at home and a known memory against goldens, and a played game's bodies found in
// the picture where the simulation says they are.
#include <cmath>
#include <numbers>
#include <string>

#include "eigen_matchers.h"
#include "gl_test_util.h"
#include "humanoid.h"
#include "sticky/game/session.h"
#include "sticky/scenarios/scenario.h"
#include "sticky/scene/builder.h"
#include "test_scenes.h"

namespace sticky::render {
namespace {

using testing::GlTest;
using testing::IsNear;
constexpr int kWidth = 320, kHeight = 240;
const std::string kAssets = std::string(STICKY_SOURCE_DIR) + "/assets";

// -- the cloud's layer

using CloudCacheTest = GlTest;

TEST_F(CloudCacheTest, AWarmFrameEqualsAColdOne) {
  Renderer& r = SharedRenderer();
  r.SetCloudCache(true);
  const scene::SceneFrame frame = testing::TestScene(2000);
  const scene::Camera camera = testing::TestCamera();
  OffscreenTarget target(kWidth, kHeight, 4);
  target.Bind();
  r.SetCloudCache(false);  // forgets the layer: the next frame draws it
  r.SetCloudCache(true);
  r.Draw(frame, camera, kWidth, kHeight);
  EXPECT_FALSE(r.Stats().cloud_cached);
  const Image cold = target.Read();
  r.Draw(frame, camera, kWidth, kHeight);
  EXPECT_TRUE(r.Stats().cloud_cached);
  EXPECT_EQ(r.Stats().points, 2000);
  const Image warm = target.Read();
  const testing::Difference d = testing::Compare(cold, warm);
  EXPECT_LE(d.max, testing::kMaxChannelDifference);
  EXPECT_LE(d.mean, testing::kMeanChannelDifference);
  EXPECT_EQ(d.max, 0) << "the layer is copied sample for sample";
  // and the cached frame is the scene's golden (drawn by another target of the same size)
  testing::ExpectMatchesGolden("scene", Render(testing::TestScene(), camera, kWidth, kHeight));
}

// the shared renderer, its cache on, with the test scene's cloud drawn twice into a 4x target
// (the second frame should come from the layer)
struct WarmCloud {
  Renderer& r;
  scene::SceneFrame frame = testing::TestScene(2000);
  scene::Camera camera = testing::TestCamera();
  OffscreenTarget target{kWidth, kHeight, 4};
  explicit WarmCloud(Renderer& renderer) : r(renderer) {
    r.SetCloudCache(true);
    target.Bind();
    r.Draw(frame, camera, kWidth, kHeight);
    r.Draw(frame, camera, kWidth, kHeight);
  }
};

TEST_F(CloudCacheTest, MovingOnePointOrTheCameraChangesThePicture) {
  WarmCloud w(SharedRenderer());
  Renderer& r = w.r;
  scene::SceneFrame& frame = w.frame;
  scene::Camera& camera = w.camera;
  OffscreenTarget& target = w.target;
  ASSERT_TRUE(r.Stats().cloud_cached);
  const Image before = target.Read();

  // one point moved well clear of everything else, to where the picture is background
  frame.prototypes.points[7].p = Eigen::Vector3f(-0.62f, 0.55f, 0.0f);
  frame.prototypes.points[7].rgba = testing::Pack(0.0f, 0.0f, 0.0f);
  r.Draw(frame, camera, kWidth, kHeight);
  EXPECT_FALSE(r.Stats().cloud_cached);
  const Image moved = target.Read();
  Eigen::Vector3d px;
  ASSERT_TRUE(camera.Project(frame.prototypes.points[7].p.cast<double>(), kWidth, kHeight, &px));
  const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
  ASSERT_TRUE(x >= 0 && x < kWidth && y >= 0 && y < kHeight);
  EXPECT_GT(testing::Distance(before.At(x, y), 0, 0, 0), 150) << "background before";
  EXPECT_LT(testing::Distance(moved.At(x, y), 0, 0, 0), 60) << "the black point after";

  // the camera turned a little: the cloud is drawn again and the picture moves
  camera.Orbit(0.05, 0.0);
  r.Draw(frame, camera, kWidth, kHeight);
  EXPECT_FALSE(r.Stats().cloud_cached);
  const Image turned = target.Read();
  EXPECT_GT(testing::Compare(moved, turned).mean, 1.0);
}

TEST_F(CloudCacheTest, AMovingCameraDrawsTheCloudStraightAsTheLayerWould) {
  WarmCloud w(SharedRenderer());
  Renderer& r = w.r;
  scene::SceneFrame& frame = w.frame;
  scene::Camera& camera = w.camera;
  OffscreenTarget& target = w.target;
  ASSERT_TRUE(r.Stats().cloud_cached);
  // turning frame after frame, one point moving on the second turn: straight in, every
  // point drawn, each picture the one a layer drawn for that camera and cloud gives
  std::vector<scene::Camera> turns;
  std::vector<scene::SceneFrame> frames;
  std::vector<Image> straight;
  for (int turn = 0; turn < 3; ++turn) {
    camera.Orbit(0.04, 0.01);
    if (turn == 1) frame.prototypes.points[7].p = Eigen::Vector3f(-0.62f, 0.55f, 0.0f);
    r.Draw(frame, camera, kWidth, kHeight);
    EXPECT_TRUE(r.Stats().cloud_direct) << "turn " << turn;
    EXPECT_FALSE(r.Stats().cloud_cached);
    EXPECT_EQ(r.Stats().cloud_points_drawn, 2000);
    turns.push_back(camera);
    frames.push_back(frame);
    straight.push_back(target.Read());
  }
  r.SetCloudCache(false);
  for (size_t turn = 0; turn < turns.size(); ++turn) {
    r.Draw(frames[turn], turns[turn], kWidth, kHeight);
    EXPECT_FALSE(r.Stats().cloud_direct);
    EXPECT_EQ(testing::Compare(straight[turn], target.Read()).max, 0) << "turn " << turn;
  }
  r.SetCloudCache(true);
  // a turn, then held still: straight in for the turn and the frame after it (a drag's
  // pause), then the layer drawn once and reused
  r.Draw(frame, camera, kWidth, kHeight);
  camera.Orbit(-0.04, 0.0);
  const bool direct[] = {true, true, false, false};
  const bool cached[] = {false, false, false, true};
  for (int still = 0; still < 4; ++still) {
    r.Draw(frame, camera, kWidth, kHeight);
    EXPECT_EQ(r.Stats().cloud_direct, direct[still]) << "frame " << still;
    EXPECT_EQ(r.Stats().cloud_cached, cached[still]) << "frame " << still;
  }
  EXPECT_EQ(r.Stats().cloud_points_drawn, 0);
}

TEST_F(CloudCacheTest, APatchedLayerEqualsOneDrawnAfresh) {
  Renderer& r = SharedRenderer();
  r.SetCloudCache(true);
  scene::SceneFrame frame = testing::TestScene(2000);
  const scene::Camera camera = testing::TestCamera();
  OffscreenTarget target(kWidth, kHeight, 4);
  target.Bind();
  r.Draw(frame, camera, kWidth, kHeight);
  std::vector<scene::CloudPoint>& points = frame.prototypes.points;
  // what a learner's step does to its heap-ordered memory, a few times over
  auto change = [&](int step) {
    const size_t n = points.size();
    switch (step % 4) {
      case 0:  // a prototype merged: moved a little and recoloured
        points[(37 * static_cast<size_t>(step)) % n].p += Eigen::Vector3f(0.004f, -0.003f, 0.0f);
        points[(37 * static_cast<size_t>(step)) % n].rgba = testing::Pack(0.9f, 0.8f, 0.1f);
        break;
      case 1:  // one deleted: the last one takes its place
        points[(101 * static_cast<size_t>(step)) % n] = points.back();
        points.pop_back();
        break;
      case 2:  // one added
        points.push_back(points[5]);
        points.back().p = Eigen::Vector3f(0.1f, 0.2f, 0.05f + 0.01f * static_cast<float>(step));
        points.back().v = Eigen::Vector3f(0.01f, 0.0f, 0.0f);
        break;
      default:  // reordered only: the picture stays as it is
        std::swap(points[11], points[(13 * static_cast<size_t>(step)) % n]);
        break;
    }
  };
  for (int step = 0; step < 8; ++step) {
    change(step);
    r.Draw(frame, camera, kWidth, kHeight);
    EXPECT_FALSE(r.Stats().cloud_cached);
    EXPECT_TRUE(r.Stats().cloud_patched) << "step " << step;
    EXPECT_LT(r.Stats().cloud_points_drawn, 400) << "step " << step;
    const Image patched = target.Read();
    r.SetCloudCache(false);
    r.Draw(frame, camera, kWidth, kHeight);
    EXPECT_FALSE(r.Stats().cloud_patched);
    EXPECT_EQ(r.Stats().cloud_points_drawn, static_cast<int>(points.size()));
    r.SetCloudCache(true);
    const Image fresh = target.Read();
    EXPECT_EQ(testing::Compare(fresh, patched).max, 0) << "step " << step;
    if (step == 0) WritePng((testing::OutputDir() / "cloud_patched.png").string(), patched);
  }
  // more patches than the stencil has values (it is cleared when they run out)
  for (int step = 0; step < 300; ++step) {
    points[static_cast<size_t>(step * 7) % points.size()].p.x() += step % 2 ? -0.002f : 0.002f;
    r.Draw(frame, camera, kWidth, kHeight);
    ASSERT_TRUE(r.Stats().cloud_patched);
  }
  const Image patched = target.Read();
  r.SetCloudCache(false);
  r.Draw(frame, camera, kWidth, kHeight);
  r.SetCloudCache(true);
  EXPECT_EQ(testing::Compare(target.Read(), patched).max, 0) << "after 300 patches";
  // a larger change draws it all again
  for (size_t i = 0; i < points.size(); i += 2) points[i].p.y() += 0.01f;
  r.Draw(frame, camera, kWidth, kHeight);
  EXPECT_FALSE(r.Stats().cloud_patched);
  EXPECT_EQ(r.Stats().cloud_points_drawn, static_cast<int>(points.size()));
}

// -- the game

class GameGlTest : public GlTest {
 protected:
  GameGlTest() : model_(sticky::testing::Humanoid()) {}
  game::SessionConfig Config() const {
    game::SessionConfig c;
    c.scenario = scenarios::LoadScenario(kAssets + "/scenarios/circle.toml");
    return c;
  }
  // the centre of the first shape of a link (W), from the frame's robot solids
  Eigen::Vector3d ShapeCentre(const scene::SceneBuilder& b, const scene::SceneFrame& f,
                              const std::string& link) const {
    const int index = model_.LinkIndex(link);
    for (size_t i = 0; i < b.Shapes().size(); ++i) {
      if (b.Shapes()[i].link == index) return f.solids.at(i).X_WS.translation();
    }
    ADD_FAILURE() << link << " has no shape";
    return Eigen::Vector3d::Zero();
  }
  robot::RobotModel model_;
};

scene::SceneOptions Nothing() {
  scene::SceneOptions o;
  o.robot = o.partner = o.prototypes = o.knots = o.predicted = o.gaze = o.force = o.workspace =
      o.grid = false;
  return o;
}

TEST_F(GameGlTest, TheRobotAtHomeFromTheFrontMatchesGolden) {
  const game::Session session(model_, Config());
  scene::SceneBuilder builder(model_);
  scene::SceneOptions o = Nothing();
  o.robot = true;
  scene::SceneFrame frame;
  builder.Fill(session, o, &frame);
  ASSERT_EQ(frame.solids.size(), builder.Shapes().size()) << "the robot only";
  scene::Camera camera = scene::Camera::Preset(scene::ViewPreset::kFront);
  camera.target = {0.0, 0.1, 0.0};
  camera.distance = 2.6;
  const Image image = Render(frame, camera, kWidth, kHeight);
  WritePng((testing::OutputDir() / "robot_home.png").string(), image);
  testing::ExpectMatchesGolden("robot_home", image);
}

TEST_F(GameGlTest, AKnownMemoryFromTheFrontMatchesGolden) {
  learning::Learner learner(game::SessionConfig::GameLearnerParams());
  // a loop in front of the left shoulder, in the image plane of the front view, its radius
  // breathing so the memory holds more than one ring
  const Eigen::Vector3d centre(0.15, 0.3, 0.35);
  constexpr int kSamples = 1200, kPerLoop = 40;
  for (int i = 0; i < kSamples; ++i) {
    const double a = 2.0 * std::numbers::pi * i / kPerLoop;
    const double radius = 0.10 + 0.03 * std::sin(2.0 * std::numbers::pi * i / (7.3 * kPerLoop));
    learner.Observe(centre + Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a),
                                             0.02 * std::sin(3.0 * a)));
  }
  scene::SceneBuilder builder(model_);
  scene::SceneOptions o = Nothing();
  o.prototypes = true;
  scene::SceneFrame frame;
  builder.FillMemory(learner, o, &frame);
  std::cout << frame.prototypes.points.size() << " prototypes\n";
  ASSERT_GT(frame.prototypes.points.size(), 20u);
  EXPECT_TRUE(frame.solids.empty());
  EXPECT_TRUE(frame.lines.empty());
  scene::Camera camera = scene::Camera::Preset(scene::ViewPreset::kFront);
  camera.target = centre;
  camera.orthographic = true;
  camera.ortho_height = 0.36;
  const Image image = Render(frame, camera, kWidth, kHeight);
  WritePng((testing::OutputDir() / "memory_front.png").string(), image);
  testing::ExpectMatchesGolden("memory_front", image);
}

// the colours: the partner's skin is warm (red well above blue), the robot a grey-blue
// (blue at least red), the background its own
bool IsSkin(const uint8_t* p) {
  return p[0] > p[2] + 30;
}
bool IsRobot(const uint8_t* p) {
  return p[2] + 6 >= p[0] && testing::Distance(p, 237, 240, 245) > 12;
}

TEST_F(GameGlTest, APlayedGameShowsTheBodiesWhereTheSimulationSaysTheyAre) {
  game::Session session(model_, Config());
  while (session.Time() < 3.0) session.Step();
  scene::SceneBuilder builder(model_);
  scene::SceneOptions o;
  o.prototypes = o.knots = o.predicted = o.gaze = o.force = o.workspace = false;
  scene::SceneFrame frame;
  builder.Fill(session, o, &frame);
  const scene::Camera camera = scene::Camera::Preset(scene::ViewPreset::kThreeQuarter);
  const Image image = Render(frame, camera, kWidth, kHeight);
  WritePng((testing::OutputDir() / "game_3s.png").string(), image);

  auto pixel = [&](const Eigen::Vector3d& p_W, const char* what) -> const uint8_t* {
    Eigen::Vector3d px;
    EXPECT_TRUE(camera.Project(p_W, kWidth, kHeight, &px)) << what;
    const int x = static_cast<int>(px.x()), y = static_cast<int>(px.y());
    EXPECT_TRUE(x >= 0 && x < kWidth && y >= 0 && y < kHeight) << what << " off the picture";
    const uint8_t* c = image.At(std::clamp(x, 0, kWidth - 1), std::clamp(y, 0, kHeight - 1));
    std::cout << what << " at (" << x << ", " << y << "): " << int{c[0]} << " " << int{c[1]} << " "
              << int{c[2]} << "\n";
    return c;
  };
  const Eigen::Vector3d hand = session.Hand().Position();
  EXPECT_THAT(hand, IsNear(frame.partner_W, 1e-9));
  EXPECT_TRUE(IsSkin(pixel(hand, "the partner's hand")));
  EXPECT_TRUE(IsRobot(pixel(ShapeCentre(builder, frame, "head"), "the robot's head")));
  // the palm touches the partner's hand: one of the two is in front
  const uint8_t* palm = pixel(ShapeCentre(builder, frame, "l_palm"), "the palm");
  EXPECT_TRUE(IsRobot(palm) || IsSkin(palm));
  // high above the robot's right shoulder, nothing
  const uint8_t* empty = pixel(Eigen::Vector3d(-0.4, 0.9, 0.0), "empty space");
  EXPECT_LT(testing::Distance(empty, 237, 240, 245), 4);
}

}  // namespace
}  // namespace sticky::render
