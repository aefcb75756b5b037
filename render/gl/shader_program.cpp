#include "render/gl/shader_program.h"

#include <epoxy/gl.h>
#include <glm/gtc/type_ptr.hpp>

#include <stdexcept>
#include <utility>

namespace subdiv::render {

static unsigned compile(GLenum type, const std::string& src, const std::string& name) {
  GLuint s = glCreateShader(type);
  std::string full = "#version 450 core\n" + src;
  const char* p = full.c_str();
  glShaderSource(s, 1, &p, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    glDeleteShader(s);
    const char* stage = type == GL_VERTEX_SHADER ? " (vertex)" : type == GL_GEOMETRY_SHADER ? " (geometry)" : " (fragment)";
    throw std::runtime_error("shader " + name + stage +
                             " does not compile: " + log);
  }
  return s;
}

ShaderProgram::ShaderProgram(const std::string& name, const std::string& vs, const std::string& fs) : name_(name) {
  link(vs, nullptr, fs);
}

ShaderProgram::ShaderProgram(const std::string& name, const std::string& vs, const std::string& gs,
                             const std::string& fs)
    : name_(name) {
  link(vs, &gs, fs);
}

void ShaderProgram::link(const std::string& vs, const std::string* gs, const std::string& fs) {
  const std::string& name = name_;
  GLuint v = compile(GL_VERTEX_SHADER, vs, name), g = 0, f = 0;
  try {
    if (gs) g = compile(GL_GEOMETRY_SHADER, *gs, name);
    f = compile(GL_FRAGMENT_SHADER, fs, name);
  } catch (...) {
    glDeleteShader(v);
    if (g) glDeleteShader(g);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, v);
  if (g) glAttachShader(id_, g);
  glAttachShader(id_, f);
  glLinkProgram(id_);
  glDeleteShader(v);
  if (g) glDeleteShader(g);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(id_, sizeof log, nullptr, log);
    glDeleteProgram(id_);
    id_ = 0;
    throw std::runtime_error("shader " + name + " does not link: " + log);
  }
}

ShaderProgram::~ShaderProgram() {
  if (id_) glDeleteProgram(id_);
}
ShaderProgram::ShaderProgram(ShaderProgram&& o) noexcept
    : id_(std::exchange(o.id_, 0)), name_(std::move(o.name_)), locations_(std::move(o.locations_)) {}
ShaderProgram& ShaderProgram::operator=(ShaderProgram&& o) noexcept {
  if (this != &o) {
    if (id_) glDeleteProgram(id_);
    id_ = std::exchange(o.id_, 0);
    name_ = std::move(o.name_);
    locations_ = std::move(o.locations_);
  }
  return *this;
}

void ShaderProgram::use() const { glUseProgram(id_); }

int ShaderProgram::location(const char* name) {
  auto it = locations_.find(name);
  if (it != locations_.end()) return it->second;
  int loc = glGetUniformLocation(id_, name);
  locations_.emplace(name, loc);
  return loc;
}

void ShaderProgram::set(const char* n, int v) { glProgramUniform1i(id_, location(n), v); }
void ShaderProgram::set(const char* n, float v) { glProgramUniform1f(id_, location(n), v); }
void ShaderProgram::set(const char* n, const glm::vec2& v) {
  glProgramUniform2fv(id_, location(n), 1, glm::value_ptr(v));
}
void ShaderProgram::set(const char* n, const glm::vec3& v) {
  glProgramUniform3fv(id_, location(n), 1, glm::value_ptr(v));
}
void ShaderProgram::set(const char* n, const glm::vec4& v) {
  glProgramUniform4fv(id_, location(n), 1, glm::value_ptr(v));
}
void ShaderProgram::set(const char* n, const glm::mat3& v) {
  glProgramUniformMatrix3fv(id_, location(n), 1, GL_FALSE, glm::value_ptr(v));
}
void ShaderProgram::set(const char* n, const glm::mat4& v) {
  glProgramUniformMatrix4fv(id_, location(n), 1, GL_FALSE, glm::value_ptr(v));
}
void ShaderProgram::set_array(const char* n, const glm::vec3* v, int count) {
  glProgramUniform3fv(id_, location(n), count, glm::value_ptr(v[0]));
}

void ShaderProgram::set_mat4_array(const char* n, const float* m, int count) {
  glProgramUniformMatrix4fv(id_, location(n), count, GL_FALSE, m);
}

}  // namespace subdiv::render
