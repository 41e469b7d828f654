// Small GL helpers private to the renderer: compiling and linking programs, owning GL names.
#pragma once

#include <epoxy/gl.h>

#include <string>

namespace sticky::render::internal {

/// A linked program from GLSL sources (geometry optional). Throws RenderError with the
/// driver's log and which shader failed.
class Program {
 public:
  Program(const std::string& name, const char* vertex, const char* fragment,
          const char* geometry = nullptr);
  ~Program();
  Program(const Program&) = delete;
  Program& operator=(const Program&) = delete;

  void Use() const { glUseProgram(id_); }
  /// The uniform's location (-1, ignored by glUniform*, when the linker dropped it).
  GLint Uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

/// The first GL error since the last check as text ("" when none), and clears the queue.
std::string TakeGlErrors();

}  // namespace sticky::render::internal
