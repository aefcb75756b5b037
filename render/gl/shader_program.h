// shader_program: a linked GLSL program built from source strings, with uniform setters.
// Compile and link errors throw std::runtime_error with the driver's log (first line kept
// on the message's first line, the rest after it).
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <unordered_map>

namespace subdiv::render {

class ShaderProgram {
 public:
  ShaderProgram() = default;
  // `name` appears in error messages. Sources exclude the #version line (4.50 core is added).
  ShaderProgram(const std::string& name, const std::string& vertex_src, const std::string& fragment_src);
  // With a geometry stage between them.
  ShaderProgram(const std::string& name, const std::string& vertex_src, const std::string& geometry_src,
                const std::string& fragment_src);
  ~ShaderProgram();
  ShaderProgram(ShaderProgram&& o) noexcept;
  ShaderProgram& operator=(ShaderProgram&& o) noexcept;
  ShaderProgram(const ShaderProgram&) = delete;
  ShaderProgram& operator=(const ShaderProgram&) = delete;

  unsigned id() const { return id_; }
  void use() const;
  // Setters are no-ops for uniforms the compiler removed.
  void set(const char* name, int v);
  void set(const char* name, float v);
  void set(const char* name, const glm::vec2& v);
  void set(const char* name, const glm::vec3& v);
  void set(const char* name, const glm::vec4& v);
  void set(const char* name, const glm::mat3& v);
  void set(const char* name, const glm::mat4& v);
  void set_array(const char* name, const glm::vec3* v, int count);
  void set_mat4_array(const char* name, const float* column_major, int count);

 private:
  int location(const char* name);
  void link(const std::string& vs, const std::string* gs, const std::string& fs);
  unsigned id_ = 0;
  std::string name_;
  std::unordered_map<std::string, int> locations_;
};

}  // namespace subdiv::render
