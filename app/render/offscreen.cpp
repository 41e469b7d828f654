#include "sticky/render/offscreen.h"

#include <epoxy/gl.h>
// after epoxy: EGL's headers must not pull in another GL header first
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <png.h>
#include <stb/stb_image.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "gl_util.h"

namespace sticky::render {
namespace {

std::string EglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    default:
      break;
  }
  char text[32];
  std::snprintf(text, sizeof(text), "EGL error 0x%04x", static_cast<unsigned>(e));
  return text;
}

[[noreturn]] void EglFail(const std::string& what, const std::string& hint) {
  throw RenderError("EGL: " + what + " (" + EglErrorName(eglGetError()) + "); " + hint);
}

// libpng reports errors by longjmp: this function holds nothing that needs destroying
// between its setjmp and libpng's calls. False on any error (the file is then incomplete).
bool EncodePng(std::FILE* file, const Image& image, int level, int filter) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_compression_level(png, std::clamp(level, 0, 9));
  static constexpr int kFilters[] = {PNG_FILTER_NONE, PNG_FILTER_SUB, PNG_FILTER_UP, PNG_FILTER_AVG,
                                     PNG_FILTER_PAETH};
  png_set_filter(png, 0, filter >= 0 && filter <= 4 ? kFilters[filter] : PNG_ALL_FILTERS);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGBA, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgba.data() + 4 * static_cast<size_t>(y) * image.width);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

// -- PNG files

void WritePng(const std::string& path, const Image& image, const PngEncoding& encoding) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != 4 * static_cast<size_t>(image.width) * image.height) {
    throw RenderError("WritePng " + path + ": the image is " + std::to_string(image.width) + " x " +
                      std::to_string(image.height) + " with " + std::to_string(image.rgba.size()) +
                      " bytes, not RGBA8 of that size");
  }
  // a temporary beside the target, renamed over it only once it is complete
  std::string tmp = path + ".tmp-XXXXXX";
  const int fd = mkstemp(tmp.data());
  if (fd < 0) {
    throw RenderError("WritePng " + path + ": cannot create " + tmp + ": " + std::strerror(errno) +
                      " (does the folder exist and can it be written?)");
  }
  std::FILE* file = fdopen(fd, "wb");
  if (file == nullptr) {
    const std::string reason = std::strerror(errno);
    close(fd);
    std::remove(tmp.c_str());
    throw RenderError("WritePng " + path + ": cannot open " + tmp + ": " + reason);
  }
  const bool ok = EncodePng(file, image, encoding.level, encoding.filter);
  const bool closed = std::fclose(file) == 0;
  if (!ok || !closed) {
    std::remove(tmp.c_str());
    throw RenderError("WritePng " + path + ": writing " + tmp + " failed (disk full?)");
  }
  // mkstemp makes the file 0600; a picture is for everyone to read
  const mode_t mask = umask(0);
  umask(mask);
  chmod(tmp.c_str(), 0666 & ~mask);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(tmp.c_str());
    throw RenderError("WritePng " + path + ": cannot rename " + tmp + " into place: " + reason);
  }
}

Image ReadPng(const std::string& path) {
  // stb reads many formats: insist on PNG's signature so a JPEG is not taken for one
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      throw RenderError("ReadPng " + path + ": cannot open it: " + std::strerror(errno));
    }
    unsigned char sig[8] = {};
    in.read(reinterpret_cast<char*>(sig), sizeof(sig));
    const unsigned char png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (in.gcount() != 8 || std::memcmp(sig, png, 8) != 0) {
      throw RenderError("ReadPng " + path + ": not a PNG file (no PNG signature)");
    }
  }
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (data == nullptr) {
    throw RenderError("ReadPng " + path + ": " + stbi_failure_reason());
  }
  Image image;
  image.width = w;
  image.height = h;
  image.rgba.assign(data, data + 4 * static_cast<size_t>(w) * h);
  stbi_image_free(data);
  return image;
}

// -- EGL

struct EglContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

std::unique_ptr<EglContext> EglContext::Create() {
  std::unique_ptr<EglContext> out(new EglContext());
  out->impl_ = std::make_unique<Impl>();
  Impl& e = *out->impl_;

  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (client == nullptr || std::strstr(client, "EGL_MESA_platform_surfaceless") == nullptr) {
    throw RenderError(
        "EGL: no surfaceless platform (EGL_MESA_platform_surfaceless is missing; install "
        "libegl1-mesa and libgl1-mesa-dri)");
  }
  e.display = eglGetPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA,
                                    reinterpret_cast<void*>(EGL_DEFAULT_DISPLAY), nullptr);
  if (e.display == EGL_NO_DISPLAY) {
    EglFail("no surfaceless display", "install libegl1-mesa and libgl1-mesa-dri");
  }
  EGLint major = 0, minor = 0;
  if (eglInitialize(e.display, &major, &minor) != EGL_TRUE) {
    e.display = EGL_NO_DISPLAY;
    EglFail("eglInitialize on the surfaceless display failed",
            "is Mesa's driver there (libgl1-mesa-dri)? LIBGL_DEBUG=verbose EGL_LOG_LEVEL=debug "
            "says more");
  }
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
    EglFail("no desktop OpenGL API in EGL", "install libgl1-mesa-dri (and libegl1-mesa)");
  }
  // a config able to render desktop GL; with none (or no configs at all on this platform),
  // EGL_KHR_no_config_context lets the context go without one
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE,
                                   EGL_OPENGL_BIT,
                                   EGL_RED_SIZE,
                                   8,
                                   EGL_GREEN_SIZE,
                                   8,
                                   EGL_BLUE_SIZE,
                                   8,
                                   EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(e.display, config_attribs, &config, 1, &count) != EGL_TRUE || count < 1) {
    const char* ext = eglQueryString(e.display, EGL_EXTENSIONS);
    if (ext == nullptr || std::strstr(ext, "EGL_KHR_no_config_context") == nullptr) {
      EglFail("no config for desktop OpenGL", "install libgl1-mesa-dri");
    }
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION,
                                    3,
                                    EGL_CONTEXT_MINOR_VERSION,
                                    3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                    EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  e.context = eglCreateContext(e.display, config, EGL_NO_CONTEXT, context_attribs);
  if (e.context == EGL_NO_CONTEXT) {
    EglFail("no OpenGL 3.3 core context", "the driver needs GL 3.3 (Mesa's llvmpipe gives 4.5)");
  }
  out->MakeCurrent();
  return out;
}

