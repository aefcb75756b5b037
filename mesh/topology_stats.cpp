#include "mesh/topology_stats.h"

#include <algorithm>
#include <limits>

namespace subdiv {

TopologyStats topology_stats(const Mesh& mesh) {
  const PolyMesh& m = mesh.poly;
  TopologyStats s;
  s.vertices = static_cast<int>(m.n_vertices());
  s.edges = static_cast<int>(m.n_edges());
  s.faces = static_cast<int>(m.n_faces());
  for (auto f : m.faces()) ++s.face_degrees[static_cast<int>(m.valence(f))];
  for (auto v : m.vertices()) {
    if (m.is_isolated(v)) {
      ++s.isolated_vertices;
      continue;
    }
    int val = static_cast<int>(m.valence(v));
    ++s.vertex_valences[val];
    if (m.is_boundary(v))
      s.extraordinary_boundary += val != 3;
    else
      s.extraordinary_interior += val != 4;
  }
  for (auto e : m.edges()) s.boundary_edges += m.is_boundary(e);

  // Components by flood fill over faces; boundary loops by walking boundary half-edges.
  std::vector<int> face_comp(m.n_faces(), -1), vert_comp(m.n_vertices(), -1);
  std::vector<PolyMesh::FaceHandle> stack;
  for (auto f0 : m.faces()) {
    if (face_comp[f0.idx()] >= 0) continue;
    const int c = static_cast<int>(s.components.size());
    s.components.emplace_back();
    face_comp[f0.idx()] = c;
    stack.assign(1, f0);
    while (!stack.empty()) {
      auto f = stack.back();
      stack.pop_back();
      for (auto h : m.fh_range(f)) {
        vert_comp[m.to_vertex_handle(h).idx()] = c;
        auto g = m.opposite_face_handle(h);
        if (g.is_valid() && face_comp[g.idx()] < 0) face_comp[g.idx()] = c, stack.push_back(g);
      }
    }
  }
  for (auto v : m.vertices())
    if (vert_comp[v.idx()] >= 0) ++s.components[vert_comp[v.idx()]].vertices;
  for (auto f : m.faces()) ++s.components[face_comp[f.idx()]].faces;
  for (auto e : m.edges()) ++s.components[vert_comp[m.to_vertex_handle(m.halfedge_handle(e, 0)).idx()]].edges;
  std::vector<char> seen(m.n_halfedges(), 0);
  for (auto h0 : m.halfedges()) {
    if (!m.is_boundary(h0) || seen[h0.idx()]) continue;
    ++s.boundary_loops;
    ++s.components[vert_comp[m.to_vertex_handle(h0).idx()]].boundary_loops;
    for (auto h = h0; !seen[h.idx()]; h = m.next_halfedge_handle(h)) seen[h.idx()] = 1;
  }

  for (double x : mesh.edge_sharpness) s.crease_edges += x > 0, s.infinitely_sharp_edges += x >= kInfiniteSharpness;
  for (double x : mesh.vertex_sharpness) s.corners += x > 0;
  for (char h : mesh.face_hole) s.holes += h != 0;

  if (m.n_vertices() > 0) {
    const double inf = std::numeric_limits<double>::infinity();
    s.bbox_min = {inf, inf, inf};
    s.bbox_max = {-inf, -inf, -inf};
    for (auto v : m.vertices())
      for (int i = 0; i < 3; ++i) {
        s.bbox_min[i] = std::min(s.bbox_min[i], m.point(v)[i]);
        s.bbox_max[i] = std::max(s.bbox_max[i], m.point(v)[i]);
      }
  }
  return s;
}

}  // namespace subdiv
