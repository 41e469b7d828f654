#include "sticky/render/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "cloud_patch.h"
#include "gl_util.h"
#include "meshes.h"
#include "sticky/render/shaders.h"
#include "text.h"

namespace sticky::render {
namespace {

using internal::OverlayVertex;
using internal::Program;

// a solid with alpha at or above this is opaque (drawn first, writing depth)
constexpr float kOpaqueAlpha = 0.999f;
// the frozen banner: a red band across the top, its height a share of the image's
constexpr float kBannerShare = 0.09f;
constexpr float kBannerMinPx = 24.0f;
const scene::Colour kBannerColour{0.78f, 0.08f, 0.08f, 0.88f};

// a tick's end: position and packed RGBA8 (16 bytes)
struct TickVertex {
  float x, y, z;
  uint32_t rgba;
};

struct LineVertex {
  float x, y, z, r, g, b, a, width;
};

void* Offset(size_t bytes) {
  return reinterpret_cast<void*>(bytes);
}

// a vertex array and its buffer, both made and left bound for the attributes that follow
void NewVertexArray(GLuint* vao, GLuint* vbo) {
  glGenVertexArrays(1, vao);
  glGenBuffers(1, vbo);
  glBindVertexArray(*vao);
  glBindBuffer(GL_ARRAY_BUFFER, *vbo);
}

void AppendLine(const scene::Polyline& line, std::vector<LineVertex>* out) {
  const auto& c = line.colour;
  auto put = [&](const Eigen::Vector3f& p) {
    out->push_back({p.x(), p.y(), p.z(), c.x(), c.y(), c.z(), c.w(), line.width_px});
  };
  const size_t n = line.points.size();
  if (line.segments) {
    for (size_t i = 0; i + 1 < n; i += 2) {
      put(line.points[i]);
      put(line.points[i + 1]);
    }
  } else {
    for (size_t i = 0; i + 1 < n; ++i) {
      put(line.points[i]);
      put(line.points[i + 1]);
    }
  }
}

// a 2D segment as a quad width_px across
void AppendLine2D(const scene::Line2D& line, std::vector<OverlayVertex>* out) {
  Eigen::Vector2f d = line.b - line.a;
  const float len = d.norm();
  d = len > 1e-6f ? Eigen::Vector2f(d / len) : Eigen::Vector2f(1.0f, 0.0f);
  const Eigen::Vector2f n = 0.5f * std::max(line.width_px, 1.0f) * Eigen::Vector2f(-d.y(), d.x());
  const auto& c = line.colour;
  auto v = [&](const Eigen::Vector2f& p) {
    return OverlayVertex{p.x(), p.y(), -1, -1, c.x(), c.y(), c.z(), c.w()};
  };
  const OverlayVertex a0 = v(line.a - n), a1 = v(line.a + n), b0 = v(line.b - n),
                      b1 = v(line.b + n);
  out->insert(out->end(), {a0, b0, b1, a0, b1, a1});
}

// frames a camera holds still before the cloud's layer is drawn again (Renderer::Draw)
constexpr int kStillFrames = 2;

// writes bytes into the bound array buffer, growing its storage (by half again) only when
// they do not fit: new storage each frame costs page faults on llvmpipe
void WriteArrayBuffer(const void* data, size_t bytes, size_t* capacity) {
  if (bytes > *capacity) {
    *capacity = bytes + bytes / 2;
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(*capacity), nullptr, GL_DYNAMIC_DRAW);
  }
  if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
}

}  // namespace

struct Renderer::Impl {
  Program mesh{"mesh", shaders::kMeshVert, shaders::kMeshFrag};
  Program line{"line", shaders::kLineVert, shaders::kFlatFrag, shaders::kLineGeom};
  Program cloud{"cloud", shaders::kCloudVert, shaders::kCloudFrag};
  Program ticks{"ticks", shaders::kTickVert, shaders::kFlatFrag};
  Program overlay{"overlay", shaders::kOverlayVert, shaders::kOverlayFrag};
  internal::Font font;

  // the four unit meshes at each level of detail in one buffer: where each starts and how
  // many vertices it has, by shape and level
  GLuint mesh_vao = 0, mesh_vbo = 0;
  using MeshRanges = std::array<std::array<GLint, internal::kLodSlices.size()>, 4>;
  MeshRanges mesh_first{}, mesh_count{};
  GLuint line_vao = 0, line_vbo = 0;
  // the cloud's and the ticks' element buffers list the points a patch draws again
  GLuint cloud_vao = 0, cloud_vbo = 0, cloud_ebo = 0;
  GLuint tick_vao = 0, tick_vbo = 0, tick_ebo = 0;
  GLuint overlay_vao = 0, overlay_vbo = 0;

