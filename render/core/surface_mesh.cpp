#include "render/core/surface_mesh.h"

#include <algorithm>
#include <unordered_set>

namespace subdiv::render {

Bounds SurfaceMesh::bounds() const {
  Bounds b;
  if (positions.empty()) return b;
  b.min = b.max = positions[0];
  for (const auto& p : positions) {
    b.min = glm::min(b.min, p);
    b.max = glm::max(b.max, p);
  }
  return b;
}

static std::vector<char> hole_flags(const Polygons& polys) {
  std::vector<char> hole(polys.n_faces(), 0);
  for (int f : polys.holes)
    if (f >= 0 && size_t(f) < hole.size()) hole[f] = 1;
  return hole;
}

SurfaceMesh triangulate(const Polygons& polys, QuadSplit quads) {
  SurfaceMesh m;
  m.positions.reserve(polys.points.size());
  for (const auto& p : polys.points) m.positions.emplace_back(float(p[0]), float(p[1]), float(p[2]));
  auto hole = hole_flags(polys);
  m.triangles.reserve(polys.face_vertices.size() * 3);
  for (size_t f = 0; f < polys.n_faces(); ++f) {
    if (hole[f]) continue;
    const int* v = &polys.face_vertices[polys.face_offsets[f]];
    const int n = polys.face_size(f);
    auto tri = [&](int a, int b, int c) {
      m.triangles.insert(m.triangles.end(), {std::uint32_t(v[a]), std::uint32_t(v[b]), std::uint32_t(v[c])});
    };
    if (n == 4 && quads == QuadSplit::ShorterDiagonal) {
      const glm::vec3 d02 = m.positions[v[2]] - m.positions[v[0]], d13 = m.positions[v[3]] - m.positions[v[1]];
      if (glm::dot(d02, d02) > glm::dot(d13, d13)) {
        tri(0, 1, 3), tri(1, 2, 3);
        continue;
      }
    }
    for (int i = 1; i + 1 < n; ++i) tri(0, i, i + 1);
  }
  compute_vertex_normals(m);
  return m;
}

void compute_vertex_normals(SurfaceMesh& m) {
  m.normals.assign(m.positions.size(), glm::vec3(0.0f));
  for (size_t t = 0; t + 2 < m.triangles.size(); t += 3) {
    std::uint32_t a = m.triangles[t], b = m.triangles[t + 1], c = m.triangles[t + 2];
    // Cross product length is twice the area: area weighting for free.
    glm::vec3 n = glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    m.normals[a] += n;
    m.normals[b] += n;
    m.normals[c] += n;
  }
  for (auto& n : m.normals) {
    float l = glm::length(n);
    n = l > 0.0f ? n / l : glm::vec3(0, 1, 0);
  }
}

LineSet polygon_edges(const Polygons& polys) {
  LineSet ls;
  ls.positions.reserve(polys.points.size());
  for (const auto& p : polys.points) ls.positions.emplace_back(float(p[0]), float(p[1]), float(p[2]));
  auto hole = hole_flags(polys);
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(polys.face_vertices.size());
  for (size_t f = 0; f < polys.n_faces(); ++f) {
    if (hole[f]) continue;
    const int* v = &polys.face_vertices[polys.face_offsets[f]];
    int n = polys.face_size(f);
    for (int i = 0; i < n; ++i) {
      std::uint32_t a = std::uint32_t(v[i]), b = std::uint32_t(v[(i + 1) % n]);
      std::uint64_t key = (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
      if (!seen.insert(key).second) continue;
      ls.segments.push_back(a);
      ls.segments.push_back(b);
    }
  }
  return ls;
}

int closed_orientation(const SurfaceMesh& m) {
  size_t n = m.n_triangles();
  if (n == 0) return 0;
  // Directed edges (a, b) as a << 32 | b: each must occur once, and so must its reverse.
  std::vector<std::uint64_t> edges(3 * n);
  double volume = 0.0;
  for (size_t t = 0; t < n; ++t) {
    const std::uint32_t* v = &m.triangles[3 * t];
    for (int k = 0; k < 3; ++k) edges[3 * t + k] = std::uint64_t(v[k]) << 32 | v[(k + 1) % 3];
    glm::dvec3 a(m.positions[v[0]]), b(m.positions[v[1]]), c(m.positions[v[2]]);
    volume += glm::dot(a, glm::cross(b, c));
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size(); ++i) {
    if (i + 1 < edges.size() && edges[i + 1] == edges[i]) return 0;
    std::uint64_t rev = (edges[i] << 32) | (edges[i] >> 32);
    if (!std::binary_search(edges.begin(), edges.end(), rev)) return 0;
  }
  return volume > 0.0 ? 1 : volume < 0.0 ? -1 : 0;
}

}  // namespace subdiv::render
