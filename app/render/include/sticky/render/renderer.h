// The renderer: draws a scene::SceneFrame (and 2D overlays) into whatever framebuffer is bound
// in the current OpenGL 3.3+ core context, a GLFW window's or an EGL offscreen one's. GL
// through libepoxy. GLSL 330 core shaders from shaders/, compiled in at build time.
#pragma once

#include <memory>
#include <string>

#include "sticky/core/error.h"
#include "sticky/scene/camera.h"
#include "sticky/scene/scene.h"

namespace sticky::render {

/// Anything the GL side cannot do (a shader that does not compile, no context, a bad size),
/// with a message meant for the user.
class RenderError : public core::Error {
 public:
  using core::Error::Error;
};

struct RenderStyle {
  scene::Colour background{0.93f, 0.94f, 0.96f, 1.0f};
  Eigen::Vector3f light_dir_eye{-0.3f, 0.6f, 0.75f};  ///< toward the key light, eye space
};

/// What the last Draw did, for the benchmark and the app's stats.
struct DrawStats {
  int draw_calls = 0;
  int solids = 0;
  int triangles = 0;  ///< the solids' (each round one at the detail its size on the image needs)
  int line_vertices = 0;
  int points = 0;
  /// The cloud came from the cached layer (drawn by an earlier frame), not drawn now.
  bool cloud_cached = false;
  /// The cloud changed a little: the layer was drawn again only where it changed.
  bool cloud_patched = false;
  /// The camera moved since the last frame: the cloud was drawn straight into the
  /// framebuffer, the layer left to be drawn again once the camera holds still.
  bool cloud_direct = false;
  /// Points drawn this frame (all of them, a patch's, or none when the layer was reused).
  int cloud_points_drawn = 0;
};

class Renderer {
 public:
  /// In the current context: compiles the shaders and builds the meshes. Throws RenderError.
  /// Its GL objects belong to that context; destroy it while the context is current.
  explicit Renderer(const RenderStyle& style = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Clears the bound framebuffer's (0, 0, width, height) viewport to the background and
  /// draws the frame: the prototype cloud, then opaque solids lit, lines, blended solids, and
  /// the frozen banner when the frame is frozen.
  ///
  /// The cloud (tens of thousands of points and ticks, the costly part on a software
  /// rasteriser) is drawn into a layer of its own, colour and depth, kept between frames
  /// and copied into the bound framebuffer each frame. When a few points change (a
  /// learner's step), the layer is patched: cleared and drawn again only in the small
  /// rectangles the points removed and added cover, with every point reaching into them,
  /// giving the picture a full redraw gives. It is drawn again whole when many points
  /// change, or the camera, the size or the bound framebuffer's sample count does. The
  /// layer's depth makes solids in front of or behind the points hide them as if drawn
  /// together. While the camera moves from frame to frame the cloud is drawn straight into
  /// the framebuffer instead (the same picture, without the layer's copy), and the layer
  /// drawn again on the first frame it holds still.
  void Draw(const scene::SceneFrame& frame, const scene::Camera& camera, int width, int height);
  /// Draws 2D rectangles, lines and text over what is there (no clear, no depth).
  void DrawOverlay(const scene::Overlay& overlay, int width, int height);

  /// Off: the cloud is drawn into the layer every frame (the picture is the same; for
  /// measuring and testing). On by default.
  void SetCloudCache(bool on);

  const DrawStats& Stats() const { return stats_; }
  RenderStyle& Style() { return style_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderStyle style_;
  DrawStats stats_;
};

}  // namespace sticky::render
