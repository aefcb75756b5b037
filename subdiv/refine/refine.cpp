#include "subdiv/refine/refine.h"

#include "subdiv/refine/limit_mask.h"

#include <tbb/parallel_invoke.h>

#include <algorithm>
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
  // Saturating (kSizeCap): from about level 30 the counts would overflow 64 bits.
  for (int k = 0; k < levels && c.face_vertices < kSizeCap; ++k) {
    LevelCounts n;
    n.vertices = sat_add(sat_add(c.vertices, c.edges), c.faces);
    n.edges = sat_add(sat_mul(2, c.edges), c.face_vertices);
    n.faces = c.face_vertices;
    n.face_vertices = sat_mul(4, c.face_vertices);
    c = n;
  }
  return c;
}

namespace {

// Bytes of one level with `c` elements in our CSR form plus its points.
std::int64_t level_bytes(const LevelCounts& c, bool sharp, bool holes) {
  const std::int64_t vec3 = sizeof(Vec3), crease = sizeof(RefineScratch::VertexCrease);
  std::int64_t b = sat_mul(c.face_vertices, 2 * 4);   // face_verts, face_edges
  b = sat_add(b, sat_mul(c.edges, 2 * 4 + 1));        // edge_verts, edge_n_faces
  b = sat_add(b, sat_mul(c.vertices, 2 * 4 + vec3));  // vertex_n_edges, vertex_n_faces, points
  if (sharp) b = sat_add(b, sat_add(sat_mul(c.edges, 4), sat_mul(c.vertices, 4 + crease)));
  if (holes) b = sat_add(b, c.faces);
  return b;
}

}  // namespace

std::int64_t refine_bytes_estimate(const Level& base, int levels) {
  const bool sharp = base.has_sharpness(), holes = !base.face_hole.empty();
  const LevelCounts last = level_counts(base, levels);
  const LevelCounts prev = level_counts(base, levels > 0 ? levels - 1 : 0);
  std::int64_t b = sat_add(level_bytes(last, sharp, holes), levels > 0 ? level_bytes(prev, sharp, holes) : 0);
  // Output Polygons (points, face offsets and vertices) and the limit pass's sums.
  b = sat_add(b, sat_add(sat_mul(last.vertices, 24 + 3 * 24 + 8), sat_mul(sat_add(last.faces, last.face_vertices), 4)));
  return b;
}

void check_refine_memory(const Level& base, int levels) {
  check_refine_memory(base, levels, memory_budget(), memory_budget_source());
}

void check_refine_memory(const Level& base, int levels, std::int64_t avail) {
  check_refine_memory(base, levels, avail, "MemAvailable");
}

void check_refine_memory(const Level& base, int levels, std::int64_t avail, const std::string& source) {
  const LevelCounts c = level_counts(base, levels);
  if (c.vertices > INT_MAX || c.face_vertices > INT_MAX || 2 * c.edges > INT_MAX) {
    throw std::runtime_error("refine: level " + std::to_string(levels) + " would have " +
                             (c.faces >= kSizeCap ? std::string("more than 2^60") : std::to_string(c.faces)) +
                             " faces (" + about_bytes(refine_bytes_estimate(base, levels)) +
                             "), more than 32-bit indices address");
  }
  const std::int64_t need = refine_bytes_estimate(base, levels);
  if (avail >= 0 && need > avail) {
    throw std::runtime_error("refine: level " + std::to_string(levels) + " (" + std::to_string(c.faces) +
                             " faces) needs " + about_bytes(need) + " but only " + format_bytes(avail) +
                             " is available (" + source + ")");
  }
}

// two_tasks computes each level's connectivity and points as two concurrent tasks (TBB), which
// is all the parallelism two cores (the development machine's) can use; on those shared cores it
// helps only where the levels are large (docs/BENCHMARKS.md, column "ours, 2 tasks").
void UniformRefiner::refine(const Level& base, const std::vector<Vec3>& points, const SchemeOptions& options,
                            int levels, bool two_tasks, ProgressCounter* progress) {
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
    if (progress) progress->add(size_t(child.n_faces()));
  }
}

