// Shared by the GL tests: one EGL context a test process (made with DISPLAY unset, so the
// tests show they need no X server), a fixture that skips when there is none, drawing a
// frame into an offscreen target, and comparing pictures.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "sticky/render/offscreen.h"
#include "sticky/render/renderer.h"

namespace sticky::testing {

/// The process' context, made on first use; null (with `why`) when EGL cannot make one.
inline render::EglContext* SharedContext(std::string* why) {
  static std::unique_ptr<render::EglContext> context;
  static std::string failure;
  static bool tried = false;
  if (!tried) {
    tried = true;
    // no X: the surfaceless platform must not need one (CI has no display)
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    try {
      context = render::EglContext::Create();
    } catch (const render::RenderError& e) {
      failure = e.what();
    }
  }
  if (why != nullptr) *why = failure;
  return context.get();
}

/// A test with a current context and a renderer (shared by the process' tests).
class GlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    render::EglContext* context = SharedContext(&why);
    if (context == nullptr) GTEST_SKIP() << "no EGL context, so no GL test: " << why;
    context->MakeCurrent();
  }

 public:
  static render::Renderer& SharedRenderer() {
    static std::unique_ptr<render::Renderer> renderer = std::make_unique<render::Renderer>();
    return *renderer;
  }

  /// The frame drawn at width x height (4x multisampled) and read back.
  static render::Image Render(const scene::SceneFrame& frame, const scene::Camera& camera,
                              int width, int height, const scene::Overlay* overlay = nullptr) {
    render::OffscreenTarget target(width, height, 4);
    target.Bind();
    SharedRenderer().Draw(frame, camera, width, height);
    if (overlay != nullptr) SharedRenderer().DrawOverlay(*overlay, width, height);
    return target.Read();
  }
};

/// Per-channel absolute differences of two pictures of one size.
struct Difference {
  int max = 0;
  double mean = 0.0;
  render::Image image;  ///< the difference, amplified, opaque
};

inline Difference Compare(const render::Image& a, const render::Image& b) {
  Difference d;
  d.image.width = a.width;
  d.image.height = a.height;
  d.image.rgba.assign(a.rgba.size(), 255);
  double sum = 0.0;
  size_t channels = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    const int diff = std::abs(static_cast<int>(a.rgba[i]) - static_cast<int>(b.rgba[i]));
    d.max = std::max(d.max, diff);
    sum += diff;
    ++channels;
    d.image.rgba[i] = static_cast<uint8_t>(255 - std::min(255, 4 * diff));
  }
  d.mean = channels > 0 ? sum / static_cast<double>(channels) : 0.0;
  return d;
}

/// Where pictures are written for a person to look at (the build folder).
inline std::filesystem::path OutputDir() {
  const std::filesystem::path dir = STICKY_RENDER_TEST_OUT;
  std::filesystem::create_directories(dir);
  return dir;
}

/// The pixel's largest channel difference from `rgb`.
inline int Distance(const uint8_t* px, int r, int g, int b) {
  return std::max({std::abs(px[0] - r), std::abs(px[1] - g), std::abs(px[2] - b)});
}

// -- goldens (tests/data/golden; STICKY_UPDATE_GOLDENS=1 rewrites them)

// tolerances: the same Mesa draws the same pixels, another version may move a few edges
inline constexpr int kMaxChannelDifference = 96;
inline constexpr double kMeanChannelDifference = 0.6;

inline std::filesystem::path GoldenPath(const std::string& name) {
  return std::filesystem::path(STICKY_SOURCE_DIR) / "tests" / "data" / "golden" / (name + ".png");
}

inline bool UpdateGoldens() {
  const char* v = std::getenv("STICKY_UPDATE_GOLDENS");
  return v != nullptr && std::string(v) == "1";
}

// Compares with the golden (or rewrites it when asked); on a mismatch leaves the actual
// picture and the difference in the build folder and says where.
inline void ExpectMatchesGolden(const std::string& name, const render::Image& actual) {
  const std::filesystem::path golden = GoldenPath(name);
  if (UpdateGoldens()) {
    render::WritePng(golden.string(), actual);
    std::cout << "updated " << golden << "\n";
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(golden))
      << golden << " is missing: run with STICKY_UPDATE_GOLDENS=1 to make it";
  const render::Image expected = render::ReadPng(golden.string());
  ASSERT_EQ(expected.width, actual.width);
  ASSERT_EQ(expected.height, actual.height);
  const Difference d = Compare(expected, actual);
  std::cout << name << ": max channel difference " << d.max << ", mean " << d.mean << "\n";
  if (d.max > kMaxChannelDifference || d.mean > kMeanChannelDifference) {
    const std::filesystem::path actual_path = OutputDir() / (name + "_actual.png");
    const std::filesystem::path diff_path = OutputDir() / (name + "_diff.png");
    render::WritePng(actual_path.string(), actual);
    render::WritePng(diff_path.string(), d.image);
    ADD_FAILURE() << name << " differs from " << golden << ": max " << d.max << " (tolerance "
                  << kMaxChannelDifference << "), mean " << d.mean << " (tolerance "
                  << kMeanChannelDifference << ")\n  actual: " << actual_path
                  << "\n  difference: " << diff_path
                  << "\n  (STICKY_UPDATE_GOLDENS=1 rewrites the golden if the change is meant)";
  }
}

}  // namespace sticky::testing
