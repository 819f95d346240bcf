// A linked GLSL program built from the files of shaders/, which are embedded in the executable at build
// time (tools/embed_shaders.cmake), so it finds them wherever it is run from.
#pragma once

#include <string>
#include <vector>

#include "render/gl.hpp"

namespace tubeswarm {

struct EmbeddedShader {
  const char* name;    // file name in shaders/, e.g. "disc.frag"
  const char* source;  // its text
};

const std::vector<EmbeddedShader>& embedded_shaders();

// The source of shaders/<name>; throws std::runtime_error if no such file was embedded.
const char* shader_source(const std::string& name);

class ShaderProgram {
 public:
  ShaderProgram() = default;
  // Compiles shaders/<vertex> and shaders/<fragment> and links them; throws with the compiler's log.
  ShaderProgram(const std::string& vertex, const std::string& fragment);
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& other) noexcept : id_(other.id_) { other.id_ = 0; }
  ShaderProgram& operator=(ShaderProgram&& other) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  void use() const { glUseProgram(id_); }
  // Setters of uniforms of the program in use; a name the linker dropped is ignored.
  void set(const char* name, int value) const;
  void set(const char* name, float value) const;
  void set(const char* name, float x, float y, float z, float w) const;
  void set_mat3(const char* name, const float* column_major) const;

 private:
  GLint location(const char* name) const { return glGetUniformLocation(id_, name); }
  GLuint id_ = 0;
};

}  // namespace tubeswarm
