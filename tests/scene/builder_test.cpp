// The scene builder on real games: the robot's shapes where the world's frames put them, the
// partner's hand and arm, the force arrow, the prototype cloud, the predicted path, the
// frozen banner after a shove, each view switch, and a frame refilled in place.
#include "sticky/scene/builder.h"
#include "humanoid.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "eigen_matchers.h"

namespace sticky::scene {
namespace {

using sticky::testing::IsNear;

const std::string kAssets = std::string(STICKY_SOURCE_DIR) + "/assets";

game::SessionConfig Config(const std::string& scenario) {
  game::SessionConfig c;
  c.scenario = scenarios::LoadScenario(kAssets + "/scenarios/" + scenario + ".toml");
  return c;
}

SceneOptions Nothing() {
  SceneOptions o;
  o.robot = o.partner = o.prototypes = o.knots = o.predicted = o.gaze = o.force = o.workspace =
      o.grid = false;
  return o;
}

double Luminance(uint32_t rgba) {
  const double r = (rgba & 0xff) / 255.0, g = (rgba >> 8 & 0xff) / 255.0,
               b = (rgba >> 16 & 0xff) / 255.0;
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

Eigen::Vector3d End(const Solid& s, double sign) {
  return s.X_WS * Eigen::Vector3d(0, 0, 0.5 * sign * s.scale.z());
}

bool Same(const SceneFrame& a, const SceneFrame& b) {
  if (a.t != b.t || a.frozen != b.frozen || a.banner != b.banner || a.hand_W != b.hand_W ||
      a.partner_W != b.partner_W || a.has_partner != b.has_partner || a.contact != b.contact ||
      a.contact_W != b.contact_W || a.force_n != b.force_n)
    return false;
  if (a.solids.size() != b.solids.size() || a.lines.size() != b.lines.size() ||
      a.prototypes.points.size() != b.prototypes.points.size())
    return false;
  for (size_t i = 0; i < a.solids.size(); ++i) {
    const Solid &x = a.solids[i], &y = b.solids[i];
    if (x.shape != y.shape || !x.X_WS.isApprox(y.X_WS, 0.0) || x.scale != y.scale ||
        x.colour != y.colour)
      return false;
  }
  for (size_t i = 0; i < a.lines.size(); ++i) {
    const Polyline &x = a.lines[i], &y = b.lines[i];
    if (x.points != y.points || x.colour != y.colour || x.width_px != y.width_px ||
        x.segments != y.segments || x.on_top != y.on_top)
      return false;
  }
  for (size_t i = 0; i < a.prototypes.points.size(); ++i) {
    const CloudPoint &x = a.prototypes.points[i], &y = b.prototypes.points[i];
    if (x.p != y.p || x.v != y.v || x.rgba != y.rgba) return false;
  }
  return true;
}

// one circle game, 14 s in (past the 5 s delay buffer and a lap: blended prototypes) and in
// contact, shared by the tests of a process (gtest_discover_tests runs each in its own)
class BuilderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = std::make_unique<robot::RobotModel>(sticky::testing::Humanoid());
    session_ = std::make_unique<game::Session>(*model_, Config("circle"));
    while (session_->Time() < 14.0) session_->Step();
    while (!session_->Contact().in_contact && session_->Time() < 17.0) session_->Step();
  }
  static void TearDownTestSuite() {
    session_.reset();
    model_.reset();
  }
  SceneFrame Fill(const SceneOptions& o) {
    SceneFrame f;
    builder_.Fill(*session_, o, &f);
    return f;
  }
  static size_t RobotShapes() {
    size_t n = 0;
    for (const robot::Link& l : model_->Links())
      n += l.visuals.empty() ? l.collisions.size() : l.visuals.size();
    return n;
  }

