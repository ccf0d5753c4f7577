#include "app/gl_program.hpp"

#include <vector>

namespace sm::app {

namespace {
Result<GLuint> compile(GLenum kind, const char* source) {
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok) return shader;
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(length) + 1, '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  glDeleteShader(shader);
  return Error(ErrorCode::unsupported, std::string("shader does not compile: ") + log.data(),
               kind == GL_VERTEX_SHADER ? "vertex shader" : "fragment shader");
}
}  // namespace

GlProgram::~GlProgram() {
  if (id_) glDeleteProgram(id_);
}

Status GlProgram::build(const char* vertex_source, const char* fragment_source) {
  auto vs = compile(GL_VERTEX_SHADER, vertex_source);
  if (!vs) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, fragment_source);
  if (!fs) {
    glDeleteShader(*vs);
    return fs.error();
  }
  id_ = glCreateProgram();
  glAttachShader(id_, *vs);
  glAttachShader(id_, *fs);
  glLinkProgram(id_);
  glDeleteShader(*vs);
  glDeleteShader(*fs);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (ok) return {};
  GLint length = 0;
  glGetProgramiv(id_, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<std::size_t>(length) + 1, '\0');
  glGetProgramInfoLog(id_, length, nullptr, log.data());
  return Error(ErrorCode::unsupported, std::string("shader program does not link: ") + log.data());
}

}  // namespace sm::app
