// bench_render: what a frame costs on this machine's llvmpipe (EGL, no display). See RESULTS.md.
//
//   ./build/bin/bench_render                  1280x720, 20,000 prototypes, 200 frames
//   ./build/bin/bench_render --frames 500 --size 1920x1080 --prototypes 5000 --samples 1 --ticks 0
//   ./build/bin/bench_render --changing 1     one point moved each frame (the cloud's layer
//                                             patched every frame)
//   ./build/bin/bench_render --learning 1     the memory learning as in a game: one sample of
//                                             the drifting session every third frame (10 Hz
//                                             at 30 frames a second), the cloud filled anew
//   ./build/bin/bench_render --cache 0        the layer drawn every frame (no reuse)
//
// The scene is a `circle` game after 5 s (robot, partner, knots, predicted path, gaze, force
// arrow, workspace cube, grid) with the cloud replaced by a memory filled to --prototypes
// from the drifting session bench_learner uses, seen from the three-quarter view. Times, per
// frame, median and 90th percentile over the frames after 20 of warm-up:
//   fill      SceneBuilder::Fill (the state to draw data, no GL)
//   draw      Renderer::Draw into a 4x multisampled target, glFinish'ed; and over the frames
//             whose cloud changed alone (the layer patched or drawn again)
//   read      the resolve and glReadPixels (what a PNG frame adds before encoding)
//   png       WritePng of that frame (libpng, into /tmp), the default encoding and kFastPng (the
//             frames' encoding, on their writer thread)
// Plain main() and steady_clock (Google Benchmark adds nothing to a GL frame loop).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <epoxy/gl.h>

#include "bench_common.h"
#include "sticky/game/session.h"
#include "sticky/render/offscreen.h"
#include "sticky/render/renderer.h"
#include "sticky/scenarios/scenario.h"
#include "sticky/scene/builder.h"

namespace {

using namespace sticky;
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

struct Stat {
  std::vector<double> v;
  void Add(double x) { v.push_back(x); }
  double Q(double q) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[static_cast<size_t>(q * (v.size() - 1))];
  }
};

}  // namespace

