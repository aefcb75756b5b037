// gpu_mesh: vertex arrays and buffers for a SurfaceMesh (triangles: position, normal,
// field at attribute locations 0, 1, 2, and per-vertex RGB at 3 from a buffer of its own that
// update_rgb() rewrites each frame, for PRT) or a LineSet (position at location 0).
#pragma once

#include "render/core/surface_mesh.h"

namespace subdiv::render {

class GpuMesh {
 public:
  GpuMesh() = default;
  ~GpuMesh();
  GpuMesh(const GpuMesh&) = delete;
  GpuMesh& operator=(const GpuMesh&) = delete;

  void upload(const SurfaceMesh& m);
  void upload(const LineSet& l);
  // New per-vertex RGB (size = the uploaded vertex count; shorter: the rest are zero).
  void update_rgb(const std::vector<glm::vec3>& rgb);
  void draw() const;  // triangles or lines, whichever was uploaded; nothing when empty
  void draw_range(size_t first_index, size_t count) const;  // part of the index buffer
  bool empty() const { return count_ == 0; }
  size_t index_count() const { return count_; }

 private:
  void release();
  unsigned vao_ = 0, vbo_ = 0, ibo_ = 0, rgb_vbo_ = 0;
  size_t count_ = 0, vertices_ = 0;
  unsigned mode_ = 0;
};

}  // namespace subdiv::render