void UniformRefiner::refine(const Level& base, const std::vector<Vec3>& points, const SchemeOptions& options,
                            int levels, RefineData& data, ProgressCounter* progress) {
  last_ = &base;
  last_points_ = &points;
  std::vector<FVarLevel>& next = fvar_next_;  // kept between calls: warm buffers
  next.resize(data.channels.size());
  std::vector<double> next_vertex;
  for (int k = 0; k < levels; ++k) {
    Level& child = levels_[k & 1];
    std::vector<Vec3>& q = points_[k & 1];
    const Level& parent = *last_;
    refine_topology(parent, options, child, scratch_);
    q.resize(child.n_vertices);
    refine_points(parent, options, last_points_->data(), child, q.data(), scratch_);
    for (size_t c = 0; c < data.channels.size(); ++c) {
      refine_fvar(parent, data.channels[c], options, child, next[c], fvar_scratch_);
      std::swap(next[c], data.channels[c]);
    }
    for (auto& b : data.vertex) {
      next_vertex.resize(size_t(child.n_vertices) * b.dim);
      refine_vertex_data(parent, options, b.values.data(), b.dim, b.smooth, child, next_vertex.data(), scratch_);
      std::swap(next_vertex, b.values);
    }
    last_ = &child;
    last_points_ = &q;
    if (progress) progress->add(size_t(child.n_faces()));
  }
}

RefineData refine_data(const Mesh& mesh, const Level& base, const DataOptions& opts) {
  RefineData d;
  const FVarInterpolation mode = opts.fvar_interpolation ? *opts.fvar_interpolation : mesh.fvar_interpolation;
  for (const auto& c : mesh.data.fvar)
    d.channels.push_back(fvar_base_level(base, mesh.boundary, mode, c.corners, c.values, c.dim));
  for (const auto& name : opts.varying)
    if (!mesh.data.attribute(name))
      throw std::runtime_error("refine: --varying names '" + name + "', which is not a vertex attribute of the mesh");
  // Two blocks: the smooth attributes together and the varying ones together.
  const auto& attrs = mesh.data.vertex_attributes;
  const size_t nv = mesh.n_vertices();
  for (int smooth = 1; smooth >= 0; --smooth) {
    std::vector<const VertexAttribute*> in;
    for (const auto& a : attrs) {
      const bool is_varying = std::find(opts.varying.begin(), opts.varying.end(), a.name) != opts.varying.end();
      if (is_varying != bool(smooth)) in.push_back(&a);
    }
    if (in.empty()) continue;
    RefineData::Block b;
    b.smooth = smooth;
    b.dim = static_cast<int>(in.size());
    for (const auto* a : in) b.names.push_back(a->name);
    b.values.resize(nv * in.size());
    for (size_t v = 0; v < nv; ++v)
      for (size_t i = 0; i < in.size(); ++i) b.values[v * in.size() + i] = in[i]->values[v];
    d.vertex.push_back(std::move(b));
  }
  return d;
}