  // uniform locations
  GLint mesh_model_view, mesh_projection, mesh_normal, mesh_colour, mesh_light, mesh_ortho;
  GLint line_vp, line_viewport;
  GLint cloud_vp, cloud_size, ticks_vp;
  GLint overlay_viewport, overlay_font;

  // scratch kept between frames so a steady scene allocates nothing
  std::vector<LineVertex> line_vertices;
  std::vector<OverlayVertex> overlay_vertices;
  std::vector<TickVertex> tick_vertices;
  std::vector<uint32_t> tick_indices;
  // what the cloud's and ticks' vertex buffers hold now, and how many bytes they have room
  // for: a cloud drawn again unchanged (a turning camera) is not uploaded again, and a
  // changed one is written into the storage there is
  struct Uploaded {
    bool valid = false, ticks = false;
    float tick_scale = 0;
    std::vector<scene::CloudPoint> points;
    size_t cloud_bytes = 0, tick_bytes = 0;
  } uploaded;
  internal::CloudPatch patch;
  std::vector<const scene::Solid*> blended;

  // the cloud's layer: a framebuffer like the bound one (size, samples) holding the
  // background and the cloud, and what it was drawn from
  struct CloudLayer {
    GLuint fbo = 0, colour = 0, depth = 0;
    int width = 0, height = 0, samples = -1;
    bool valid = false;   // holds the cloud the fields below describe
    uint8_t stencil = 0;  // the last patch's rectangles have it in the stencil, the rest not
    std::vector<internal::PointReach> reaches;  // of `points`, once a patch has needed them
    std::vector<scene::CloudPoint> points;
    float size_px = 0, tick_scale = 0;
    bool ticks = false;
    Eigen::Matrix4f view_projection = Eigen::Matrix4f::Zero();
    scene::Colour background = scene::Colour::Zero();
  } layer;
  bool cache = true;
  // the last frame's camera (none after SetCloudCache), and the frames since it last
  // changed, to tell a moving camera
  std::optional<Eigen::Matrix4f> last_view_projection;
  int still_frames = kStillFrames;
  // a framebuffer the layer cannot be copied into (its depth format differs): the cloud
  // is drawn straight into it instead
  GLint uncopyable_fbo = -1;

  Impl();
  ~Impl();
  // makes the cloud's points and ticks the vertex buffers' contents
  void UploadCloud(const scene::PointCloud& cloud);
  // draws the uploaded cloud, ticks (lines) then points: all of it, or with a patch, each of
  // its rectangles cleared and the points listed for it drawn there (held to it by the
  // stencil)
  void DrawCloud(const scene::PointCloud& cloud, const Eigen::Matrix4f& view_projection,
                 const internal::CloudPatch* patch, DrawStats* stats);
  // makes the layer width x height with `samples`; false when the driver refuses
  bool ResizeLayer(int width, int height, int samples);
  void FreeLayer();
  void DrawOverlayVertices(int width, int height, int* draw_calls);

  // Draw's phases, in the order Draw calls them, and what they share: the viewport, the
  // camera and the light
  struct FrameView {
    int width = 0, height = 0;  // px
    float w = 0, h = 0;         // the same as floats
    Eigen::Matrix4f view, projection, view_projection;
    Eigen::Vector3f light;  // toward the key light, eye space, unit
    scene::Colour background;
    bool orthographic = false;
    float px_per_clip = 0, w_gradient = 0;  // for the solids' level of detail
  };
  // sets the viewport and the state every phase starts from
  FrameView BeginFrame(const scene::Camera& camera, const RenderStyle& style, int width,
                       int height);
  // the background and the cloud before the solids; false when the cloud is still to draw
  bool DrawCloudFirst(const scene::PointCloud& pc, const FrameView& f, DrawStats* stats);
  // copies the layer in, drawn again or patched first if the cloud changed; false when it
  // could not be
  bool DrawCloudFromLayer(const scene::PointCloud& pc, const FrameView& f, GLint target,
                          GLint samples, DrawStats* stats);
  void RedrawLayer(const scene::PointCloud& pc, const FrameView& f, bool same_look,
                   DrawStats* stats);
  void DrawSolid(const scene::Solid& s, const FrameView& f, DrawStats* stats);
  void DrawOpaqueSolids(const std::vector<scene::Solid>& solids, const FrameView& f,
                        DrawStats* stats);
  // uploads every line, draws the depth-tested ones; returns how many vertices they have
  size_t DrawLines(const std::vector<scene::Polyline>& lines, const FrameView& f, DrawStats* stats);
  void DrawBlendedSolids(const FrameView& f, DrawStats* stats);
  void DrawLinesOnTop(size_t depth_tested, DrawStats* stats);
  void DrawFrozenBanner(const std::string& banner, const FrameView& f, DrawStats* stats);
};

