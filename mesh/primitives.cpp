#include "mesh/primitives.h"

#include <array>
#include <map>

namespace subdiv {

Mesh make_quad_sphere(int k) {
  Mesh m;
  std::map<std::array<int, 3>, PolyMesh::VertexHandle> verts;
  auto vid = [&](int x, int y, int z) {
    auto it = verts.find({x, y, z});
    if (it != verts.end()) return it->second;
    Vec3 p(2.0 * x / k - 1, 2.0 * y / k - 1, 2.0 * z / k - 1);
    return verts[{x, y, z}] = m.poly.add_vertex(p.normalized());
  };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j) {
          auto P = [&](int a, int b) {
            int c[3];
            c[axis] = side ? k : 0;
            c[(axis + 1) % 3] = a;
            c[(axis + 2) % 3] = b;
            return vid(c[0], c[1], c[2]);
          };
          // Braced lists run P left to right, so vertices are numbered in the order they
          // first appear here, whatever order a compiler gives function arguments.
          using Quad = std::array<PolyMesh::VertexHandle, 4>;
          const Quad q = side ? Quad{P(i, j), P(i + 1, j), P(i + 1, j + 1), P(i, j + 1)}
                              : Quad{P(i, j), P(i, j + 1), P(i + 1, j + 1), P(i + 1, j)};
          m.poly.add_face(q.data(), q.size());
        }
  m.sync_tags();
  return m;
}

}  // namespace subdiv
