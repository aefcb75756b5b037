#include "render/core/surface_mesh.h"

#include <algorithm>
#include <cstdint>

namespace subdiv::render {
namespace {

// Edges bucketed by one of their vertices with a counting sort: `other[offset[v] .. offset[v+1])`
// are the far ends of the edges filed under v. Linear in the edges, where a sort of 64-bit keys
// (or a hash set) was most of a level-7 render's set-up (docs/BENCHMARKS.md).
struct VertexBuckets {
  std::vector<std::uint32_t> offset, other;
  // each(emit) calls emit(key_vertex, other_vertex) for every edge, twice: a count, then a fill.
  template <class Each>
  VertexBuckets(size_t n_vertices, Each each) : offset(n_vertices + 1, 0) {
    each([&](std::uint32_t v, std::uint32_t) { ++offset[v + 1]; });
    for (size_t v = 0; v < n_vertices; ++v) offset[v + 1] += offset[v];
    other.resize(offset[n_vertices]);
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    each([&](std::uint32_t v, std::uint32_t w) { other[fill[v]++] = w; });
  }
  const std::uint32_t* begin(std::uint32_t v) const { return other.data() + offset[v]; }
  const std::uint32_t* end(std::uint32_t v) const { return other.data() + offset[v + 1]; }
};

}  // namespace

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
  // Every face edge filed under its smaller vertex; the distinct far ends of each bucket are the
  // segments (a shared edge appears once, whichever way its faces run).
  const VertexBuckets by_min(polys.points.size(), [&](auto emit) {
    for (size_t f = 0; f < polys.n_faces(); ++f) {
      if (hole[f]) continue;
      const int* v = &polys.face_vertices[polys.face_offsets[f]];
      const int n = polys.face_size(f);
      for (int i = 0; i < n; ++i) {
        const std::uint32_t a = std::uint32_t(v[i]), b = std::uint32_t(v[(i + 1) % n]);
        emit(std::min(a, b), std::max(a, b));
      }
    }
  });
  ls.segments.reserve(polys.face_vertices.size());
  std::vector<std::uint32_t> ends;
  for (std::uint32_t a = 0; a + 1 < by_min.offset.size(); ++a) {
    ends.assign(by_min.begin(a), by_min.end(a));
    std::sort(ends.begin(), ends.end());
    for (size_t i = 0; i < ends.size(); ++i)
      if (i == 0 || ends[i] != ends[i - 1]) ls.segments.push_back(a), ls.segments.push_back(ends[i]);
  }
  return ls;
}

std::vector<double> vertex_areas(const SurfaceMesh& m) {
  std::vector<double> a(m.positions.size(), 0.0);
  for (size_t t = 0; t < m.n_triangles(); ++t) {
    const std::uint32_t* v = &m.triangles[3 * t];
    if (v[0] >= a.size() || v[1] >= a.size() || v[2] >= a.size()) continue;
    const glm::dvec3 p0(m.positions[v[0]]), p1(m.positions[v[1]]), p2(m.positions[v[2]]);
    const double third = glm::length(glm::cross(p1 - p0, p2 - p0)) / 6.0;
    for (int k = 0; k < 3; ++k) a[v[k]] += third;
  }
  return a;
}

std::vector<double> vertex_areas(const Polygons& p) {
  std::vector<double> a(p.points.size(), 0.0);
  const auto hole = hole_flags(p);
  for (size_t f = 0; f < p.n_faces(); ++f) {
    if (hole[f]) continue;
    const int* v = &p.face_vertices[p.face_offsets[f]];
    const int n = p.face_size(f);
    const Vec3 twice_area = newell_vector(
        n, [&](int i) -> const auto& { return p.points[size_t(v[i])]; });
    const double share = 0.5 * twice_area.norm() / n;
    for (int i = 0; i < n; ++i) a[size_t(v[i])] += share;
  }
  return a;
}

int closed_orientation(const SurfaceMesh& m) {
  size_t n = m.n_triangles();
  if (n == 0) return 0;
  // Directed edges (a, b) filed under a: each must occur once, and so must its reverse.
  for (std::uint32_t i : m.triangles)
    if (i >= m.positions.size()) return 0;
  const VertexBuckets out(m.positions.size(), [&](auto emit) {
    for (size_t t = 0; t < n; ++t) {
      const std::uint32_t* v = &m.triangles[3 * t];
      for (int k = 0; k < 3; ++k) emit(v[k], v[(k + 1) % 3]);
    }
  });
  for (std::uint32_t a = 0; a + 1 < out.offset.size(); ++a) {
    for (const std::uint32_t* b = out.begin(a); b != out.end(a); ++b) {
      if (std::count(out.begin(a), out.end(a), *b) != 1) return 0;            // (a, b) twice
      if (std::find(out.begin(*b), out.end(*b), a) == out.end(*b)) return 0;  // no (b, a)
    }
  }
  double volume = 0.0;
  for (size_t t = 0; t < n; ++t) {
    const std::uint32_t* v = &m.triangles[3 * t];
    glm::dvec3 a(m.positions[v[0]]), b(m.positions[v[1]]), c(m.positions[v[2]]);
    volume += glm::dot(a, glm::cross(b, c));
  }
  return volume > 0.0 ? 1 : volume < 0.0 ? -1 : 0;
}

}  // namespace subdiv::render