Renderer::Impl::Impl() {
  mesh_model_view = mesh.Uniform("u_model_view");
  mesh_projection = mesh.Uniform("u_projection");
  mesh_normal = mesh.Uniform("u_normal_matrix");
  mesh_colour = mesh.Uniform("u_colour");
  mesh_light = mesh.Uniform("u_light_dir");
  mesh_ortho = mesh.Uniform("u_orthographic");
  line_vp = line.Uniform("u_view_projection");
  line_viewport = line.Uniform("u_viewport");
  cloud_vp = cloud.Uniform("u_view_projection");
  cloud_size = cloud.Uniform("u_size_px");
  ticks_vp = ticks.Uniform("u_view_projection");
  overlay_viewport = overlay.Uniform("u_viewport");
  overlay_font = overlay.Uniform("u_font");

  // meshes: position at 0, normal at 1
  std::vector<float> all;
  for (size_t s = 0; s < 4; ++s) {
    const auto shape = static_cast<scene::Primitive>(s);
    for (size_t k = 0; k < internal::kLodSlices.size(); ++k) {
      // a box has one mesh at every level
      if (shape == scene::Primitive::kBox && k > 0) {
        mesh_first[s][k] = mesh_first[s][0];
        mesh_count[s][k] = mesh_count[s][0];
        continue;
      }
      const std::vector<float> m = internal::UnitMesh(shape, internal::kLodSlices[k]);
      mesh_first[s][k] = static_cast<GLint>(all.size() / 6);
      mesh_count[s][k] = static_cast<GLint>(m.size() / 6);
      all.insert(all.end(), m.begin(), m.end());
    }
  }
  NewVertexArray(&mesh_vao, &mesh_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(float)), all.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), Offset(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), Offset(3 * sizeof(float)));

  // lines: position, colour, width
  NewVertexArray(&line_vao, &line_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(LineVertex), Offset(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, sizeof(LineVertex), Offset(3 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, sizeof(LineVertex), Offset(7 * sizeof(float)));

  // the cloud: the points as they are in scene::CloudPoint, one vertex each
  const scene::CloudPoint probe;
  const auto base = reinterpret_cast<const char*>(&probe);
  const size_t off_p = static_cast<size_t>(reinterpret_cast<const char*>(&probe.p) - base);
  const size_t off_rgba = static_cast<size_t>(reinterpret_cast<const char*>(&probe.rgba) - base);
  const auto stride = static_cast<GLsizei>(sizeof(scene::CloudPoint));
  NewVertexArray(&cloud_vao, &cloud_vbo);
  glGenBuffers(1, &cloud_ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, cloud_ebo);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, stride, Offset(off_p));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, Offset(off_rgba));

  // the ticks: two ends a prototype, position and packed colour
  NewVertexArray(&tick_vao, &tick_vbo);
  glGenBuffers(1, &tick_ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, tick_ebo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(TickVertex), Offset(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(TickVertex),
                        Offset(3 * sizeof(float)));

  // overlays: pixels, uv, colour
  NewVertexArray(&overlay_vao, &overlay_vbo);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), Offset(0));
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), Offset(2 * sizeof(float)));
  glEnableVertexAttribArray(2);
  glVertexAttribPointer(2, 4, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), Offset(4 * sizeof(float)));
  glBindVertexArray(0);
  glBindBuffer(GL_ARRAY_BUFFER, 0);

  const std::string errors = internal::TakeGlErrors();
  if (!errors.empty()) throw RenderError("GL: setting up the renderer failed (" + errors + ")");
}

void Renderer::Impl::FreeLayer() {
  if (layer.fbo != 0) glDeleteFramebuffers(1, &layer.fbo);
  const GLuint rbos[] = {layer.colour, layer.depth};
  glDeleteRenderbuffers(2, rbos);
  layer.fbo = layer.colour = layer.depth = 0;
  layer.width = layer.height = 0;
  layer.samples = -1;
  layer.valid = false;
}

