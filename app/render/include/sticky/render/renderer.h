// The renderer: draws a scene::SceneFrame (and 2D overlays) into whatever framebuffer is bound
// in the current OpenGL 3.3+ core context, a GLFW window's or an EGL offscreen one's. GL
// through libepoxy. GLSL 330 core shaders from shaders/, compiled in at build time.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

#include "sticky/scene/camera.h"
#include "sticky/scene/scene.h"

namespace sticky::render {

/// Anything the GL side cannot do (a shader that does not compile, no context, a bad size),
/// with a message meant for the user.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RenderStyle {
  scene::Colour background{0.93f, 0.94f, 0.96f, 1.0f};
  Eigen::Vector3f light_dir_eye{-0.3f, 0.6f, 0.75f};  ///< toward the key light, eye space
};

/// What the last Draw did, for the benchmark and the app's stats.
struct DrawStats {
  int draw_calls = 0;
  int solids = 0;
  int line_vertices = 0;
  int points = 0;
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
  /// draws the frame: opaque solids lit, then lines, the prototype cloud (instanced), blended
  /// solids, and the frozen banner when the frame is frozen.
  void Draw(const scene::SceneFrame& frame, const scene::Camera& camera, int width, int height);
  /// Draws 2D rectangles, lines and text over what is there (no clear, no depth).
  void DrawOverlay(const scene::Overlay& overlay, int width, int height);

  const DrawStats& Stats() const { return stats_; }
  RenderStyle& Style() { return style_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderStyle style_;
  DrawStats stats_;
};

}  // namespace sticky::render
