// Text for overlays: Dear ImGui's built-in font (ProggyClean) rasterised by its font atlas
// into a GL texture, and laid out as textured quads. No ImGui context is needed for this.
#pragma once

#include <epoxy/gl.h>

#include <memory>
#include <vector>

#include "sticky/scene/scene.h"

struct ImFontAtlas;
struct ImFont;

namespace sticky::render::internal {

/// An overlay vertex: pixels (x right, y down), texture coordinates (u < 0: untextured),
/// RGBA.
struct OverlayVertex {
  float x, y, u, v, r, g, b, a;
};

/// Appends two triangles of one colour covering [min, max] (pixels).
void AppendRect(const Eigen::Vector2f& min, const Eigen::Vector2f& max, const scene::Colour& colour,
                std::vector<OverlayVertex>* out);

class Font {
 public:
  /// Builds the atlas and uploads it as a GL_R8 texture in the current context.
  Font();
  ~Font();
  Font(const Font&) = delete;
  Font& operator=(const Font&) = delete;

  GLuint Texture() const { return texture_; }
  /// Width in pixels of `text` drawn `height_px` high.
  float Width(const std::string& text, float height_px) const;
  /// Appends the glyph quads of `text` placed as Text2D says (anchor, align, height).
  void Append(const scene::Text2D& text, std::vector<OverlayVertex>* out) const;

 private:
  std::unique_ptr<ImFontAtlas> atlas_;
  ImFont* font_ = nullptr;  // owned by atlas_
  GLuint texture_ = 0;
};

}  // namespace sticky::render::internal