bool Renderer::Impl::ResizeLayer(int width, int height, int samples) {
  FreeLayer();
  GLint bound = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &bound);
  glGenFramebuffers(1, &layer.fbo);
  glGenRenderbuffers(1, &layer.colour);
  glGenRenderbuffers(1, &layer.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, layer.colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, layer.depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH24_STENCIL8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, layer.fbo);
  glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                            layer.colour);
  glFramebufferRenderbuffer(GL_DRAW_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                            layer.depth);
  const bool complete = glCheckFramebufferStatus(GL_DRAW_FRAMEBUFFER) == GL_FRAMEBUFFER_COMPLETE;
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(bound));
  if (!internal::TakeGlErrors().empty() || !complete) {
    FreeLayer();
    return false;
  }
  layer.width = width;
  layer.height = height;
  layer.samples = samples;
  return true;
}

void Renderer::Impl::UploadCloud(const scene::PointCloud& pc) {
  Uploaded& u = uploaded;
  const size_t bytes = pc.points.size() * sizeof(scene::CloudPoint);
  if (u.valid && u.ticks == pc.ticks && (!pc.ticks || u.tick_scale == pc.tick_scale) &&
      u.points.size() == pc.points.size() &&
      std::memcmp(u.points.data(), pc.points.data(), bytes) == 0) {
    return;
  }
  if (pc.ticks) {
    tick_vertices.resize(2 * pc.points.size());
    for (size_t i = 0; i < pc.points.size(); ++i) {
      const scene::CloudPoint& c = pc.points[i];
      // a little darker than the sprite
      uint32_t rgba = c.rgba & 0xff000000u;
      for (int k = 0; k < 3; ++k) rgba |= (((c.rgba >> (8 * k)) & 0xffu) * 7u / 10u) << (8 * k);
      const Eigen::Vector3f e = c.p + pc.tick_scale * c.v;
      tick_vertices[2 * i] = {c.p.x(), c.p.y(), c.p.z(), rgba};
      tick_vertices[2 * i + 1] = {e.x(), e.y(), e.z(), rgba};
    }
    glBindBuffer(GL_ARRAY_BUFFER, tick_vbo);
    WriteArrayBuffer(tick_vertices.data(), tick_vertices.size() * sizeof(TickVertex),
                     &u.tick_bytes);
  }
  glBindBuffer(GL_ARRAY_BUFFER, cloud_vbo);
  WriteArrayBuffer(pc.points.data(), bytes, &u.cloud_bytes);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  u.valid = true;
  u.ticks = pc.ticks;
  u.tick_scale = pc.tick_scale;
  u.points.assign(pc.points.begin(), pc.points.end());
}

void Renderer::Impl::DrawCloud(const scene::PointCloud& pc, const Eigen::Matrix4f& view_projection,
                               const internal::CloudPatch* patch, DrawStats* stats) {
  const size_t n = pc.points.size();
  if (patch != nullptr) {
    // the rectangles cleared, their stencil set to a value no other pixel has (a new one
    // each patch, the whole stencil cleared when they run out), and the points to draw
    // again listed for the element buffers
    if (++layer.stencil == 0) {
      glClear(GL_STENCIL_BUFFER_BIT);
      layer.stencil = 1;
    }
    glEnable(GL_SCISSOR_TEST);
    glClearStencil(layer.stencil);
    for (const internal::PixelRect& rect : patch->rects) {
      glScissor(rect.x, rect.y, rect.width, rect.height);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    }
    glClearStencil(0);
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_EQUAL, layer.stencil, 0xff);
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glBindVertexArray(cloud_vao);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(patch->points.size() * sizeof(uint32_t)),
                 patch->points.data(), GL_STREAM_DRAW);
    if (pc.ticks) {
      tick_indices.resize(2 * patch->points.size());
      for (size_t j = 0; j < patch->points.size(); ++j) {
        tick_indices[2 * j] = 2 * patch->points[j];
        tick_indices[2 * j + 1] = 2 * patch->points[j] + 1;
      }
      glBindVertexArray(tick_vao);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                   static_cast<GLsizeiptr>(tick_indices.size() * sizeof(uint32_t)),
                   tick_indices.data(), GL_STREAM_DRAW);
    }
  }
  // per_point vertices a point: all of them, or each rectangle's list scissored to it
  auto draw = [&](GLenum mode, size_t per_point) {
    if (patch == nullptr) {
      glDrawArrays(mode, 0, static_cast<GLsizei>(per_point * n));
      ++stats->draw_calls;
      return;
    }
    for (size_t k = 0; k < patch->rects.size(); ++k) {
      const size_t first = patch->first[k], count = patch->first[k + 1] - first;
      if (count == 0) continue;
      // scissored a pixel wider and held to the rectangle by the stencil: scissored to it
      // exactly, llvmpipe left samples of its edge pixels undrawn under multisampling
      // (CloudCacheTest.APatchedLayerEqualsOneDrawnAfresh)
      const internal::PixelRect& rect = patch->rects[k];
      glScissor(rect.x - 1, rect.y - 1, rect.width + 2, rect.height + 2);
      glDrawElements(mode, static_cast<GLsizei>(per_point * count), GL_UNSIGNED_INT,
                     Offset(per_point * first * sizeof(uint32_t)));
      ++stats->draw_calls;
    }
  };
  if (pc.ticks) {
    glBindVertexArray(tick_vao);
    ticks.Use();
    glUniformMatrix4fv(ticks_vp, 1, GL_FALSE, view_projection.data());
    draw(GL_LINES, 2);
  }
  glBindVertexArray(cloud_vao);
  cloud.Use();
  glUniformMatrix4fv(cloud_vp, 1, GL_FALSE, view_projection.data());
  glUniform1f(cloud_size, std::max(pc.size_px, 1.0f));
  glEnable(GL_PROGRAM_POINT_SIZE);
  draw(GL_POINTS, 1);
  glDisable(GL_PROGRAM_POINT_SIZE);
  glBindVertexArray(0);
  if (patch != nullptr) {
    glDisable(GL_SCISSOR_TEST);
    glDisable(GL_STENCIL_TEST);
  }
  stats->cloud_points_drawn = static_cast<int>(patch != nullptr ? patch->points.size() : n);
}

