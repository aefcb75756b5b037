#include "subdiv/refine/topology.h"

#include <algorithm>
#include <stdexcept>

namespace subdiv {

void Level::build_edges() {
  const int nf = n_faces();
  face_edges.assign(face_verts.size(), -1);
  edge_verts.clear();
  edge_verts.reserve(face_verts.size());
  std::vector<int> edge_faces_count;
  edge_faces_count.reserve(face_verts.size() / 2 + 1);
  // Edges incident to each vertex, searched from the first vertex as Far does.
  std::vector<std::vector<int>> vertex_edges(n_vertices);
  for (int f = 0; f < nf; ++f) {
    const int b = face_begin(f), n = face_size(f);
    for (int i = 0; i < n; ++i) {
      const int v0 = face_verts[b + i], v1 = face_verts[b + (i + 1) % n];
      int e = -1;
      for (int cand : vertex_edges[v0]) {
        const int a = edge_verts[2 * cand], c = edge_verts[2 * cand + 1];
        if ((a == v0 && c == v1) || (a == v1 && c == v0)) {
          e = cand;
          break;
        }
      }
      if (e < 0) {
        e = static_cast<int>(edge_verts.size() / 2);
        edge_verts.push_back(v0);
        edge_verts.push_back(v1);
        edge_faces_count.push_back(0);
        vertex_edges[v0].push_back(e);
        vertex_edges[v1].push_back(e);
      }
      ++edge_faces_count[e];
      face_edges[b + i] = e;
    }
  }
  edge_n_faces.resize(edge_faces_count.size());
  for (size_t e = 0; e < edge_faces_count.size(); ++e)
    edge_n_faces[e] = static_cast<std::uint8_t>(std::min(edge_faces_count[e], 255));
  vertex_n_edges.assign(n_vertices, 0);
  vertex_n_faces.assign(n_vertices, 0);
  for (int v = 0; v < n_vertices; ++v) vertex_n_edges[v] = static_cast<int>(vertex_edges[v].size());
  for (int v : face_verts) ++vertex_n_faces[v];
}

size_t Level::bytes() const {
  return face_offsets.capacity() * sizeof(int) + face_verts.capacity() * sizeof(int) +
         face_edges.capacity() * sizeof(int) + edge_verts.capacity() * sizeof(int) + edge_n_faces.capacity() +
         vertex_n_edges.capacity() * sizeof(int) + vertex_n_faces.capacity() * sizeof(int) +
         edge_sharpness.capacity() * sizeof(Sharpness) + vertex_sharpness.capacity() * sizeof(Sharpness) +
         face_hole.capacity();
}

SchemeOptions scheme_options(const Mesh& mesh) {
  SchemeOptions o;
  o.crease_method = mesh.crease_method;
  o.triangle_subdivision = mesh.triangle_subdivision;
  return o;
}

std::vector<Vec3> mesh_points(const Mesh& mesh) {
  std::vector<Vec3> p;
  p.reserve(mesh.n_vertices());
  for (auto v : mesh.poly.vertices()) p.push_back(mesh.poly.point(v));
  return p;
}

Level level_from_mesh(const Mesh& mesh, SchemeOptions* options) {
  if (options) *options = scheme_options(mesh);
  const PolyMesh& m = mesh.poly;
  Level L;
  L.n_vertices = static_cast<int>(m.n_vertices());
  L.face_offsets.reserve(m.n_faces() + 1);
  L.face_offsets.push_back(0);
  bool all_quads = true;
  for (auto f : m.faces()) {
    int n = 0;
    for (auto v : m.fv_ccw_range(f)) {
      L.face_verts.push_back(v.idx());
      ++n;
    }
    all_quads = all_quads && n == 4;
    L.face_offsets.push_back(static_cast<int>(L.face_verts.size()));
  }
  L.build_edges();
  if (all_quads) L.face_offsets.clear();

  const int ne = L.n_edges(), nv = L.n_vertices, nf = L.n_faces();
  // Explicit tags, by our edge index (OpenMesh numbers edges its own way).
  std::vector<Sharpness> es(ne, 0.0f), vs(nv, 0.0f);
  bool any = false;
  for (int e = 0; e < ne; ++e) {
    auto h =
        m.find_halfedge(PolyMesh::VertexHandle(L.edge_verts[2 * e]), PolyMesh::VertexHandle(L.edge_verts[2 * e + 1]));
    if (!h.is_valid()) throw std::runtime_error("level_from_mesh: edge missing from the half-edge mesh");
    const int oe = m.edge_handle(h).idx();
    if (oe < static_cast<int>(mesh.edge_sharpness.size()) && mesh.edge_sharpness[oe] > 0) {
      es[e] = static_cast<Sharpness>(mesh.edge_sharpness[oe]);
      any = true;
    }
  }
  for (int v = 0; v < nv && v < static_cast<int>(mesh.vertex_sharpness.size()); ++v)
    if (mesh.vertex_sharpness[v] > 0) {
      vs[v] = static_cast<Sharpness>(mesh.vertex_sharpness[v]);
      any = true;
    }
  std::vector<char> holes(nf, 0);
  bool any_hole = false;
  for (int f = 0; f < nf && f < static_cast<int>(mesh.face_hole.size()); ++f)
    if (mesh.face_hole[f]) {
      holes[f] = 1;
      any_hole = true;
    }

  // BOUNDARY_NONE: faces at a boundary vertex with a not infinitely sharp boundary edge
  // become holes (decided before boundary edges are sharpened, as Far does).
  if (mesh.boundary == BoundaryInterpolation::None) {
    std::vector<char> exclude(nv, 0);
    for (int e = 0; e < ne; ++e)
      if (L.edge_n_faces[e] == 1 && !is_infinite(es[e]))
        exclude[L.edge_verts[2 * e]] = exclude[L.edge_verts[2 * e + 1]] = 1;
    for (int f = 0; f < nf; ++f)
      for (int i = L.face_begin(f), end = i + L.face_size(f); i < end; ++i)
        if (exclude[L.face_verts[i]]) {
          holes[f] = 1;
          any_hole = true;
          break;
        }
  }
  for (int e = 0; e < ne; ++e)
    if (L.edge_n_faces[e] != 2) {
      es[e] = kSharpnessInfinite;
      any = true;
    }
  for (int v = 0; v < nv; ++v) {
    const bool topological_corner = L.vertex_n_faces[v] == 1 && L.vertex_n_edges[v] == 2;
    if (topological_corner && mesh.boundary == BoundaryInterpolation::EdgeAndCorner) {
      vs[v] = kSharpnessInfinite;
      any = true;
    }
    if (L.vertex_n_faces[v] == 0) {
      vs[v] = kSharpnessInfinite;
      any = true;
    }  // isolated: Far tags it non-manifold
  }
  for (auto& s : es) s = std::min(s, kSharpnessInfinite);
  for (auto& s : vs) s = std::min(s, kSharpnessInfinite);
  if (any) {
    L.edge_sharpness = std::move(es);
    L.vertex_sharpness = std::move(vs);
  }
  if (any_hole) L.face_hole = std::move(holes);
  return L;
}

void VertexFaces::build(const Level& level) {
  const int nv = level.n_vertices, nf = level.n_faces();
  offsets.assign(nv + 1, 0);
  for (int v : level.face_verts) ++offsets[v + 1];
  for (int v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  faces.resize(level.face_verts.size());
  std::vector<int> fill(offsets.begin(), offsets.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int i = level.face_begin(f), end = i + level.face_size(f); i < end; ++i)
      faces[fill[level.face_verts[i]]++] = f;
}

}  // namespace subdiv
