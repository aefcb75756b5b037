// A Mesh straight from a point and polygon list, for meshes built in test code
// (no file, no validation: the tests build only manifold, oriented inputs).
#pragma once

#include "mesh/mesh.h"

#include <vector>

namespace subdiv::test {

inline Mesh make_mesh(const std::vector<Vec3>& pts, const std::vector<std::vector<int>>& faces) {
  Mesh m;
  std::vector<PolyMesh::VertexHandle> vh;
  for (const Vec3& p : pts) vh.push_back(m.poly.add_vertex(p));
  for (const auto& f : faces) {
    std::vector<PolyMesh::VertexHandle> fv;
    for (int i : f) fv.push_back(vh[i]);
    m.poly.add_face(fv);
  }
  m.sync_tags();
  return m;
}

}  // namespace subdiv::test