  static std::unique_ptr<robot::RobotModel> model_;
  static std::unique_ptr<game::Session> session_;
  SceneBuilder builder_{*model_};
};
std::unique_ptr<robot::RobotModel> BuilderTest::model_;
std::unique_ptr<game::Session> BuilderTest::session_;

TEST(Colours, PackAndTheBlendRamp) {
  EXPECT_EQ(PackRgba(Colour(1, 0, 0, 1)), 0xff0000ffu);
  EXPECT_EQ(PackRgba(Colour(0, 1, 0, 0)), 0x0000ff00u);
  EXPECT_EQ(PackRgba(Colour(0, 0, 1, 1)), 0xffff0000u);
  EXPECT_EQ(PackRgba(Colour(2, -1, 0.5f, 1)), 0xff8000ffu);  // clamped, rounded
  // dark blue at 0, yellow at the top and above it, brighter all along
  const Colour lo = BlendColour(0), hi = BlendColour(64);
  EXPECT_GT(lo.z(), lo.x() + 0.3f);
  EXPECT_LT(lo.head<3>().sum(), 1.0f);
  EXPECT_GT(hi.x(), 0.9f);
  EXPECT_GT(hi.y(), 0.8f);
  EXPECT_LT(hi.z(), 0.3f);
  EXPECT_EQ(BlendColour(1000), hi);
  EXPECT_EQ(BlendColour(8, 16), BlendColour(32, 64));
  const Colour mid = BlendColour(21);  // a third of the way: cyan
  EXPECT_GT(mid.y(), 0.6f);
  EXPECT_GT(mid.z(), 0.6f);
  double last = -1.0;
  for (uint32_t n = 0; n <= 64; ++n) {
    const double l = Luminance(PackRgba(BlendColour(n)));
    EXPECT_GE(l, last - 1e-3) << n;  // a byte's rounding at most
    last = l;
    EXPECT_EQ(BlendColour(n)[3], 1.0f);
  }
}

TEST_F(BuilderTest, OneSolidPerRobotShapePosedByTheWorldsFrames) {
  SceneOptions o = Nothing();
  o.robot = true;
  const SceneFrame f = Fill(o);
  ASSERT_EQ(f.solids.size(), RobotShapes());
  ASSERT_EQ(builder_.Shapes().size(), RobotShapes());
  const robot::LinkFrames X_WL = session_->World().Frames();
  for (size_t i = 0; i < f.solids.size(); ++i) {
    const LinkShape& ls = builder_.Shapes()[i];
    const Eigen::Isometry3d X_WS = X_WL[static_cast<size_t>(ls.link)] * ls.X_LS;
    EXPECT_THAT(f.solids[i].X_WS, IsNear(X_WS, 1e-12)) << i;
    EXPECT_EQ(f.solids[i].shape, ls.shape);
  }
  // the palm centre is a frame without shapes: its solid is the palm's box, half its
  // thickness behind the centre along the palm's normal (the URDF's 0.0125 m)
  const int palm = model_->LinkIndex("l_palm"), center = model_->LinkIndex("l_palm_center");
  const auto it = std::find_if(builder_.Shapes().begin(), builder_.Shapes().end(),
                               [&](const LinkShape& s) { return s.link == palm; });
  ASSERT_NE(it, builder_.Shapes().end());
  const Solid& box = f.solids[static_cast<size_t>(it - builder_.Shapes().begin())];
  EXPECT_EQ(box.shape, Primitive::kBox);
  EXPECT_THAT(box.scale, IsNear(Eigen::Vector3d(0.08, 0.10, 0.025), 1e-13));
  const Eigen::Isometry3d& X_WC = X_WL[static_cast<size_t>(center)];
  EXPECT_NEAR((box.X_WS.translation() - X_WC.translation()).norm(), 0.0125, 1e-9);
  // the frame's palm centre is the controller's, one step old at most
  EXPECT_THAT(f.hand_W, IsNear(X_WC.translation(), 0.002));
  EXPECT_EQ(f.t, session_->Time());
  // a URDF cylinder (the upper arm, along the link's -y) keeps its radius and length
  const int upper = model_->LinkIndex("l_upper_arm");
  for (size_t i = 0; i < f.solids.size(); ++i)
    if (builder_.Shapes()[i].link == upper) {
      EXPECT_EQ(f.solids[i].shape, Primitive::kCylinder);
      EXPECT_THAT(f.solids[i].scale, IsNear(Eigen::Vector3d(0.09, 0.09, 0.30), 1e-13));
    }
}

TEST_F(BuilderTest, ThePartnersHandAndArm) {
  SceneOptions o = Nothing();
  o.robot = o.partner = true;
  const SceneFrame with = Fill(o);
  ASSERT_EQ(with.solids.size(), RobotShapes() + 5);  // hand, torso, head, two arm segments
  o.robot = false;
  const SceneFrame f = Fill(o);
  ASSERT_EQ(f.solids.size(), 5u);
  const Solid& hand = f.solids[0];
  EXPECT_EQ(hand.shape, Primitive::kSphere);
  EXPECT_THAT(hand.X_WS.translation(), IsNear(session_->Hand().Position(), 1e-13));
  EXPECT_NEAR(hand.scale.x(), 2.0 * session_->Hand().Params().radius, 1e-12);
  EXPECT_TRUE(f.has_partner);
  EXPECT_EQ(f.partner_W, session_->Hand().Position());
  // the arm from the scenario's shoulder to the hand, bent at an elbow below the line
  const scenarios::Stance& stance = session_->Config().scenario.stance;
  const Solid &upper = f.solids[3], &fore = f.solids[4];
  EXPECT_THAT(End(upper, -1), IsNear(stance.shoulder, 1e-9));
  EXPECT_THAT(End(fore, +1), IsNear(session_->Hand().Position(), 1e-9));
  EXPECT_THAT(End(upper, +1), IsNear(End(fore, -1), 1e-9));
  EXPECT_NEAR(upper.scale.z(), builder_.Sizes().upper_arm, 1e-9);
  EXPECT_NEAR(fore.scale.z(), builder_.Sizes().forearm, 1e-9);
  EXPECT_LT(End(upper, +1).y(), 0.5 * (stance.shoulder.y() + session_->Hand().Position().y()));
  // the body behind the face (away from the robot), the head on top of it
  const Solid &torso = f.solids[1], &head = f.solids[2];
  EXPECT_EQ(torso.shape, Primitive::kBox);
  EXPECT_EQ(head.shape, Primitive::kSphere);
  EXPECT_GT(torso.X_WS.translation().z(), stance.face.z());
  EXPECT_GT(head.X_WS.translation().z(), stance.face.z());
  EXPECT_GT(head.X_WS.translation().y(), torso.X_WS.translation().y() + 0.5 * torso.scale.y());
  EXPECT_NEAR(torso.X_WS.translation().x(), stance.face.x(), 1e-9);
}

TEST(PartnerArm, BendsDownAndOutOrReachesStraight) {
  const Eigen::Vector3d shoulder(0.2, 0.42, 0.78), out = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d hand(0.18, 0.28, 0.35);
  const ArmPose a = PartnerArm(shoulder, hand, out, 0.30, 0.28);
  EXPECT_TRUE(a.reached);
  EXPECT_NEAR((a.elbow - shoulder).norm(), 0.30, 1e-9);
  EXPECT_NEAR((hand - a.elbow).norm(), 0.28, 1e-9);
  const Eigen::Vector3d mid = 0.5 * (shoulder + hand);
  EXPECT_LT(a.elbow.y(), mid.y());  // down
  EXPECT_GT(a.elbow.x(), mid.x());  // outward
  // out of reach: straight toward the hand
  const Eigen::Vector3d far(0.1, 0.3, -0.2);
  const ArmPose b = PartnerArm(shoulder, far, out, 0.30, 0.28);
  EXPECT_FALSE(b.reached);
  EXPECT_NEAR((b.elbow - shoulder).norm(), 0.30, 1e-9);
  EXPECT_LT((b.elbow - shoulder).normalized().cross((far - shoulder).normalized()).norm(), 1e-9);
  // a hand on the shoulder still gives a finite pose
  EXPECT_TRUE(PartnerArm(shoulder, shoulder, out, 0.30, 0.28).elbow.allFinite());
}

TEST_F(BuilderTest, TheForceArrowIsForceTimesScaleAlongTheNormal) {
  const sim::ContactReading& c = session_->Contact();
  ASSERT_TRUE(c.in_contact) << "no contact at t = " << session_->Time();
  SceneOptions o = Nothing();
  o.force = true;
  o.force_scale = 0.02;
  const SceneFrame f = Fill(o);
  EXPECT_TRUE(f.contact);
  EXPECT_EQ(f.force_n, c.normal_force);
  EXPECT_EQ(f.contact_W, c.point_W);
  ASSERT_EQ(f.solids.size(), 3u);  // the marker, the shaft, the head
  EXPECT_THAT(f.solids[0].X_WS.translation(), IsNear(c.point_W, 1e-13));
  const Solid &shaft = f.solids[1], &head = f.solids[2];
  EXPECT_EQ(shaft.shape, Primitive::kCylinder);
  EXPECT_EQ(head.shape, Primitive::kCone);
  EXPECT_THAT(End(shaft, -1), IsNear(c.point_W, 1e-9));
  const Eigen::Vector3d tip = End(head, +1);
  EXPECT_NEAR((tip - c.point_W).norm(), c.normal_force * o.force_scale, 1e-9);
  EXPECT_THAT((tip - c.point_W).normalized(), IsNear(c.normal_W.normalized(), 1e-9));
  std::printf("t %.2f s: force %.2f N, arrow %.3f m\n", session_->Time(), c.normal_force,
              (tip - c.point_W).norm());
}

TEST_F(BuilderTest, TheCloudIsTheLearnersMemory) {
  SceneOptions o = Nothing();
  o.prototypes = true;
  const SceneFrame f = Fill(o);
  const learning::PrototypeMemory& m = session_->Controller().Learner().Memory();
  ASSERT_GT(m.Size(), 0u);
  ASSERT_EQ(f.prototypes.points.size(), m.Size());
  EXPECT_TRUE(f.solids.empty());
  EXPECT_TRUE(f.lines.empty());
  // in the heap's order; brighter for more blends
  std::vector<std::pair<uint32_t, double>> by_blends;
  uint32_t most = 0;
  for (size_t i = 0; i < m.Size(); ++i) {
    const learning::StoredPrototype sp = m.Get(m.HeapArray()[i]);
    const CloudPoint& c = f.prototypes.points[i];
    EXPECT_THAT(c.p.cast<double>(), IsNear(sp.proto.p, 1e-6));
    EXPECT_THAT(c.v.cast<double>(), IsNear(sp.proto.v, 1e-6));
    EXPECT_EQ(c.rgba, PackRgba(BlendColour(sp.blends)));
    by_blends.emplace_back(sp.blends, Luminance(c.rgba));
    most = std::max(most, sp.blends);
  }
  std::sort(by_blends.begin(), by_blends.end());
  for (size_t i = 1; i < by_blends.size(); ++i)
    EXPECT_GE(by_blends[i].second, by_blends[i - 1].second - 1e-3);
  std::printf("%zu prototypes, blends up to %u\n", m.Size(), most);
  EXPECT_GT(most, 0u);
}

TEST_F(BuilderTest, ThePredictedPathStartsAtTheHand) {
  SceneOptions o = Nothing();
  o.predicted = true;
  for (int steps : {20, 5}) {
    o.predicted_steps = steps;
    const SceneFrame f = Fill(o);
    ASSERT_EQ(f.lines.size(), 1u);
    const Polyline& path = f.lines[0];
    ASSERT_EQ(path.points.size(), static_cast<size_t>(steps));
    const double gap = (path.points[0].cast<double>() - f.hand_W).norm();
    EXPECT_LT(gap, 0.05);
    // it goes somewhere: the hand is moving round the circle
    EXPECT_GT((path.points.back() - path.points.front()).norm(), 0.01);
    if (steps == 20) std::printf("the path starts %.1f mm from the hand\n", 1e3 * gap);
  }
  o.predicted_steps = 0;
  EXPECT_TRUE(Fill(o).lines.empty());
}

TEST_F(BuilderTest, KnotsSuggestionGazeWorkspaceAndGrid) {
  const control::Controller& c = session_->Controller();
  SceneOptions o = Nothing();
  o.knots = true;
  SceneFrame f = Fill(o);
  const size_t knots = c.Knots().Knots().size();
  ASSERT_GE(knots, 2u);
  ASSERT_EQ(f.solids.size(), knots + 1);
  ASSERT_EQ(f.lines.size(), 1u);
  EXPECT_EQ(f.lines[0].points.size(), knots);
  EXPECT_THAT(f.solids.back().X_WS.translation(), IsNear(c.Status().suggested, 1e-13));
  EXPECT_EQ(f.solids.back().colour, builder_.Colours().suggested);
  EXPECT_NE(f.solids.front().colour, f.solids.back().colour);

  o = Nothing();
  o.gaze = true;
  f = Fill(o);
  ASSERT_EQ(f.lines.size(), 2u);  // one ray per eye
  const robot::LinkFrames X_WL = session_->World().Frames();
  for (size_t k = 0; k < 2; ++k) {
    const Polyline& ray = f.lines[k];
    EXPECT_TRUE(ray.on_top);
    ASSERT_EQ(ray.points.size(), 2u);
    const int eye = model_->LinkIndex(k == 0 ? "l_eye" : "r_eye");
    EXPECT_THAT(ray.points[0].cast<double>(),
                IsNear(X_WL[static_cast<size_t>(eye)].translation(), 1e-6));
    EXPECT_THAT(ray.points[1].cast<double>(), IsNear(c.Status().gaze_point, 1e-6));
  }

  o = Nothing();
  o.workspace = true;
  f = Fill(o);
  ASSERT_EQ(f.lines.size(), 1u);
  const Polyline& cube = f.lines[0];
  EXPECT_TRUE(cube.segments);
  ASSERT_EQ(cube.points.size(), 24u);
  const learning::LearnerParams& p = c.Learner().Params();
  const Eigen::Vector3d centre(p.center_x, p.center_y, p.center_z);
  const double h = 0.5 * p.grid * p.voxel;
  for (size_t i = 0; i < 24; i += 2) {
    const Eigen::Vector3d a = cube.points[i].cast<double>() - centre,
                          b = cube.points[i + 1].cast<double>() - centre;
    EXPECT_NEAR(a.cwiseAbs().minCoeff(), h, 1e-5);  // corners
    EXPECT_NEAR(b.cwiseAbs().maxCoeff(), h, 1e-5);
    EXPECT_NEAR((b - a).norm(), 2.0 * h, 1e-5);  // an edge
  }

  o = Nothing();
  o.grid = true;
  f = Fill(o);
  ASSERT_EQ(f.lines.size(), 1u);
  EXPECT_NEAR(builder_.FloorY(), -0.10, 1e-9);  // the pelvis box's bottom
  for (const Eigen::Vector3f& q : f.lines[0].points) EXPECT_NEAR(q.y(), -0.10, 1e-6);
  EXPECT_TRUE(f.solids.empty());
}

TEST_F(BuilderTest, EachSwitchRemovesItsItems) {
  const SceneFrame all = Fill(SceneOptions{});
  const auto items = [](const SceneFrame& f) {
    size_t n = f.solids.size() + f.prototypes.points.size();
    for (const Polyline& l : f.lines) n += 1 + l.points.size();
    return n;
  };
  bool SceneOptions::*switches[] = {
      &SceneOptions::robot, &SceneOptions::partner,   &SceneOptions::prototypes,
      &SceneOptions::knots, &SceneOptions::predicted, &SceneOptions::gaze,
      &SceneOptions::force, &SceneOptions::workspace, &SceneOptions::grid};
  size_t removed = 0;
  for (bool SceneOptions::*sw : switches) {
    SceneOptions o;
    o.*sw = false;
    const SceneFrame f = Fill(o);
    EXPECT_LT(items(f), items(all));
    removed += items(all) - items(f);
  }
  // every item belongs to exactly one switch
  EXPECT_EQ(removed, items(all));
  const SceneFrame none = Fill(Nothing());
  EXPECT_TRUE(none.solids.empty() && none.lines.empty() && none.prototypes.points.empty());
  // the facts stay whatever is drawn
  EXPECT_TRUE(none.has_partner);
  EXPECT_EQ(none.hand_W, all.hand_W);
  EXPECT_EQ(none.force_n, all.force_n);
}

TEST_F(BuilderTest, FillingTwiceRefillsInPlace) {
  SceneFrame f;
  builder_.Fill(*session_, SceneOptions{}, &f);
  const SceneFrame first = f;
  const Solid* solids = f.solids.data();
  const CloudPoint* cloud = f.prototypes.points.data();
  const Eigen::Vector3f* line0 = f.lines.at(0).points.data();
  builder_.Fill(*session_, SceneOptions{}, &f);
  EXPECT_TRUE(Same(f, first));
  // the same storage: no allocation once warm
  EXPECT_EQ(f.solids.data(), solids);
  EXPECT_EQ(f.prototypes.points.data(), cloud);
  EXPECT_EQ(f.lines.at(0).points.data(), line0);
  // a frame full of something else comes out the same, and a fresh builder agrees
  SceneFrame g;
  g.solids.resize(500);
  g.lines.resize(30);
  g.lines[0].on_top = true;
  g.lines[0].points.resize(7);
  g.banner = "old";
  g.frozen = true;
  SceneBuilder other(*model_);
  other.Fill(*session_, SceneOptions{}, &g);
  EXPECT_TRUE(Same(g, first));
}

TEST_F(BuilderTest, AMemoryAloneDrawsItsCloudAndCube) {
  const learning::Learner& l = session_->Controller().Learner();
  SceneFrame f = Fill(SceneOptions{});  // a full frame first: FillMemory clears it
  builder_.FillMemory(l, SceneOptions{}, &f);
  EXPECT_EQ(f.prototypes.points.size(), l.Memory().Size());
  EXPECT_TRUE(f.solids.empty());
  EXPECT_EQ(f.lines.size(), 2u);  // the cube and the floor
  SceneFrame g;
  builder_.FillMemory(l, &g);
  EXPECT_TRUE(Same(f, g));
  EXPECT_FALSE(f.has_partner);
  EXPECT_FALSE(f.frozen);
  SceneOptions o = Nothing();
  o.prototypes = true;
  builder_.FillMemory(l, o, &f);
  EXPECT_TRUE(f.lines.empty());
  EXPECT_EQ(f.prototypes.points.size(), l.Memory().Size());
}

TEST(Builder, AShoveFreezesWithABannerNamingTheLimit) {
  const robot::RobotModel model = sticky::testing::Humanoid();
  const game::SessionConfig cfg = Config("shove");
  const double shove_at = cfg.scenario.segments.at(1).at;
  game::Session s(model, cfg);
  SceneBuilder b(model);
  SceneFrame f;
  while (s.Time() < shove_at - 0.5) s.Step();
  b.Fill(s, SceneOptions{}, &f);
  EXPECT_FALSE(f.frozen);
  EXPECT_TRUE(f.banner.empty());
  while (s.Time() < shove_at + 0.2) s.Step();
  ASSERT_EQ(s.Controller().Status().mode, control::Mode::kFrozen);
  b.Fill(s, SceneOptions{}, &f);
  EXPECT_TRUE(f.frozen);
  EXPECT_EQ(f.banner.rfind("FROZEN: ", 0), 0u) << f.banner;
  const std::string limit(control::LimitName(s.Controller().Status().freeze.limit));
  EXPECT_NE(limit, "none");
  EXPECT_NE(f.banner.find(limit), std::string::npos) << f.banner;
  std::printf("%s\n", f.banner.c_str());
}

}  // namespace
}  // namespace sticky::scene
