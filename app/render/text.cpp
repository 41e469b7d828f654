#include "text.h"

#include <imgui.h>

#include "sticky/render/renderer.h"

namespace sticky::render::internal {
namespace {

// ImGui's default font is an ASCII bitmap font; anything else is shown as '?'
ImWchar CharOf(char c) {
  const auto u = static_cast<unsigned char>(c);
  return u >= 32 && u < 127 ? static_cast<ImWchar>(u) : static_cast<ImWchar>('?');
}

}  // namespace

void AppendRect(const Eigen::Vector2f& min, const Eigen::Vector2f& max, const scene::Colour& colour,
                std::vector<OverlayVertex>* out) {
  const float r = colour.x(), g = colour.y(), b = colour.z(), a = colour.w();
  const OverlayVertex v00{min.x(), min.y(), -1, -1, r, g, b, a};
  const OverlayVertex v10{max.x(), min.y(), -1, -1, r, g, b, a};
  const OverlayVertex v11{max.x(), max.y(), -1, -1, r, g, b, a};
  const OverlayVertex v01{min.x(), max.y(), -1, -1, r, g, b, a};
  out->insert(out->end(), {v00, v10, v11, v00, v11, v01});
}

Font::Font() : atlas_(std::make_unique<ImFontAtlas>()) {
  // ImFontAtlas allocates through ImGui::MemAlloc, which works with no context (1.86)
  font_ = atlas_->AddFontDefault();
  unsigned char* pixels = nullptr;
  int width = 0, height = 0;
  atlas_->GetTexDataAsAlpha8(&pixels, &width, &height);
  if (font_ == nullptr || pixels == nullptr || width <= 0 || height <= 0) {
    throw RenderError("text: Dear ImGui's font atlas could not be built");
  }
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, width, height, 0, GL_RED, GL_UNSIGNED_BYTE, pixels);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  // linear: the bitmap font is scaled to the asked height
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glBindTexture(GL_TEXTURE_2D, 0);
  // the pixels live in the texture now
  atlas_->ClearTexData();
}

Font::~Font() {
  glDeleteTextures(1, &texture_);
}

float Font::Width(const std::string& text, float height_px) const {
  const float scale = height_px / font_->FontSize;
  float w = 0.0f;
  for (char c : text) {
    const ImFontGlyph* g = font_->FindGlyph(CharOf(c));
    if (g != nullptr) w += g->AdvanceX * scale;
  }
  return w;
}

void Font::Append(const scene::Text2D& text, std::vector<OverlayVertex>* out) const {
  const float scale = text.height_px / font_->FontSize;
  float x = text.at.x() - text.align * Width(text.text, text.height_px);
  const float top = text.at.y() - 0.5f * text.height_px;
  const scene::Colour& c = text.colour;
  for (char ch : text.text) {
    const ImFontGlyph* g = font_->FindGlyph(CharOf(ch));
    if (g == nullptr) continue;
    if (g->Visible) {
      const float x0 = x + g->X0 * scale, x1 = x + g->X1 * scale;
      const float y0 = top + g->Y0 * scale, y1 = top + g->Y1 * scale;
      const OverlayVertex v00{x0, y0, g->U0, g->V0, c.x(), c.y(), c.z(), c.w()};
      const OverlayVertex v10{x1, y0, g->U1, g->V0, c.x(), c.y(), c.z(), c.w()};
      const OverlayVertex v11{x1, y1, g->U1, g->V1, c.x(), c.y(), c.z(), c.w()};
      const OverlayVertex v01{x0, y1, g->U0, g->V1, c.x(), c.y(), c.z(), c.w()};
      out->insert(out->end(), {v00, v10, v11, v00, v11, v01});
    }
    x += g->AdvanceX * scale;
  }
}

}  // namespace sticky::render::internal