Renderer::Impl::~Impl() {
  FreeLayer();
  const GLuint vaos[] = {mesh_vao, line_vao, cloud_vao, tick_vao, overlay_vao};
  const GLuint buffers[] = {mesh_vbo, line_vbo, cloud_vbo,  cloud_ebo,
                            tick_vbo, tick_ebo, overlay_vbo};
  glDeleteVertexArrays(5, vaos);
  glDeleteBuffers(7, buffers);
}

void Renderer::Impl::DrawOverlayVertices(int width, int height, int* draw_calls) {
  if (overlay_vertices.empty()) return;
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  overlay.Use();
  glUniform2f(overlay_viewport, static_cast<float>(width), static_cast<float>(height));
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, font.Texture());
  glUniform1i(overlay_font, 0);
  glBindVertexArray(overlay_vao);
  glBindBuffer(GL_ARRAY_BUFFER, overlay_vbo);
  glBufferData(GL_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(overlay_vertices.size() * sizeof(OverlayVertex)),
               overlay_vertices.data(), GL_STREAM_DRAW);
  glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(overlay_vertices.size()));
  ++*draw_calls;
  glBindVertexArray(0);
}

Renderer::Impl::FrameView Renderer::Impl::BeginFrame(const scene::Camera& camera,
                                                     const RenderStyle& style, int width,
                                                     int height) {
  FrameView f;
  f.width = width;
  f.height = height;
  f.w = static_cast<float>(width);
  f.h = static_cast<float>(height);
  f.background = style.background;
  f.orthographic = camera.orthographic;

  glViewport(0, 0, width, height);
  const scene::Colour& bg = f.background;
  glClearColor(bg.x(), bg.y(), bg.z(), bg.w());
  glDepthMask(GL_TRUE);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);

  f.view = camera.View();
  f.projection = camera.Projection(static_cast<double>(width) / height);
  f.view_projection = f.projection * f.view;
  Eigen::Vector3f light = style.light_dir_eye;
  f.light = light.norm() > 1e-6f ? Eigen::Vector3f(light.normalized()) : Eigen::Vector3f::UnitZ();
  // a solid's radius in pixels is its radius times px_per_clip over the clip w of its
  // nearest point (w's gradient in eye space gives how much nearer than its centre a shape
  // can come)
  f.px_per_clip = 0.5f * std::max(f.projection(0, 0) * f.w, f.projection(1, 1) * f.h);
  f.w_gradient = f.projection.block<1, 3>(3, 0).norm();
  return f;
}

