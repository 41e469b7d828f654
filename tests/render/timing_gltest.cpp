// What a frame costs: Draw at 1280x720 with 20,000 prototypes and 40 solids, the median of
// timed frames after a warm-up, glFinish inside the timing. Printed, not asserted (the
// machine decides it).
#include <epoxy/gl.h>

#include <chrono>
#include <iostream>

#include "gl_test_util.h"
#include "test_scenes.h"

namespace sticky::render {
namespace {

using testing::GlTest;
using TimingTest = GlTest;

TEST_F(TimingTest, DrawAt720pWith20000PointsAnd40Solids) {
  scene::SceneFrame frame = testing::TestScene(20000);
  const scene::SceneFrame base = testing::TestScene(0);
  while (frame.solids.size() < 40) {
    scene::Solid s = base.solids[frame.solids.size() % 4];
    s.X_WS.translation() += Eigen::Vector3d(0.05 * static_cast<double>(frame.solids.size() % 7),
                                            0.03 * static_cast<double>(frame.solids.size() % 5),
                                            -0.04 * static_cast<double>(frame.solids.size() % 3));
    s.scale *= 0.5;
    frame.solids.push_back(s);
  }
  constexpr int kWidth = 1280, kHeight = 720;
  Renderer& renderer = SharedRenderer();
  const scene::Camera camera = testing::TestCamera();
  // the median Draw of `f` into `target`, after a warm-up
  auto median_ms = [&](const scene::SceneFrame& f, OffscreenTarget& target, int frames) {
    auto once = [&] {
      const auto t0 = std::chrono::steady_clock::now();
      target.Bind();
      renderer.Draw(f, camera, kWidth, kHeight);
      glFinish();
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
          .count();
    };
    for (int i = 0; i < 2; ++i) once();
    std::vector<double> ms;
    for (int i = 0; i < frames; ++i) ms.push_back(once());
    std::sort(ms.begin(), ms.end());
    return ms[ms.size() / 2];
  };
  OffscreenTarget target(kWidth, kHeight, 4);
  const double full = median_ms(frame, target, 9);
  const DrawStats stats = renderer.Stats();
  const auto t0 = std::chrono::steady_clock::now();
  const Image image = target.Read();
  const double read_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  WritePng((testing::OutputDir() / "timing_720p.png").string(), image);
  // where the time goes: the same frame without its parts, and with no multisampling
  scene::SceneFrame no_cloud = frame;
  no_cloud.prototypes.points.clear();
  scene::SceneFrame no_ticks = frame;
  no_ticks.prototypes.ticks = false;
  scene::SceneFrame cloud_only = frame;
  cloud_only.solids.clear();
  cloud_only.lines.clear();
  const double without_cloud = median_ms(no_cloud, target, 5);
  const double without_ticks = median_ms(no_ticks, target, 5);
  const double only_cloud = median_ms(cloud_only, target, 5);
  const double empty = median_ms(scene::SceneFrame{}, target, 5);
  OffscreenTarget single(kWidth, kHeight, 0);
  const double full_single = median_ms(frame, single, 5);
  std::cout << "Draw 1280x720 x4 MSAA, " << stats.solids << " solids, " << stats.points
            << " points, " << stats.draw_calls << " draw calls: median " << full
            << " ms; resolve + read " << read_ms << " ms\n"
            << "  without the cloud " << without_cloud << " ms, without ticks " << without_ticks
            << " ms, the cloud alone " << only_cloud << " ms, an empty frame " << empty
            << " ms, the full frame with no MSAA " << full_single << " ms\n";
  EXPECT_EQ(stats.points, 20000);
  EXPECT_EQ(stats.solids, 40);
}

}  // namespace
}  // namespace sticky::render
