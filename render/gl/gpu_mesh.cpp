#include "render/gl/gpu_mesh.h"

#include <epoxy/gl.h>

#include <algorithm>

namespace subdiv::render {

GpuMesh::~GpuMesh() { release(); }

void GpuMesh::release() {
  if (vao_) glDeleteVertexArrays(1, &vao_);
  if (vbo_) glDeleteBuffers(1, &vbo_);
  if (ibo_) glDeleteBuffers(1, &ibo_);
  if (rgb_vbo_) glDeleteBuffers(1, &rgb_vbo_);
  vao_ = vbo_ = ibo_ = rgb_vbo_ = 0;
  count_ = vertices_ = 0;
}

void GpuMesh::upload(const SurfaceMesh& m) {
  release();
  // Interleaved: position (3), normal (3), field (1).
  std::vector<float> data(m.positions.size() * 7);
  for (size_t i = 0; i < m.positions.size(); ++i) {
    float* d = &data[i * 7];
    d[0] = m.positions[i].x, d[1] = m.positions[i].y, d[2] = m.positions[i].z;
    glm::vec3 n = i < m.normals.size() ? m.normals[i] : glm::vec3(0, 1, 0);
    d[3] = n.x, d[4] = n.y, d[5] = n.z;
    d[6] = i < m.field.size() ? m.field[i] : 0.0f;
  }
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &vbo_);
  glCreateBuffers(1, &ibo_);
  glNamedBufferStorage(vbo_, GLsizeiptr(data.size() * sizeof(float)), data.data(), 0);
  glNamedBufferStorage(ibo_, GLsizeiptr(m.triangles.size() * 4), m.triangles.data(), 0);
  glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, 7 * sizeof(float));
  glVertexArrayElementBuffer(vao_, ibo_);
  const int sizes[3] = {3, 3, 1}, offsets[3] = {0, 3, 6};
  for (int a = 0; a < 3; ++a) {
    glEnableVertexArrayAttrib(vao_, a);
    glVertexArrayAttribFormat(vao_, a, sizes[a], GL_FLOAT, GL_FALSE, offsets[a] * sizeof(float));
    glVertexArrayAttribBinding(vao_, a, 0);
  }
  // Per-vertex RGB: its own buffer, rewritten by update_rgb().
  vertices_ = m.positions.size();
  glCreateBuffers(1, &rgb_vbo_);
  glNamedBufferStorage(rgb_vbo_, GLsizeiptr(std::max<size_t>(1, vertices_) * sizeof(glm::vec3)), nullptr,
                       GL_DYNAMIC_STORAGE_BIT);
  glVertexArrayVertexBuffer(vao_, 1, rgb_vbo_, 0, sizeof(glm::vec3));
  glEnableVertexArrayAttrib(vao_, 3);
  glVertexArrayAttribFormat(vao_, 3, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao_, 3, 1);
  update_rgb(m.vertex_rgb);
  count_ = m.triangles.size();
  mode_ = GL_TRIANGLES;
}

void GpuMesh::update_rgb(const std::vector<glm::vec3>& rgb) {
  if (!rgb_vbo_ || vertices_ == 0) return;
  if (rgb.size() >= vertices_) {
    glNamedBufferSubData(rgb_vbo_, 0, GLsizeiptr(vertices_ * sizeof(glm::vec3)), rgb.data());
    return;
  }
  std::vector<glm::vec3> padded(vertices_, glm::vec3(0.0f));
  std::copy(rgb.begin(), rgb.end(), padded.begin());
  glNamedBufferSubData(rgb_vbo_, 0, GLsizeiptr(vertices_ * sizeof(glm::vec3)), padded.data());
}

void GpuMesh::upload(const LineSet& l) {
  release();
  if (l.segments.empty()) return;
  glCreateVertexArrays(1, &vao_);
  glCreateBuffers(1, &vbo_);
  glCreateBuffers(1, &ibo_);
  glNamedBufferStorage(vbo_, GLsizeiptr(l.positions.size() * sizeof(glm::vec3)), l.positions.data(), 0);
  glNamedBufferStorage(ibo_, GLsizeiptr(l.segments.size() * 4), l.segments.data(), 0);
  glVertexArrayVertexBuffer(vao_, 0, vbo_, 0, sizeof(glm::vec3));
  glVertexArrayElementBuffer(vao_, ibo_);
  glEnableVertexArrayAttrib(vao_, 0);
  glVertexArrayAttribFormat(vao_, 0, 3, GL_FLOAT, GL_FALSE, 0);
  glVertexArrayAttribBinding(vao_, 0, 0);
  count_ = l.segments.size();
  mode_ = GL_LINES;
}

void GpuMesh::draw() const { draw_range(0, count_); }

void GpuMesh::draw_range(size_t first, size_t count) const {
  if (!count_ || first >= count_) return;
  count = std::min(count, count_ - first);
  glBindVertexArray(vao_);
  glDrawElements(mode_, GLsizei(count), GL_UNSIGNED_INT, reinterpret_cast<const void*>(first * 4));
  glBindVertexArray(0);
}

}  // namespace subdiv::render
