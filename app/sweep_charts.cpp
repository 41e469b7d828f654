#include "sticky/app/sweep_charts.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "sticky/render/offscreen.h"
#include "sticky/render/renderer.h"

namespace sticky::app {
namespace {

constexpr int kWidth = 900, kHeight = 560;
constexpr float kLeft = 96, kRight = 220, kTop = 56, kBottom = 64;

// a tick step of 1, 2 or 5 times a power of ten giving about n ticks over range
double Step(double range, int n) {
  const double raw = range / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10 * p;
}

std::string Label(double v, double step) {
  char b[32];
  const int digits = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  if (std::fabs(v) >= 1e5 || (v != 0 && std::fabs(v) < 1e-4))
    std::snprintf(b, sizeof b, "%.2g", v);
  else
    std::snprintf(b, sizeof b, "%.*f", digits, v + 0.0);
  return b;
}

// the series' colours: distinct at a glance, dark enough on white
scene::Colour Palette(size_t i) {
  static const scene::Colour c[] = {{0.12f, 0.39f, 0.71f, 1}, {0.85f, 0.37f, 0.01f, 1},
                                    {0.17f, 0.63f, 0.17f, 1}, {0.84f, 0.15f, 0.16f, 1},
                                    {0.58f, 0.40f, 0.74f, 1}, {0.55f, 0.34f, 0.29f, 1},
                                    {0.89f, 0.47f, 0.76f, 1}, {0.50f, 0.50f, 0.50f, 1}};
  return c[i % (sizeof c / sizeof c[0])];
}

render::Image Draw(render::Renderer& renderer, const sweep::Chart& c) {
  // the ranges: every finite mean and spread, padded
  double y_lo = INFINITY, y_hi = -INFINITY;
  for (const auto& s : c.series)
    for (size_t i = 0; i < s.mean.size(); ++i)
      for (const double v : {s.mean[i], s.lo[i], s.hi[i]})
        if (std::isfinite(v)) y_lo = std::min(y_lo, v), y_hi = std::max(y_hi, v);
  if (!std::isfinite(y_lo)) y_lo = 0, y_hi = 1;
  if (y_hi - y_lo < 1e-12 * std::max(1.0, std::fabs(y_hi))) {
    const double pad = std::max(std::fabs(y_hi) * 0.1, 1e-6);
    y_lo -= pad;
    y_hi += pad;
  }
  const double y_pad = 0.08 * (y_hi - y_lo);
  y_lo -= y_pad;
  y_hi += y_pad;
  double x_lo = *std::min_element(c.x.begin(), c.x.end());
  double x_hi = *std::max_element(c.x.begin(), c.x.end());
  if (x_hi - x_lo < 1e-12) x_lo -= 1, x_hi += 1;
  const double x_pad = 0.06 * (x_hi - x_lo);
  x_lo -= x_pad;
  x_hi += x_pad;
  const float x0 = kLeft, x1 = kWidth - kRight, y0 = kTop, y1 = kHeight - kBottom;
  auto px = [&](double x) {
    return static_cast<float>(x0 + (x - x_lo) / (x_hi - x_lo) * (x1 - x0));
  };
  auto py = [&](double y) {
    return static_cast<float>(y1 - (y - y_lo) / (y_hi - y_lo) * (y1 - y0));
  };

  scene::Overlay o;
  const scene::Colour ink{0.1f, 0.1f, 0.12f, 1}, faint{0.8f, 0.82f, 0.85f, 1};
  // the value axis: ticks and faint lines
  const double ys = Step(y_hi - y_lo, 6);
  for (double v = std::ceil(y_lo / ys) * ys; v <= y_hi + 1e-12; v += ys) {
    o.lines.push_back({{x0, py(v)}, {x1, py(v)}, faint, 1});
    o.lines.push_back({{x0 - 6, py(v)}, {x0, py(v)}, ink, 1.5f});
    o.texts.push_back({{x0 - 10, py(v)}, Label(v, ys), ink, 14, 1});
  }
  // the parameter's axis: one tick per grid value
  for (size_t i = 0; i < c.x.size(); ++i) {
    o.lines.push_back({{px(c.x[i]), y0}, {px(c.x[i]), y1}, faint, 1});
    o.lines.push_back({{px(c.x[i]), y1}, {px(c.x[i]), y1 + 6}, ink, 1.5f});
    o.texts.push_back({{px(c.x[i]), y1 + 20}, c.x_labels[i], ink, 14, 0.5f});
  }
  o.lines.push_back({{x0, y1}, {x1, y1}, ink, 1.5f});
  o.lines.push_back({{x0, y0}, {x0, y1}, ink, 1.5f});
  o.texts.push_back({{0.5f * (x0 + x1), y1 + 46}, c.parameter, ink, 16, 0.5f});
  o.texts.push_back(
      {{x0, 26},
       c.metric + " against " + c.parameter + "   (mean over the seeds; bars: lowest to highest)",
       ink,
       16,
       0});
  // each series: its spread, its line, its points, its legend entry
  for (size_t k = 0; k < c.series.size(); ++k) {
    const auto& s = c.series[k];
    const scene::Colour col = Palette(k);
    scene::Colour light = col;
    light.w() = 0.55f;
    // a few pixels apart, so that bars at one x do not hide each other
    const float dx = (static_cast<float>(k) - 0.5f * static_cast<float>(c.series.size() - 1)) * 5;
    for (size_t i = 0; i < s.mean.size(); ++i) {
      if (!std::isfinite(s.mean[i])) continue;
      const float x = px(c.x[i]) + dx;
      if (s.hi[i] > s.lo[i]) {
        o.lines.push_back({{x, py(s.lo[i])}, {x, py(s.hi[i])}, light, 2});
        o.lines.push_back({{x - 5, py(s.lo[i])}, {x + 5, py(s.lo[i])}, light, 2});
        o.lines.push_back({{x - 5, py(s.hi[i])}, {x + 5, py(s.hi[i])}, light, 2});
      }
      for (size_t j = i + 1; j < s.mean.size(); ++j) {
        if (!std::isfinite(s.mean[j])) continue;
        o.lines.push_back({{x, py(s.mean[i])}, {px(c.x[j]) + dx, py(s.mean[j])}, col, 2.5f});
        break;
      }
      const float y = py(s.mean[i]);
      o.rects.push_back({{x - 4, y - 4}, {x + 4, y + 4}, col});
    }
    if (c.series.size() > 1 || !s.label.empty()) {
      const float ly = y0 + 10 + 22 * static_cast<float>(k);
      o.rects.push_back({{x1 + 16, ly - 5}, {x1 + 30, ly + 5}, col});
      o.texts.push_back({{x1 + 38, ly}, s.label, ink, 13, 0});
    }
  }
  render::OffscreenTarget target(kWidth, kHeight, 4);
  target.Bind();
  renderer.Draw(scene::SceneFrame{}, scene::Camera{}, kWidth, kHeight);
  renderer.DrawOverlay(o, kWidth, kHeight);
  return target.Read();
}

}  // namespace

std::vector<std::string> DrawSweepCharts(const std::vector<sweep::Chart>& charts,
                                         const std::string& folder) {
  std::vector<std::string> names;
  if (charts.empty()) return names;
  const auto egl = render::EglContext::Create();
  render::RenderStyle style;
  style.background = {1, 1, 1, 1};
  render::Renderer renderer(style);
  std::filesystem::create_directories(folder);
  const std::string base = std::filesystem::path(folder).filename().string();
  for (const sweep::Chart& c : charts) {
    const std::string name = c.metric + "-vs-" + c.parameter + ".png";
    render::WritePng(folder + "/" + name, Draw(renderer, c));
    names.push_back(base + "/" + name);
  }
  return names;
}

}  // namespace sticky::app