EglContext::~EglContext() {
  if (impl_ == nullptr || impl_->display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
  // the display is left initialised: an EGL display is one per process and the next context
  // takes it up again, and Mesa, terminated, unloads its driver leaking allocations that
  // LeakSanitizer can then no longer attribute (every GL test failed under ASan for it)
}

void EglContext::MakeCurrent() {
  if (eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context) != EGL_TRUE) {
    EglFail("eglMakeCurrent with no surface failed",
            "the driver needs EGL_KHR_surfaceless_context (Mesa has it)");
  }
}

std::string EglContext::Describe() const {
  auto text = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s != nullptr ? s : "?");
  };
  return "OpenGL " + text(GL_VERSION) + ", " + text(GL_RENDERER);
}

// -- the offscreen framebuffer

OffscreenTarget::OffscreenTarget(int width, int height, int samples)
    : width_(width), height_(height), samples_(samples) {
  if (glGetString(GL_VERSION) == nullptr) {
    throw RenderError("OffscreenTarget: no current OpenGL context (create an EglContext first)");
  }
  GLint max_size = 0, max_samples = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (width <= 0 || height <= 0 || width > max_size || height > max_size) {
    throw RenderError("OffscreenTarget: " + std::to_string(width) + " x " + std::to_string(height) +
                      " pixels is not a size this driver can draw (1 to " +
                      std::to_string(max_size) + " on a side)");
  }
  samples_ = std::clamp(samples, 0, static_cast<int>(max_samples));

  glGenFramebuffers(1, &msaa_fbo_);
  glGenRenderbuffers(1, &msaa_colour_);
  glGenRenderbuffers(1, &msaa_depth_);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_colour_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_RGBA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, msaa_depth_);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples_, GL_DEPTH24_STENCIL8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msaa_colour_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER,
                            msaa_depth_);
  const GLenum msaa_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);

  // the resolve target: one sample a pixel, what Read() reads
  glGenFramebuffers(1, &fbo_);
  glGenRenderbuffers(1, &colour_);
  glBindRenderbuffer(GL_RENDERBUFFER, colour_);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  glBindRenderbuffer(GL_RENDERBUFFER, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  const std::string errors = internal::TakeGlErrors();
  if (msaa_status != GL_FRAMEBUFFER_COMPLETE || status != GL_FRAMEBUFFER_COMPLETE ||
      !errors.empty()) {
    char text[96];
    std::snprintf(text, sizeof(text), "status 0x%04x / 0x%04x", msaa_status, status);
    const GLuint fbos[] = {msaa_fbo_, fbo_};
    const GLuint rbos[] = {msaa_colour_, msaa_depth_, colour_};
    glDeleteFramebuffers(2, fbos);
    glDeleteRenderbuffers(3, rbos);
    throw RenderError("OffscreenTarget: the " + std::to_string(width) + " x " +
                      std::to_string(height) + " x" + std::to_string(samples_) +
                      " framebuffer is incomplete (" + text + (errors.empty() ? "" : ", ") +
                      errors + "); try fewer samples or a smaller size");
  }
}

OffscreenTarget::~OffscreenTarget() {
  const GLuint fbos[] = {msaa_fbo_, fbo_};
  const GLuint rbos[] = {msaa_colour_, msaa_depth_, colour_};
  glDeleteFramebuffers(2, fbos);
  glDeleteRenderbuffers(3, rbos);
  msaa_fbo_ = fbo_ = msaa_colour_ = msaa_depth_ = colour_ = 0;
}

void OffscreenTarget::Bind() {
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  glViewport(0, 0, width_, height_);
}

Image OffscreenTarget::Read() {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msaa_fbo_);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
  glBlitFramebuffer(0, 0, width_, height_, 0, 0, width_, height_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_);
  Image image;
  image.width = width_;
  image.height = height_;
  image.rgba.resize(4 * static_cast<size_t>(width_) * height_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  // GL's rows run bottom up; Image's top down
  const size_t row = 4 * static_cast<size_t>(width_);
  std::vector<uint8_t> tmp(row);
  for (int y = 0; y < height_ / 2; ++y) {
    uint8_t* a = image.rgba.data() + row * y;
    uint8_t* b = image.rgba.data() + row * (height_ - 1 - y);
    std::memcpy(tmp.data(), a, row);
    std::memcpy(a, b, row);
    std::memcpy(b, tmp.data(), row);
  }
  // back to drawing where Bind() left it
  glBindFramebuffer(GL_FRAMEBUFFER, msaa_fbo_);
  const std::string errors = internal::TakeGlErrors();
  if (!errors.empty()) throw RenderError("OffscreenTarget::Read: " + errors);
  return image;
}

}  // namespace sticky::render
