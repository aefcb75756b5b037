#include "subdiv/refine.h"

#include "subdiv/limit_mask.h"

#include <tbb/parallel_invoke.h>

#include <climits>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace subdiv {

LevelCounts level_counts(const Level& base, int levels) {
  LevelCounts c;
  c.vertices = base.n_vertices;
  c.edges = base.n_edges();
  c.faces = base.n_faces();
  c.face_vertices = static_cast<std::int64_t>(base.face_verts.size());
  for (int k = 0; k < levels; ++k) {
    LevelCounts n;
    n.vertices = c.vertices + c.edges + c.faces;
    n.edges = 2 * c.edges + c.face_vertices;
    n.faces = c.face_vertices;
    n.face_vertices = 4 * c.face_vertices;
    c = n;
  }
  return c;
}

namespace {

// Bytes of one level with `c` elements in our CSR form plus its points.
std::int64_t level_bytes(const LevelCounts& c, bool sharp, bool holes) {
  std::int64_t b = 0;
  b += c.face_vertices * 2 * 4;                  // face_verts, face_edges
  b += c.edges * (2 * 4 + 1);                    // edge_verts, edge_n_faces
  b += c.vertices * (2 * 4);                     // vertex_n_edges, vertex_n_faces
  b += c.vertices * static_cast<std::int64_t>(sizeof(Vec3));  // points
  if (sharp) b += c.edges * 4 + c.vertices * (4 + static_cast<std::int64_t>(sizeof(RefineScratch::VertexCrease)));
  if (holes) b += c.faces;
  return b;
}

}  // namespace

std::int64_t refine_bytes_estimate(const Level& base, int levels) {
  const bool sharp = base.has_sharpness(), holes = !base.face_hole.empty();
  const LevelCounts last = level_counts(base, levels);
  const LevelCounts prev = level_counts(base, levels > 0 ? levels - 1 : 0);
  std::int64_t b = level_bytes(last, sharp, holes) + (levels > 0 ? level_bytes(prev, sharp, holes) : 0);
  // Output Polygons (points, face offsets and vertices) and the limit pass's sums.
  b += last.vertices * 24 + last.faces * 4 + last.face_vertices * 4;
  b += last.vertices * (3 * 24 + 8);
  return b;
}

std::int64_t available_memory_bytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  std::int64_t value = 0;
  std::string unit;
  while (in >> key >> value) {
    std::getline(in, unit);
    if (key == "MemAvailable:") return value * 1024;
  }
  return -1;
}

void check_refine_memory(const Level& base, int levels) {
  check_refine_memory(base, levels, available_memory_bytes());
}

void check_refine_memory(const Level& base, int levels, std::int64_t avail) {
  const LevelCounts c = level_counts(base, levels);
  auto gib = [](std::int64_t b) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2f GiB", static_cast<double>(b) / (1024.0 * 1024.0 * 1024.0));
    return std::string(buf);
  };
  if (c.vertices > INT_MAX || c.face_vertices > INT_MAX || 2 * c.edges > INT_MAX) {
    throw std::runtime_error("refine: level " + std::to_string(levels) + " would have " +
                             std::to_string(c.faces) + " faces, more than 32-bit indices address");
  }
  const std::int64_t need = refine_bytes_estimate(base, levels);
  if (avail >= 0 && need > avail) {
    throw std::runtime_error("refine: level " + std::to_string(levels) + " (" + std::to_string(c.faces) +
                             " faces) needs about " + gib(need) + " but only " + gib(avail) +
                             " is available (MemAvailable)");
  }
}

void UniformRefiner::refine(const Level& base, const std::vector<Vec3>& points, const SchemeOptions& options,
                            int levels, bool two_tasks) {
  last_ = &base;
  last_points_ = &points;
  for (int k = 0; k < levels; ++k) {
    Level& child = levels_[k & 1];
    std::vector<Vec3>& q = points_[k & 1];
    const Level& parent = *last_;
    const Vec3* P = last_points_->data();
    if (two_tasks) {
      refine_tags(parent, options, child, scratch_);  // points need the child sharpness
      q.resize(child.n_vertices);
      tbb::parallel_invoke([&] { refine_connectivity(parent, child); },
                           [&] { refine_points(parent, options, P, child, q.data(), scratch_); });
    } else {
      refine_topology(parent, options, child, scratch_);
      q.resize(child.n_vertices);
      refine_points(parent, options, P, child, q.data(), scratch_);
    }
    last_ = &child;
    last_points_ = &q;
  }
}

Polygons level_polygons(const Level& L, const std::vector<Vec3>& points, const Mesh& mesh) {
  Polygons out;
  out.points.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) out.points[i] = {points[i][0], points[i][1], points[i][2]};
  const int nf = L.n_faces();
  out.face_offsets.reserve(nf + 1);
  out.face_vertices.reserve(L.face_verts.size());
  for (int f = 0; f < nf; ++f) {
    if (L.is_hole(f)) continue;
    out.add_face(L.face_verts.data() + L.face_begin(f), L.face_size(f));
  }
  // Remaining explicit sharpness (boundary edges and auto-sharpened corners are implied
  // by the boundary mode and not repeated).
  for (int e = 0; e < L.n_edges(); ++e) {
    const Sharpness s = L.edge_sharp(e);
    if (s > 0.0f && L.edge_n_faces[e] == 2)
      out.creases.push_back({{L.edge_verts[2 * e], L.edge_verts[2 * e + 1]}, static_cast<double>(s)});
  }
  for (int v = 0; v < L.n_vertices; ++v) {
    const Sharpness s = L.vertex_sharp(v);
    const bool auto_corner = (L.vertex_n_faces[v] == 1 && L.vertex_n_edges[v] == 2 &&
                              mesh.boundary == BoundaryInterpolation::EdgeAndCorner) ||
                             L.vertex_n_faces[v] == 0;
    if (s > 0.0f && !auto_corner) out.corners.push_back({v, static_cast<double>(s)});
  }
  out.boundary = mesh.boundary;
  out.crease_method = mesh.crease_method;
  out.triangle_subdivision = mesh.triangle_subdivision;
  out.boundary_tag_given = mesh.boundary != BoundaryInterpolation::EdgeOnly;
  return out;
}

Polygons refine_uniform(const Mesh& mesh, int levels, const RefineOptions& opts) {
  if (levels < 0) throw std::runtime_error("refine: the level must be >= 0");
  SchemeOptions options;
  const Level base = level_from_mesh(mesh, &options);
  check_refine_memory(base, levels);
  const std::vector<Vec3> points = mesh_points(mesh);
  UniformRefiner refiner;
  refiner.refine(base, points, options, levels);
  if (!opts.limit) return level_polygons(refiner.level(), refiner.points(), mesh);
  std::vector<Vec3> limit;
  limit_positions(refiner.level(), options, refiner.points(), limit);
  return level_polygons(refiner.level(), limit, mesh);
}

}  // namespace subdiv
