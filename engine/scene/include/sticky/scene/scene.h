// Plain draw data: what a picture of the game holds, filled from the simulation state by
// SceneBuilder (builder.h) and drawn by the renderer library (app/render). No GL here, and
// nothing here knows how it will be drawn: a frame is a list of lit solids, lines, the
// prototype cloud and a few facts (frozen, where the hands are) for overlays and tests.
//
// Frames: W is the robot frame (x the robot's left, y up, z forward, origin at the sacrum),
// metres. Colours are RGBA in [0, 1], sRGB as written to the image; alpha < 1 is blended.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sticky::scene {

using Colour = Eigen::Vector4f;

/// The unit shapes the renderer has meshes for, each centred on its frame's origin:
/// box [-0.5, 0.5]^3, sphere of diameter 1, cylinder and cone of diameter 1 and length 1 along
/// z (the cone's base at z = -0.5, its tip at z = +0.5).
enum class Primitive : uint8_t { kBox, kSphere, kCylinder, kCone };

/// One lit, shaded primitive: the unit shape scaled by `scale` along its own axes, then
/// placed by X_WS. Box: scale = full extents; sphere: 2r on each axis; cylinder and cone:
/// (2r, 2r, length).
struct Solid {
  Primitive shape = Primitive::kBox;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Colour colour{0.7f, 0.7f, 0.7f, 1.0f};
};

/// A line through points in W (a strip: point i to point i + 1), or separate segments
/// (points 2i to 2i + 1) when `segments` is set. Widths are in pixels.
struct Polyline {
  std::vector<Eigen::Vector3f> points;
  Colour colour{1.0f, 1.0f, 1.0f, 1.0f};
  float width_px = 1.5f;
  bool segments = false;
  bool on_top = false;  ///< drawn without the depth test (the gaze ray through the head)
};

/// A stored prototype as drawn: its position, a short tick along its velocity (the step to
/// the next sample, scaled by PointCloud::tick_scale), and its colour (by blend count).
struct CloudPoint {
  Eigen::Vector3f p = Eigen::Vector3f::Zero();
  Eigen::Vector3f v = Eigen::Vector3f::Zero();  ///< m per sample (the prototype's velocity)
  uint32_t rgba = 0xffffffffu;                  ///< packed r | g << 8 | b << 16 | a << 24
};

/// The learner's memory: every stored prototype as a point (size_px), and with ticks a short
/// line from p to p + tick_scale v. The renderer draws it in two draws however many points
/// (ticks as lines, then points), into a layer it reuses while they do not change and
/// patches where a few do.
struct PointCloud {
  std::vector<CloudPoint> points;
  float size_px = 3.0f;
  bool ticks = true;
  float tick_scale = 3.0f;
};

/// Packs a colour for CloudPoint::rgba.
uint32_t PackRgba(const Colour& c);
/// The colour the cloud gives a prototype that has absorbed `blends` samples (0: just
/// stored, dark blue; rising through cyan and green to yellow at `max_blends` and above).
Colour BlendColour(uint32_t blends, uint32_t max_blends = 64);

/// One picture's worth of the game.
struct SceneFrame {
  double t = 0.0;  ///< simulated time, s
  std::vector<Solid> solids;
  std::vector<Polyline> lines;
  PointCloud prototypes;
  /// The robot is frozen by a safety limit: the renderer shows `banner` ("FROZEN: " and the
  /// freeze's FreezeEvent::Describe()) and tints the robot.
  bool frozen = false;
  std::string banner;
  // facts for overlays and tests (W)
  Eigen::Vector3d hand_W = Eigen::Vector3d::Zero();     ///< the robot's palm centre
  Eigen::Vector3d partner_W = Eigen::Vector3d::Zero();  ///< the partner's hand (centre)
  bool has_partner = false;
  bool contact = false;
  Eigen::Vector3d contact_W = Eigen::Vector3d::Zero();
  double force_n = 0.0;
};

/// What a frame shows (the app's View panel; `--view` presets of the camera are apart).
struct SceneOptions {
  bool robot = true;
  bool partner = true;
  bool prototypes = true;
  bool knots = true;          ///< the spline knots and the suggested point
  bool predicted = true;      ///< the learner's predicted path ahead
  bool gaze = true;           ///< the eyes' rays to what they look at
  bool force = true;          ///< the contact point and the force arrow
  bool workspace = true;      ///< the learner's voxel cube
  bool grid = true;           ///< the floor grid under the robot
  int predicted_steps = 20;   ///< learner steps (a learner period each) of the predicted path
  double force_scale = 0.01;  ///< m of arrow per N
};

// -- 2D overlays: drawn over a frame in pixels, origin at the top left, y down. The Fig. 6
// render composes its axes with these; the renderer draws them after the scene.

struct Line2D {
  Eigen::Vector2f a = Eigen::Vector2f::Zero(), b = Eigen::Vector2f::Zero();
  Colour colour{0.0f, 0.0f, 0.0f, 1.0f};
  float width_px = 1.0f;
};

struct Rect2D {
  Eigen::Vector2f min = Eigen::Vector2f::Zero(), max = Eigen::Vector2f::Zero();
  Colour colour{0.0f, 0.0f, 0.0f, 0.5f};  ///< filled
};

/// Text with its anchor at `at`: align 0 left, 0.5 centred, 1 right (horizontally), and
/// vertically centred on at.y(). Height in pixels (the font is scaled).
struct Text2D {
  Eigen::Vector2f at = Eigen::Vector2f::Zero();
  std::string text;
  Colour colour{0.0f, 0.0f, 0.0f, 1.0f};
  float height_px = 14.0f;
  float align = 0.0f;
};

struct Overlay {
  std::vector<Rect2D> rects;  ///< drawn first
  std::vector<Line2D> lines;
  std::vector<Text2D> texts;  ///< drawn last
};

}  // namespace sticky::scene
