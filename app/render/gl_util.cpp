#include "gl_util.h"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "sticky/render/renderer.h"

namespace sticky::render::internal {
namespace {

std::string ShaderLog(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<size_t>(std::max(length, 1)));
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return std::string(log.data());
}

GLuint Compile(const std::string& name, GLenum stage, const char* source) {
  GLuint shader = glCreateShader(stage);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = ShaderLog(shader);
    glDeleteShader(shader);
    const char* kind = stage == GL_VERTEX_SHADER     ? "vertex"
                       : stage == GL_FRAGMENT_SHADER ? "fragment"
                                                     : "geometry";
    throw RenderError("GL: the " + name + " " + kind + " shader does not compile: " + log);
  }
  return shader;
}

}  // namespace

Program::Program(const std::string& name, const char* vertex, const char* fragment,
                 const char* geometry) {
  std::vector<GLuint> shaders;
  try {
    shaders.push_back(Compile(name, GL_VERTEX_SHADER, vertex));
    shaders.push_back(Compile(name, GL_FRAGMENT_SHADER, fragment));
    if (geometry != nullptr) shaders.push_back(Compile(name, GL_GEOMETRY_SHADER, geometry));
  } catch (...) {
    for (GLuint s : shaders) glDeleteShader(s);
    throw;
  }
  id_ = glCreateProgram();
  for (GLuint s : shaders) glAttachShader(id_, s);
  glLinkProgram(id_);
  for (GLuint s : shaders) {
    glDetachShader(id_, s);
    glDeleteShader(s);
  }
  GLint ok = GL_FALSE;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<size_t>(std::max(length, 1)));
    glGetProgramInfoLog(id_, length, nullptr, log.data());
    glDeleteProgram(id_);
    throw RenderError("GL: the " + name + " program does not link: " + std::string(log.data()));
  }
}

Program::~Program() {
  glDeleteProgram(id_);
}

std::string TakeGlErrors() {
  std::string out;
  for (GLenum e = glGetError(); e != GL_NO_ERROR; e = glGetError()) {
    if (out.empty()) {
      char text[32];
      std::snprintf(text, sizeof(text), "GL error 0x%04x", static_cast<unsigned>(e));
      out = text;
    }
  }
  return out;
}

}  // namespace sticky::render::internal
