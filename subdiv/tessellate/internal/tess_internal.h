// Internals of tessellate (subdiv/tessellate/tessellate.h) shared by the uniform builder
// (tess_uniform.cpp), the adaptive quadtree builder (tess_adaptive.cpp) and the public entry
// points (tessellate.cpp): flattened base-mesh topology, the per-face output of a builder and
// the common finish (evaluate every vertex once, concatenate, split quads).
#pragma once

#include "subdiv/tessellate/tessellate.h"

#include <array>
#include <cmath>
#include <vector>

namespace subdiv::tess {

using UV = std::array<double, 2>;

// Bfr's quad sub-face layout of an n-gon: sub-face k at (k % udim, k / udim), size 0.5.
inline int subface_udim(int n) { return n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1))); }

// Face (u, v) of local (s, t) in patch k of an n-gon (quads: one patch, (u, v) = (s, t)).
inline UV face_uv(int n, int k, double s, double t) {
  if (n == 4) return {s, t};
  const int udim = subface_udim(n);
  return {k % udim + 0.5 * s, k / udim + 0.5 * t};
}

// Base-mesh connectivity, flattened: per face its corners and, per corner k, the edge from
// corner k to k+1 and whether the face runs along the edge's canonical direction (halfedge 0).
struct BaseTopology {
  std::vector<int> offset;  // per face, into verts/edges/fwd (size n_faces + 1)
  std::vector<int> verts, edges;
  std::vector<char> fwd;
  std::vector<int> edge_from, edge_to;  // canonical end vertices
  std::vector<char> hole;               // per face
  // Smallest non-hole incident face (-1 if none): the face a shared vertex is evaluated from,
  // and the owner's local corner (vertex) / local edge index (edge).
  std::vector<int> vertex_owner, vertex_owner_corner;
  std::vector<int> edge_owner, edge_owner_local;
  // Per edge its (up to) two non-hole faces and their local edge indices (-1: none).
  std::vector<std::array<int, 2>> edge_face, edge_face_local;

  int size(int f) const { return offset[f + 1] - offset[f]; }
  int n_faces() const { return static_cast<int>(hole.size()); }
};

BaseTopology base_topology(const Mesh& mesh, const LimitEvaluator& eval);

// Sample p (0..S) of local edge k of face f, counted from corner k, on a base edge with
// S = samples[edge] segments: its global index (the base vertex at either end, else
// edge_offset[edge] + j - 1 with j counted along the edge's canonical direction) and whether
// f evaluates it (the vertex's or the edge's owner). Uniform and strip builders name their
// edge vertices so.
struct EdgeSampleRef {
  int index = -1;
  bool owned = false;
};
inline EdgeSampleRef edge_sample(const BaseTopology& T, const std::vector<int>& vertex,
                                 const std::vector<int>& edge_offset, const std::vector<int>& samples, int f, int k,
                                 int p) {
  const int n = T.size(f), at = T.offset[f] + (k + n) % n;
  const int e = T.edges[at], S = samples[e];
  const int j = T.fwd[at] ? p : S - p;
  if (j == 0) return {vertex[T.edge_from[e]], T.vertex_owner[T.edge_from[e]] == f};
  if (j == S) return {vertex[T.edge_to[e]], T.vertex_owner[T.edge_to[e]] == f};
  return {edge_offset[e] + j - 1, T.edge_owner[e] == f};
}

// One builder's output for one base face: polygons (3 or 4 corners) as global vertex indices
// with each corner's (u, v) in this face.
struct FaceOut {
  std::vector<int> fv;
  std::vector<char> size;
  std::vector<UV> uv;
};

// Per global vertex: the face and (u, v) it is evaluated at.
struct Records {
  std::vector<int> face;
  std::vector<double> u, v;
  void resize(size_t n);  // parallel first touch
  void set(int i, int f, const UV& uv) {
    face[i] = f;
    u[i] = uv[0];
    v[i] = uv[1];
  }
};

// Evaluates every vertex once (parallel; with the differential fields if opts.fields), then
// concatenates the faces' polygons in face order; in Triangles mode a quad is split along its
// shorter diagonal (the (0, 2) diagonal on a tie), as split_02() below decides.
void finish(const Mesh& mesh, const LimitEvaluator& eval, Records&& rec, const std::vector<FaceOut>& faces,
            const TessellateOptions& opts, Tessellation& t);

// The diagonal choice of finish(): true for the (0, 2) diagonal.
inline bool split_02(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
  return (p2 - p0).sqrnorm() <= (p3 - p1).sqrnorm();
}

// Order-`order` barycentric lattice (corners excluded) of the triangle (a, b, c) whose corners
// lie at (u, v) ua, ub, uc of face f: the limit surface there against the flat triangle.
// Returns the largest distance; raises best (with where) when exceeded. measure_deviation()
// and the adaptive builder both use it, so their numbers agree bit for bit.
double triangle_deviation(const LimitEvaluator& eval, int f, const Vec3& a, const Vec3& b, const Vec3& c, const UV& ua,
                          const UV& ub, const UV& uc, int order, DeviationSample& best);

// Uniform: every patch an N x N grid (tess_uniform.cpp).
void build_uniform(const Mesh& mesh, const LimitEvaluator& eval, const BaseTopology& T, const TessellateOptions& opts,
                   Tessellation& t, ProgressStage* progress = nullptr);

// Adaptive: per-patch restricted quadtrees refined by measured deviation (tess_adaptive.cpp).
// `progress` (total 1000): the probes to 300, the refinement to 850, the output to 1000.
void build_adaptive(const Mesh& mesh, const LimitEvaluator& eval, const BaseTopology& T, const TessellateOptions& opts,
                    Tessellation& t, ProgressCounter* progress = nullptr);

// Strips (tess_strips.cpp): for all-quad meshes, per-chord segment counts with grid or
// staggered-row faces, chosen by measurement. Replaces t (the adaptive mode's output) and
// returns true only if it meets t.tolerance with fewer than `beat` triangles.
bool build_strips(const Mesh& mesh, const LimitEvaluator& eval, const BaseTopology& T, const TessellateOptions& opts,
                  size_t beat, Tessellation& t);

}  // namespace subdiv::tess
