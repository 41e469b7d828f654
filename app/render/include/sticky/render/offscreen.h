// Rendering with no display: an EGL context on Mesa's surfaceless platform, a multisampled
// framebuffer to draw into, its pixels read back, and PNG files.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sticky/render/renderer.h"

namespace sticky::render {

/// RGBA8 pixels, the top row first.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgba;
  const uint8_t* At(int x, int y) const {
    return rgba.data() + 4 * (static_cast<size_t>(y) * static_cast<size_t>(width) + x);
  }
};

/// How hard WritePng compresses: stb's zlib level (stb takes 5 at the least) and its row
/// filter (-1: the best of PNG's five for each row, tried one by one; 0 to 4: that one for
/// every row).
struct PngEncoding {
  int level = 6;    ///< zlib, 0 (none) to 9 (smallest)
  int filter = -1;  ///< the row filter: -1 each row's best (libpng's heuristic), 0 none to 4 Paeth
};
/// For the frames of a run: quicker to write than the default, for somewhat larger files
/// (tests/bench/RESULTS.md).
inline constexpr PngEncoding kFastPng{3, 0};

/// Writes a PNG through a temporary file renamed into place (a failed write leaves any old
/// file as it was). Throws RenderError naming the path and the reason. Safe to call from
/// several threads at once (libpng, no global state).
void WritePng(const std::string& path, const Image& image, const PngEncoding& encoding = {});
/// Reads a PNG as RGBA8. Throws RenderError naming the path and the reason.
Image ReadPng(const std::string& path);

/// An OpenGL 3.3 core context with no window and no display (EGL, surfaceless platform),
/// current on the creating thread. Create() throws RenderError with what failed and what to
/// install or try.
class EglContext {
 public:
  static std::unique_ptr<EglContext> Create();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  void MakeCurrent();
  /// "OpenGL 4.5 (Core Profile) Mesa 22.3.6, llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string Describe() const;

 private:
  EglContext() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A framebuffer of its own (colour and depth, `samples` x multisampled) to draw into, and a
/// resolved copy to read back. Needs a current context; GL objects belong to it.
class OffscreenTarget {
 public:
  OffscreenTarget(int width, int height, int samples = 4);
  ~OffscreenTarget();
  OffscreenTarget(const OffscreenTarget&) = delete;
  OffscreenTarget& operator=(const OffscreenTarget&) = delete;
  /// Binds the multisampled framebuffer and sets the viewport to the whole of it.
  void Bind();
  /// Resolves the samples and reads the pixels (top row first).
  Image Read();
  int Width() const { return width_; }
  int Height() const { return height_; }

 private:
  int width_, height_, samples_;
  unsigned msaa_fbo_ = 0, msaa_colour_ = 0, msaa_depth_ = 0, fbo_ = 0, colour_ = 0;
};

}  // namespace sticky::render
