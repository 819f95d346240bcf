#include "render/shader_program.hpp"

#include <stdexcept>

namespace tubeswarm {

namespace {

GLuint compile(GLenum kind, const std::string& name) {
  const char* source = shader_source(name);
  const GLuint shader = glCreateShader(kind);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error("shaders/" + name + " does not compile: " + log);
  }
  return shader;
}

}  // namespace

const char* shader_source(const std::string& name) {
  for (const EmbeddedShader& s : embedded_shaders())
    if (name == s.name) return s.source;
  throw std::runtime_error("no shader shaders/" + name + " was embedded at build time");
}

ShaderProgram::ShaderProgram(const std::string& vertex, const std::string& fragment) {
  const GLuint vs = compile(GL_VERTEX_SHADER, vertex);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, fragment);
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(id_, sizeof log, nullptr, log);
    throw std::runtime_error("shaders/" + vertex + " + " + fragment + " do not link: " + log);
  }
}

ShaderProgram::~ShaderProgram() {
  if (id_ != 0) glDeleteProgram(id_);
}

ShaderProgram& ShaderProgram::operator=(ShaderProgram&& other) noexcept {
  if (this != &other) {
    if (id_ != 0) glDeleteProgram(id_);
    id_ = other.id_;
    other.id_ = 0;
  }
  return *this;
}

void ShaderProgram::set(const char* name, int value) const { glUniform1i(location(name), value); }
void ShaderProgram::set(const char* name, float value) const { glUniform1f(location(name), value); }
void ShaderProgram::set(const char* name, float x, float y, float z, float w) const {
  glUniform4f(location(name), x, y, z, w);
}
void ShaderProgram::set_mat3(const char* name, const float* column_major) const {
  glUniformMatrix3fv(location(name), 1, GL_FALSE, column_major);
}

}  // namespace tubeswarm