bool Renderer::Impl::DrawCloudFirst(const scene::PointCloud& pc, const FrameView& f,
                                    DrawStats* stats) {
  // the background and the cloud from the layer (patched where a few points changed, drawn
  // again when more did or the camera moved), copied in colour and depth; or, while the
  // camera moves or where the layer cannot be copied, straight in
  GLint target = 0, samples = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &target);
  glGetIntegerv(GL_SAMPLES, &samples);
  // a camera moving frame after frame (an orbit, the follow camera) would draw the layer
  // whole each frame and copy it: the cloud goes straight in, first, as the layer would
  // have it, until the camera has held still for a few frames (a drag's pause of a frame
  // would otherwise draw the layer whole for one copy)
  // (CloudCacheTest.AMovingCameraDrawsTheCloudStraightAsTheLayerWould)
  if (last_view_projection.has_value() && *last_view_projection != f.view_projection) {
    still_frames = 0;
  } else if (still_frames < kStillFrames) {
    ++still_frames;
  }
  last_view_projection = f.view_projection;
  const bool moving = cache && still_frames < kStillFrames;
  const bool layered = !pc.points.empty() && target != uncopyable_fbo;
  if (layered && moving) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    glDisable(GL_CULL_FACE);
    glDisable(GL_BLEND);
    UploadCloud(pc);
    DrawCloud(pc, f.view_projection, nullptr, stats);
    stats->cloud_direct = true;
    return true;
  }
  if (layered) return DrawCloudFromLayer(pc, f, target, samples, stats);
  return false;
}

bool Renderer::Impl::DrawCloudFromLayer(const scene::PointCloud& pc, const FrameView& f,
                                        GLint target, GLint samples, DrawStats* stats) {
  CloudLayer& l = layer;
  const bool fits = l.width == f.width && l.height == f.height && l.samples == samples;
  if (!fits && !ResizeLayer(f.width, f.height, samples)) return false;
  // drawn as it was but for the points: patched where they changed (cloud_patch.h)
  const bool same_look = cache && l.valid && l.size_px == pc.size_px && l.ticks == pc.ticks &&
                         l.tick_scale == pc.tick_scale && l.view_projection == f.view_projection &&
                         l.background == f.background;
  const size_t bytes = pc.points.size() * sizeof(scene::CloudPoint);
  const bool same = same_look && l.points.size() == pc.points.size() &&
                    std::memcmp(l.points.data(), pc.points.data(), bytes) == 0;
  if (!same) RedrawLayer(pc, f, same_look, stats);
  GLint read = 0;
  glGetIntegerv(GL_READ_FRAMEBUFFER_BINDING, &read);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, l.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, static_cast<GLuint>(target));
  // stencil too though nothing uses it: with the whole depth-stencil format Mesa copies
  // the samples' memory, with depth alone it runs a slower shader that keeps the stencil
  // (tests/bench/RESULTS.md, section 7)
  glBlitFramebuffer(0, 0, f.width, f.height, 0, 0, f.width, f.height,
                    GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, static_cast<GLuint>(read));
  const bool cloud_in = internal::TakeGlErrors().empty();
  if (cloud_in) {
    stats->cloud_cached = same;
  } else {
    // (a window's depth format unlike the layer's) from now on the cloud goes straight in
    uncopyable_fbo = target;
    FreeLayer();
  }
  return cloud_in;
}

void Renderer::Impl::RedrawLayer(const scene::PointCloud& pc, const FrameView& f, bool same_look,
                                 DrawStats* stats) {
  CloudLayer& l = layer;
  patch.full = true;
  if (same_look) {
    internal::PlanCloudPatch(l.points, pc, f.view_projection, f.width, f.height, &l.reaches,
                             &patch);
  }
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, l.fbo);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  UploadCloud(pc);
  if (patch.full) {
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
    l.stencil = 0;
    l.reaches.clear();
    DrawCloud(pc, f.view_projection, nullptr, stats);
  } else {
    DrawCloud(pc, f.view_projection, &patch, stats);
    stats->cloud_patched = true;
  }
  l.points.assign(pc.points.begin(), pc.points.end());
  l.size_px = pc.size_px;
  l.ticks = pc.ticks;
  l.tick_scale = pc.tick_scale;
  l.view_projection = f.view_projection;
  l.background = f.background;
  l.valid = true;
}

void Renderer::Impl::DrawSolid(const scene::Solid& s, const FrameView& f, DrawStats* stats) {
  Eigen::Matrix4d model = s.X_WS.matrix();
  model.topLeftCorner<3, 3>() *= s.scale.asDiagonal();
  const Eigen::Matrix4f model_view = f.view * model.cast<float>();
  const Eigen::Matrix3f linear = model_view.topLeftCorner<3, 3>();
  // a solid flattened to nothing has no normals and shows nothing
  if (std::abs(linear.determinant()) < 1e-15f) return;
  const Eigen::Matrix3f normal = linear.inverse().transpose();
  glUniformMatrix4fv(mesh_model_view, 1, GL_FALSE, model_view.data());
  glUniformMatrix3fv(mesh_normal, 1, GL_FALSE, normal.data());
  glUniform4fv(mesh_colour, 1, s.colour.data());
  const auto k = static_cast<size_t>(s.shape);
  size_t lod = internal::kLodSlices.size() - 1;
  if (s.shape != scene::Primitive::kBox) {
    const Eigen::Vector3f sc = s.scale.cast<float>().cwiseAbs();
    // the round part's radius: a sphere's largest, a cylinder's or cone's across its axis
    const float radius =
        0.5f * (s.shape == scene::Primitive::kSphere ? sc.maxCoeff() : std::max(sc.x(), sc.y()));
    const float w_near =
        f.projection.row(3).dot(model_view.col(3)) - 0.5f * sc.norm() * f.w_gradient;
    if (w_near > 1e-6f) {
      lod = static_cast<size_t>(internal::LodFor(radius * f.px_per_clip / w_near));
    }
  }
  glDrawArrays(GL_TRIANGLES, mesh_first[k][lod], mesh_count[k][lod]);
  ++stats->draw_calls;
  ++stats->solids;
  stats->triangles += mesh_count[k][lod] / 3;
}

