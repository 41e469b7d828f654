#include "sticky/app/render_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "sticky/app/cli_common.h"
#include "sticky/app/frame_output.h"
#include "sticky/learning/learner.h"
#include "sticky/render/offscreen.h"
#include "sticky/render/renderer.h"
#include "sticky/scene/builder.h"

namespace sticky::app {
namespace {

// pixels around the plot for the axes and their labels
constexpr float kLeft = 78, kRight = 24, kTop = 52, kBottom = 58;

// a tick step of 1, 2 or 5 times a power of ten giving about `n` ticks over `range`
double NiceStep(double range, int n) {
  const double raw = range / std::max(n, 1);
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

struct Panel {
  scene::ViewPreset view;
  int axis_h;        // the W axis drawn horizontally: 0 x, 2 z
  double sign_h;     // +1 when it grows to the right of the image, -1 to the left
  const char* name;  // the caption
  const char* h_label;
};

// one view of the cloud into an image, with its axes
render::Image DrawPanel(render::Renderer& renderer, const scene::SceneFrame& frame,
                        const Eigen::AlignedBox3d& box, const Panel& panel, int w, int h,
                        size_t count) {
  // the plot region, and the scale that fits the box into it (metres to pixels)
  const double inner_w = w - kLeft - kRight, inner_h = h - kTop - kBottom;
  const Eigen::Vector3d size = box.sizes().cwiseMax(0.05) * 1.1;
  const double s = std::min(inner_w / size(panel.axis_h), inner_h / size.y());
  const Eigen::Vector3d c = box.center();
  // the camera: orthographic, centred so the box's centre lands in the plot's centre
  scene::Camera cam = scene::Camera::Preset(panel.view);
  cam.orthographic = true;
  cam.ortho_height = h / s;
  cam.distance = 3.0;
  const double dx = (kLeft + 0.5 * inner_w - 0.5 * w) / s;  // m: plot centre right of image's
  const double dy = (kTop + 0.5 * inner_h - 0.5 * h) / s;   // m: plot centre below image's
  cam.target = c;
  cam.target(panel.axis_h) -= panel.sign_h * dx;
  cam.target.y() += dy;
  auto px_h = [&](double v) {  // W coordinate of the horizontal axis -> image x
    return static_cast<float>(0.5 * w + panel.sign_h * (v - cam.target(panel.axis_h)) * s);
  };
  auto px_v = [&](double y) { return static_cast<float>(0.5 * h - (y - cam.target.y()) * s); };

  render::OffscreenTarget target(w, h, 4);
  target.Bind();
  renderer.Draw(frame, cam, w, h);

  scene::Overlay o;
  const scene::Colour ink{0.1f, 0.1f, 0.12f, 1.0f}, faint{0.75f, 0.77f, 0.8f, 0.6f};
  const float x0 = kLeft, x1 = static_cast<float>(w - kRight), y0 = kTop,
              y1 = static_cast<float>(h - kBottom);
  // ticks and faint grid lines every step, labelled in millimetres from the sacrum
  auto axis = [&](bool horizontal) {
    const double lo = horizontal ? cam.target(panel.axis_h) - panel.sign_h * (0.5 * w - x0) / s
                                 : cam.target.y() - (y1 - 0.5 * h) / s;
    const double hi = horizontal ? cam.target(panel.axis_h) + panel.sign_h * (x1 - 0.5 * w) / s
                                 : cam.target.y() + (0.5 * h - y0) / s;
    const double a = std::min(lo, hi), b = std::max(lo, hi);
    const double step = NiceStep((b - a) * 1000.0, 6) / 1000.0;
    for (double v = std::ceil(a / step) * step; v <= b + 1e-9; v += step) {
      char label[32];
      std::snprintf(label, sizeof label, "%.0f", v * 1000.0 + 0.0);
      if (horizontal) {
        const float x = px_h(v);
        o.lines.push_back({{x, y0}, {x, y1}, faint, 1.0f});
        o.lines.push_back({{x, y1}, {x, y1 + 6}, ink, 1.5f});
        o.texts.push_back({{x, y1 + 18}, label, ink, 14.0f, 0.5f});
      } else {
        const float y = px_v(v);
        o.lines.push_back({{x0, y}, {x1, y}, faint, 1.0f});
        o.lines.push_back({{x0 - 6, y}, {x0, y}, ink, 1.5f});
        o.texts.push_back({{x0 - 10, y}, label, ink, 14.0f, 1.0f});
      }
    }
  };
  axis(true);
  axis(false);
  o.lines.push_back({{x0, y1}, {x1, y1}, ink, 1.5f});
  o.lines.push_back({{x0, y0}, {x0, y1}, ink, 1.5f});
  o.texts.push_back({{0.5f * (x0 + x1), y1 + 40}, panel.h_label, ink, 15.0f, 0.5f});
  o.texts.push_back({{x0 - 64, 0.5f * (y0 + y1) - 10}, "y", ink, 15.0f, 0.0f});
  o.texts.push_back({{x0 - 64, 0.5f * (y0 + y1) + 10}, "(mm)", ink, 13.0f, 0.0f});
  char title[160];
  std::snprintf(title, sizeof title, "%s   (%zu prototypes)", panel.name, count);
  o.texts.push_back({{x0, 24}, title, ink, 16.0f, 0.0f});
  renderer.DrawOverlay(o, w, h);
  return target.Read();
}

}  // namespace

void AddRenderCommand(CLI::App& app, RenderOptions& opt) {
  auto* cmd = app.add_subcommand(
      "render", "Draw a saved learner memory like the paper's Fig. 6 (front and side views, mm)");
  cmd->add_option("--load-memory", opt.load_memory, "a memory saved by play or learn")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt.out, "the PNG to write")->capture_default_str();
  cmd->add_option("--view", opt.view, "front, side or both")
      ->check(CLI::IsMember({"front", "side", "both"}))
      ->capture_default_str();
  cmd->add_option("--size", opt.size,
                  "WIDTHxHEIGHT of the whole picture (default 1600x800, one view 800x800)");
}

int RunRender(const RenderOptions& opt) {
  learning::Learner learner{learning::LearnerParams{}};
  learner.Load(opt.load_memory);
  CheckOutputFile(opt.out, "--out");

  const bool both = opt.view == "both";
  int width = both ? 1600 : 800, height = 800;
  if (!opt.size.empty()) ParseSize(opt.size, &width, &height);
  const int panel_w = both ? width / 2 : width;
  if (panel_w < 200 || height < 200)
    throw UsageError("--size: each view needs at least 200x200 pixels");

  // the cloud, and the box the views are fitted to (the learner's cube when it is empty)
  scene::SceneFrame frame;
  {
    // the builder knows the robot; the picture draws the memory alone
    const robot::RobotModel model = robot::RobotModel::Load(AssetsDir() + "/robots/humanoid.urdf");
    scene::SceneBuilder builder(model);
    builder.FillMemory(learner, &frame);
  }
  Eigen::AlignedBox3d box;
  for (const scene::CloudPoint& p : frame.prototypes.points) box.extend(p.p.cast<double>());
  if (box.isEmpty()) {
    const learning::LearnerParams& lp = learner.Params();
    const Eigen::Vector3d c(lp.center_x, lp.center_y, lp.center_z);
    const double half = 0.5 * lp.grid * lp.voxel;
    box.extend(c - Eigen::Vector3d::Constant(half));
    box.extend(c + Eigen::Vector3d::Constant(half));
  }
  // the views show the points alone, as the figure does
  frame.lines.clear();
  frame.solids.clear();

  std::unique_ptr<render::EglContext> egl;
  // the message says why nothing was drawn
  try {
    egl = render::EglContext::Create();
  } catch (const render::RenderError& e) {
    throw render::RenderError(std::string("cannot render: ") + e.what());
  }
  render::Image out;
  {
    render::RenderStyle style;
    style.background = {1.0f, 1.0f, 1.0f, 1.0f};
    render::Renderer renderer(style);
    const size_t n = frame.prototypes.points.size();
    const Panel front{scene::ViewPreset::kFront, 0, 1.0, "front view, from the partner",
                      "x (mm), the robot's left to the right"};
    const Panel side{scene::ViewPreset::kSide, 2, -1.0, "side view, from the robot's left",
                     "z (mm), forward to the left"};
    std::vector<render::Image> panels;
    if (opt.view != "side")
      panels.push_back(DrawPanel(renderer, frame, box, front, panel_w, height, n));
    if (opt.view != "front")
      panels.push_back(DrawPanel(renderer, frame, box, side, panel_w, height, n));
    // side by side
    out.width = panel_w * static_cast<int>(panels.size());
    out.height = height;
    out.rgba.resize(static_cast<size_t>(out.width) * height * 4);
    for (size_t k = 0; k < panels.size(); ++k)
      for (int y = 0; y < height; ++y)
        std::copy_n(panels[k].At(0, y), 4 * panel_w,
                    out.rgba.data() + 4 * (static_cast<size_t>(y) * out.width + k * panel_w));
  }
  render::WritePng(opt.out, out);
  std::cout << opt.out << ": " << out.width << "x" << out.height << ", "
            << frame.prototypes.points.size() << " prototypes\n";
  return 0;
}

}  // namespace sticky::app
