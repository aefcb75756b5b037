#include "subdiv/refine/internal/local_level.h"

#include <unordered_map>

namespace subdiv {

void crop_level(const Level& L, const VertexFaces& vf, const std::vector<Vec3>& P, int g, int rings, Level& out,
                std::vector<Vec3>& Q) {
  std::vector<int> faces{g};
  std::unordered_map<int, char> in_set{{g, 1}};
  size_t begin = 0;
  for (int r = 0; r < rings; ++r) {
    const size_t end = faces.size();
    for (size_t i = begin; i < end; ++i) {
      const int f = faces[i];
      for (int k = L.face_begin(f), e = k + L.face_size(f); k < e; ++k) {
        const int v = L.face_verts[k];
        for (int j = vf.begin(v); j < vf.end(v); ++j)
          if (in_set.emplace(vf.faces[j], 1).second) faces.push_back(vf.faces[j]);
      }
    }
    begin = end;
  }
  out = Level{};
  std::unordered_map<int, int> vmap;
  Q.clear();
  out.face_offsets.assign(1, 0);
  std::vector<int> old_corner;  // corner index in L of each new corner
  for (int f : faces) {
    for (int k = L.face_begin(f), e = k + L.face_size(f); k < e; ++k) {
      // Numbered by first use (vmap's size: Q stays empty when P is, for topology alone).
      auto [it, fresh] = vmap.emplace(L.face_verts[k], static_cast<int>(vmap.size()));
      if (fresh && !P.empty()) Q.push_back(P[L.face_verts[k]]);
      out.face_verts.push_back(it->second);
      old_corner.push_back(k);
    }
    out.face_offsets.push_back(static_cast<int>(out.face_verts.size()));
  }
  out.n_vertices = static_cast<int>(vmap.size());
  out.build_edges();
  if (!L.edge_sharpness.empty()) {
    out.edge_sharpness.assign(out.n_edges(), 0.0f);
    for (size_t c = 0; c < old_corner.size(); ++c)
      out.edge_sharpness[out.face_edges[c]] = L.edge_sharp(L.face_edges[old_corner[c]]);
  }
  if (!L.vertex_sharpness.empty()) {
    out.vertex_sharpness.assign(out.n_vertices, 0.0f);
    for (auto [old_v, new_v] : vmap) out.vertex_sharpness[new_v] = L.vertex_sharp(old_v);
  }
  if (!L.face_hole.empty()) {
    out.face_hole.assign(faces.size(), 0);
    for (size_t i = 0; i < faces.size(); ++i) out.face_hole[i] = L.is_hole(faces[i]);
  }
}

}  // namespace subdiv