void Renderer::Impl::DrawOpaqueSolids(const std::vector<scene::Solid>& solids, const FrameView& f,
                                      DrawStats* stats) {
  // one draw each (a few dozen a frame), the mesh chosen by its range in one buffer and its
  // level of detail by how large it comes out; the see-through ones kept for later
  mesh.Use();
  glUniformMatrix4fv(mesh_projection, 1, GL_FALSE, f.projection.data());
  glUniform3fv(mesh_light, 1, f.light.data());
  glUniform1i(mesh_ortho, f.orthographic ? 1 : 0);
  glBindVertexArray(mesh_vao);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glDisable(GL_BLEND);
  blended.clear();
  for (const scene::Solid& s : solids) {
    if (s.colour.w() >= kOpaqueAlpha) {
      DrawSolid(s, f, stats);
    } else {
      blended.push_back(&s);
    }
  }
}

size_t Renderer::Impl::DrawLines(const std::vector<scene::Polyline>& lines, const FrameView& f,
                                 DrawStats* stats) {
  // widened by the geometry shader, so no culling; blended for their alpha. All are
  // uploaded now, the ones on top drawn last
  glDisable(GL_CULL_FACE);
  glEnable(GL_BLEND);
  line_vertices.clear();
  for (const scene::Polyline& l : lines) {
    if (!l.on_top) AppendLine(l, &line_vertices);
  }
  const size_t depth_tested = line_vertices.size();
  for (const scene::Polyline& l : lines) {
    if (l.on_top) AppendLine(l, &line_vertices);
  }
  if (!line_vertices.empty()) {
    line.Use();
    // set for the lines on top too, drawn later with this program
    glUniformMatrix4fv(line_vp, 1, GL_FALSE, f.view_projection.data());
    glUniform2f(line_viewport, f.w, f.h);
    glBindVertexArray(line_vao);
    glBindBuffer(GL_ARRAY_BUFFER, line_vbo);
    glBufferData(GL_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(line_vertices.size() * sizeof(LineVertex)),
                 line_vertices.data(), GL_STREAM_DRAW);
    if (depth_tested > 0) {
      glDrawArrays(GL_LINES, 0, static_cast<GLsizei>(depth_tested));
      ++stats->draw_calls;
    }
    stats->line_vertices = static_cast<int>(line_vertices.size());
  }
  return depth_tested;
}

void Renderer::Impl::DrawBlendedSolids(const FrameView& f, DrawStats* stats) {
  // farthest first, testing depth but not writing it
  if (blended.empty()) return;
  auto depth = [&](const scene::Solid* s) {
    const Eigen::Vector4f p(static_cast<float>(s->X_WS.translation().x()),
                            static_cast<float>(s->X_WS.translation().y()),
                            static_cast<float>(s->X_WS.translation().z()), 1.0f);
    return (f.view * p).z();
  };
  std::stable_sort(
      blended.begin(), blended.end(),
      [&](const scene::Solid* a, const scene::Solid* b) { return depth(a) < depth(b); });
  mesh.Use();
  glBindVertexArray(mesh_vao);
  glEnable(GL_CULL_FACE);
  glDepthMask(GL_FALSE);
  for (const scene::Solid* s : blended) DrawSolid(*s, f, stats);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE);
}

void Renderer::Impl::DrawLinesOnTop(size_t depth_tested, DrawStats* stats) {
  // (the gaze ray through the head) over everything in the scene
  if (line_vertices.size() <= depth_tested) return;
  line.Use();
  glBindVertexArray(line_vao);
  glDisable(GL_DEPTH_TEST);
  glDrawArrays(GL_LINES, static_cast<GLint>(depth_tested),
               static_cast<GLsizei>(line_vertices.size() - depth_tested));
  glEnable(GL_DEPTH_TEST);
  ++stats->draw_calls;
}