void attach_refined_data(const Level& L, const RefineData& d, const Mesh& mesh, Polygons& out) {
  for (size_t c = 0; c < d.channels.size(); ++c) {
    const FVarLevel& F = d.channels[c];
    FaceVarying ch;
    ch.name = mesh.data.fvar[c].name;
    ch.dim = F.dim;
    ch.single_precision = mesh.data.fvar[c].single_precision;
    ch.values.assign(F.values.begin(), F.values.end());
    ch.corners.reserve(out.face_vertices.size());
    for (int f = 0; f < L.n_faces(); ++f) {
      if (L.is_hole(f)) continue;
      for (int k = L.face_begin(f), e = k + L.face_size(f); k < e; ++k) ch.corners.push_back(F.corner_value(L, k));
    }
    out.data.fvar.push_back(std::move(ch));
  }
  for (const auto& a : mesh.data.vertex_attributes) {
    VertexAttribute r{a.name, {}, a.type};
    for (const auto& blk : d.vertex)
      for (size_t i = 0; i < blk.names.size(); ++i)
        if (blk.names[i] == a.name) {
          r.values.resize(size_t(L.n_vertices));
          for (int v = 0; v < L.n_vertices; ++v) r.values[v] = blk.values[size_t(v) * blk.dim + i];
        }
    out.data.vertex_attributes.push_back(std::move(r));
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

std::int64_t refine_data_bytes_estimate(const Level& base, int levels, const MeshData& data) {
  const LevelCounts last = level_counts(base, levels), prev = level_counts(base, levels > 0 ? levels - 1 : 0);
  std::int64_t b = 0;
  for (const auto& c : data.fvar) {
    // Two levels of a channel (values ~ vertices, sibling bytes per corner, offsets, tags) and
    // the output's values and corner indices.
    for (const LevelCounts* L : {&last, &prev}) {
      const std::int64_t nvals = sat_add(L->vertices, L->vertices / 4);  // seams add some
      b = sat_add(b, sat_add(sat_mul(nvals, 8 * c.dim + 1 + 4 + 8), sat_add(L->face_vertices, L->edges)));
    }
    b = sat_add(b, sat_add(sat_mul(last.vertices, 8 * c.dim), sat_mul(last.face_vertices, 4)));
  }
  if (!data.vertex_attributes.empty())
    b = sat_add(b, sat_mul(sat_add(last.vertices, prev.vertices), 8 * std::int64_t(data.vertex_attributes.size()) * 2));
  return b;
}

Polygons refine_uniform(const Mesh& mesh, int levels, const RefineOptions& opts, const DataOptions& dopts) {
  if (levels < 0) throw std::runtime_error("refine: the level must be >= 0");
  SchemeOptions options;
  const Level base = level_from_mesh(mesh, &options);
  check_refine_memory(base, levels);
  if (!mesh.data.empty()) {  // the texture coordinates and attributes too
    const std::int64_t need = sat_add(refine_bytes_estimate(base, levels), refine_data_bytes_estimate(base, levels, mesh.data));
    const std::int64_t avail = memory_budget();
    if (avail >= 0 && need > avail)
      throw std::runtime_error("refine: level " + std::to_string(levels) + " with its texture coordinates and vertex "
                               "attributes needs " + about_bytes(need) + " but only " + format_bytes(avail) +
                               " is available (" + memory_budget_source() + ")");
  }
  const std::vector<Vec3> points = mesh_points(mesh);
  size_t total = 0;  // faces over the levels (the last one dominates: 3/4 of the work)
  for (int k = 1; k <= levels; ++k) total += size_t(level_counts(base, k).faces);
  ProgressCounter progress(opts.progress, total);
  UniformRefiner refiner;
  RefineData data = refine_data(mesh, base, dopts);
  if (data.empty())
    refiner.refine(base, points, options, levels, false, &progress);
  else
    refiner.refine(base, points, options, levels, data, &progress);
  progress.finish();
  Polygons out;
  if (!opts.limit) {
    out = level_polygons(refiner.level(), refiner.points(), mesh);
  } else {
    std::vector<Vec3> limit;
    limit_positions(refiner.level(), options, refiner.points(), limit);
    out = level_polygons(refiner.level(), limit, mesh);
  }
  attach_refined_data(refiner.level(), data, mesh, out);
  out.fvar_interpolation = dopts.fvar_interpolation ? *dopts.fvar_interpolation : mesh.fvar_interpolation;
  out.fvar_interpolation_given = mesh.fvar_interpolation_given || dopts.fvar_interpolation.has_value();
  return out;
}

}  // namespace subdiv