int main(int argc, char** argv) {
  int frames = 200, width = 1280, height = 720, samples = 4;
  bool ticks = true, changing = false, learning = false, cache = true;
  size_t prototypes = 20000;
  std::string save_memory;  // the filled memory saved here, and nothing drawn (bench_gui.sh)
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--frames"))
      frames = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--prototypes"))
      prototypes = std::strtoul(argv[i + 1], nullptr, 10);
    else if (!std::strcmp(argv[i], "--size"))
      std::sscanf(argv[i + 1], "%dx%d", &width, &height);
    else if (!std::strcmp(argv[i], "--samples"))
      samples = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--ticks"))
      ticks = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--changing"))
      changing = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--learning"))
      learning = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--cache"))
      cache = std::atoi(argv[i + 1]) != 0;
    else if (!std::strcmp(argv[i], "--save-memory"))
      save_memory = argv[i + 1];
    else {
      std::fprintf(
          stderr,
          "usage: bench_render [--frames N] [--prototypes N] [--size WxH] [--samples N] [--ticks "
          "0|1] [--changing 0|1] [--learning 0|1] [--cache 0|1] [--save-memory F]\n");
      return 2;
    }
  }
  const char* env = std::getenv("STICKY_ASSETS");
  const std::string assets = env && *env ? env : STICKY_ASSETS_DIR;
  const robot::RobotModel model = robot::RobotModel::Load(assets + "/robots/humanoid.urdf");
  game::SessionConfig cfg;
  cfg.scenario = scenarios::LoadScenario(assets + "/scenarios/circle.toml");
  game::Session session(model, cfg);
  while (session.Time() < 5.0) session.Step();

  // the cloud: a memory filled to the size asked
  learning::Learner filled(game::SessionConfig::GameLearnerParams());
  const auto drift = bench::DriftingSession(400000, 7, 1.0);
  size_t next = 0;
  if (!bench::FillTo(filled, drift, prototypes, &next)) {
    std::fprintf(stderr, "bench_render: the memory never reached %zu prototypes\n", prototypes);
    return 1;
  }
  if (!save_memory.empty()) {
    filled.Save(save_memory);
    std::printf("bench_render: %zu prototypes saved to %s\n", filled.Memory().Size(),
                save_memory.c_str());
    return 0;
  }
  scene::SceneFrame cloud;
  scene::SceneBuilder memory_builder(model);
  memory_builder.FillMemory(filled, &cloud);

  std::unique_ptr<render::EglContext> egl;
  try {
    egl = render::EglContext::Create();
  } catch (const render::RenderError& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
  std::printf("%s\n%dx%d, %d samples, %zu prototypes%s, %d frames%s%s%s\n", egl->Describe().c_str(),
              width, height, samples, cloud.prototypes.points.size(), ticks ? " with ticks" : "",
              frames, changing ? ", one point moved a frame" : "",
              learning ? ", learning a sample every third frame" : "",
              cache ? "" : ", no cloud cache");
  {
    render::Renderer renderer;
    renderer.SetCloudCache(cache);
    render::OffscreenTarget target(width, height, samples);
    cloud.prototypes.ticks = ticks;
    scene::SceneBuilder builder(model);
    scene::SceneFrame frame;
    const scene::Camera cam = scene::Camera::Preset(scene::ViewPreset::kThreeQuarter);
    Stat fill, draw, draw_changed, drawn, read, png, png_fast;
    int cached = 0, patched = 0;
    const std::string png_path = "/tmp/bench_render_frame.png";
    for (int k = 0; k < frames + 20; ++k) {
      for (int s = 0; s < 17; ++s) session.Step();  // the game moves on (30 Hz of 500 Hz steps)
      if (learning && k % 3 == 0) {
        // (not timed: the game's learner and Fill do this; here the memory is not the game's)
        filled.Observe(drift[next++ % drift.size()]);
        memory_builder.FillMemory(filled, &cloud);
        cloud.prototypes.ticks = ticks;
      }
      const auto t0 = Clock::now();
      builder.Fill(session, scene::SceneOptions{}, &frame);
      if (changing && !cloud.prototypes.points.empty()) {
        // a blend moves one prototype a little (alternately there and back)
        auto& p = cloud.prototypes.points[static_cast<size_t>(k) % cloud.prototypes.points.size()];
        p.p.x() += (k % 2 ? -1e-4f : 1e-4f);
      }
      frame.prototypes = cloud.prototypes;  // (not timed: a copy the app does not make)
      const auto t1 = Clock::now();
      target.Bind();
      renderer.Draw(frame, cam, width, height);
      glFinish();
      const auto t2 = Clock::now();
      const render::Image image = target.Read();
      const auto t3 = Clock::now();
      if (k % 10 == 0) render::WritePng(png_path, image);
      const auto t4 = Clock::now();
      if (k % 10 == 0) render::WritePng(png_path, image, render::kFastPng);
      const auto t5 = Clock::now();
      if (k < 20) continue;
      fill.Add(Ms(t0, t1) - 0.0);
      const render::DrawStats& stats = renderer.Stats();
      cached += stats.cloud_cached ? 1 : 0;
      patched += stats.cloud_patched ? 1 : 0;
      draw.Add(Ms(t1, t2));
      if (!stats.cloud_cached) {
        draw_changed.Add(Ms(t1, t2));
        drawn.Add(stats.cloud_points_drawn);
      }
      read.Add(Ms(t2, t3));
      if (k % 10 == 0) png.Add(Ms(t3, t4));
      if (k % 10 == 0) png_fast.Add(Ms(t4, t5));
    }
    std::printf("per frame (ms)   median     p90\n");
    std::printf("fill           %8.2f %8.2f\n", fill.Q(0.5), fill.Q(0.9));
    const render::DrawStats& stats = renderer.Stats();
    std::printf("draw           %8.2f %8.2f   (%d solids of %d triangles, %d points)\n",
                draw.Q(0.5), draw.Q(0.9), stats.solids, stats.triangles, stats.points);
    std::printf("               the cloud's layer reused in %d of %d frames, patched in %d\n",
                cached, frames, patched);
    if (!draw_changed.v.empty()) {
      std::printf(
          "draw, changed  %8.2f %8.2f   (those %zu frames; points drawn again: median %.0f)\n",
          draw_changed.Q(0.5), draw_changed.Q(0.9), draw_changed.v.size(), drawn.Q(0.5));
    }
    std::printf("read           %8.2f %8.2f\n", read.Q(0.5), read.Q(0.9));
    std::printf("png            %8.2f %8.2f   (%s)\n", png.Q(0.5), png.Q(0.9), png_path.c_str());
    std::printf("png fast       %8.2f %8.2f   (level %d, filter %d)\n", png_fast.Q(0.5),
                png_fast.Q(0.9), render::kFastPng.level, render::kFastPng.filter);
  }
  return 0;
}