void Renderer::Impl::DrawFrozenBanner(const std::string& banner, const FrameView& f,
                                      DrawStats* stats) {
  const float w = f.w;
  const float band = std::max(kBannerMinPx, kBannerShare * f.h);
  overlay_vertices.clear();
  internal::AppendRect({0.0f, 0.0f}, {w, band}, kBannerColour, &overlay_vertices);
  scene::Text2D text;
  text.text = banner.empty() ? std::string("FROZEN") : banner;
  text.at = {0.5f * w, 0.5f * band};
  text.align = 0.5f;
  text.height_px = std::round(0.6f * band);
  // a long banner shrinks to fit the width
  const float text_w = font.Width(text.text, text.height_px);
  if (text_w > 0.96f * w) text.height_px *= 0.96f * w / text_w;
  text.colour = {1.0f, 1.0f, 1.0f, 1.0f};
  font.Append(text, &overlay_vertices);
  DrawOverlayVertices(f.width, f.height, &stats->draw_calls);
  glEnable(GL_DEPTH_TEST);
}

Renderer::Renderer(const RenderStyle& style) : style_(style) {
  // with no current context glGetString gives nothing (and most other calls would crash)
  if (glGetString(GL_VERSION) == nullptr) {
    throw RenderError(
        "GL: no current OpenGL context (create an EglContext or a window's context first)");
  }
  if (epoxy_gl_version() < 33) {
    throw RenderError("GL: the context is OpenGL " + std::to_string(epoxy_gl_version() / 10) + "." +
                      std::to_string(epoxy_gl_version() % 10) +
                      ", the renderer needs 3.3 core (Mesa's llvmpipe gives 4.5)");
  }
  impl_ = std::make_unique<Impl>();
}

Renderer::~Renderer() = default;

void Renderer::Draw(const scene::SceneFrame& frame, const scene::Camera& camera, int width,
                    int height) {
  if (width <= 0 || height <= 0) {
    throw RenderError("Renderer::Draw: the viewport is " + std::to_string(width) + " x " +
                      std::to_string(height) + " pixels; it needs at least 1 x 1");
  }
  Impl& r = *impl_;
  stats_ = DrawStats{};
  const Impl::FrameView f = r.BeginFrame(camera, style_, width, height);

  // the cloud first, with the background, where it can come in before the solids
  const scene::PointCloud& cloud = frame.prototypes;
  const bool cloud_in = r.DrawCloudFirst(cloud, f, &stats_);
  if (!cloud_in) glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  if (!cloud.points.empty()) stats_.points = static_cast<int>(cloud.points.size());

  r.DrawOpaqueSolids(frame.solids, f, &stats_);
  const size_t depth_tested = r.DrawLines(frame.lines, f, &stats_);

  // the cloud after the opaque solids and lines when it could not come from the layer
  if (!cloud_in && !cloud.points.empty()) {
    r.UploadCloud(cloud);
    r.DrawCloud(cloud, f.view_projection, nullptr, &stats_);
  }

  r.DrawBlendedSolids(f, &stats_);
  r.DrawLinesOnTop(depth_tested, &stats_);
  glBindVertexArray(0);

  if (frame.frozen) r.DrawFrozenBanner(frame.banner, f, &stats_);
}

void Renderer::SetCloudCache(bool on) {
  impl_->cache = on;
  impl_->last_view_projection.reset();
  impl_->still_frames = kStillFrames;
  if (!on) impl_->layer.valid = false;
}

void Renderer::DrawOverlay(const scene::Overlay& overlay, int width, int height) {
  if (width <= 0 || height <= 0) {
    throw RenderError("Renderer::DrawOverlay: the viewport is " + std::to_string(width) + " x " +
                      std::to_string(height) + " pixels; it needs at least 1 x 1");
  }
  Impl& r = *impl_;
  glViewport(0, 0, width, height);
  r.overlay_vertices.clear();
  for (const scene::Rect2D& rect : overlay.rects) {
    internal::AppendRect(rect.min, rect.max, rect.colour, &r.overlay_vertices);
  }
  for (const scene::Line2D& line : overlay.lines) AppendLine2D(line, &r.overlay_vertices);
  for (const scene::Text2D& text : overlay.texts) r.font.Append(text, &r.overlay_vertices);
  int calls = 0;
  r.DrawOverlayVertices(width, height, &calls);
  stats_.draw_calls += calls;
}

}  // namespace sticky::render
