#pragma once
// A linked GLSL program (OpenGL 3.3 core). Functions come from libepoxy.

#include <epoxy/gl.h>

#include <string>

#include "model/error.hpp"

namespace sm::app {

class GlProgram {
 public:
  GlProgram() = default;
  GlProgram(const GlProgram&) = delete;
  GlProgram& operator=(const GlProgram&) = delete;
  ~GlProgram();

  // Compiles and links; the error carries the driver's log.
  Status build(const char* vertex_source, const char* fragment_source);
  void use() const { glUseProgram(id_); }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

}  // namespace sm::app
