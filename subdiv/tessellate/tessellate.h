// tessellate: a triangle (or quad) mesh of the Catmull-Clark limit surface, every vertex
// evaluated exactly on it (LimitEvaluator) with its normal, curvatures and principal
// directions (differential.h) and the (face, u, v) it came from.
//
// Domain: each base quad is one patch in its (u, v); an n-gon is n patches, Bfr's quad
// sub-faces (sub-face k has corner k at local (0,0), the midpoint of edge k at (1,0), the
// face centre at (1,1), the midpoint of edge k-1 at (0,1)).
//
// Modes:
//   Uniform   every patch an N x N grid. A base edge is sampled once at the finer of its two
//             faces' rates; a cell next to a finer side is a fan around its centre.
//   Adaptive  every patch a quadtree, restricted so that leaves sharing a side (also across
//             n-gon spokes and base edges) differ by at most one level; a leaf is split while
//             its measured deviation (its own output triangles against the limit surface at a
//             barycentric lattice) exceeds the tolerance, and after a split only new leaves and
//             leaves whose transition sides changed are measured again. A leaf next to finer
//             ones is a fan around its centre through the finer sides' midpoints (transition
//             cell), any other leaf a quad. Levels are edge levels: 2^L segments per base edge
//             (quad cells at depth L, n-gon sub-face cells at depth L - 1) on a root grid
//             of R x R cells per patch (R 2^L segments; odd R in 1..15 tried, fewest kept).
//             On all-quad meshes (Triangles, R not fixed) chord strips are tried too and
//             kept when they need fewer triangles (tess_strips.cpp): they win where the
//             deviation is spread evenly (the cube at 1e-2, 1e-3), quadtrees elsewhere.
// Crack-free joins: every vertex has one name (base vertex, base edge + position, or face
// interior) and is evaluated once, from one owning face (the smaller index), so both sides of
// a shared edge hold bitwise-equal positions; there are no T-junctions. Hole faces are omitted.
// Implementation: tessellate.cpp (entry points, measure), tess_uniform.cpp, tess_adaptive.cpp,
// tess_common.cpp (topology, evaluation, concatenation).
#pragma once

#include "mesh/mesh.h"
#include "subdiv/eval/limit_eval.h"

#include <array>
#include <vector>

namespace subdiv {

enum class TessMode { Uniform, Adaptive };
enum class TessPrimitive { Triangles, Quads };  // Quads: regular cells stay quads
// What the adaptive mode built: per-patch quadtrees, or (all-quad meshes in Triangles mode,
// when it needs fewer triangles) chord strips: every chord of the base mesh (quad strip)
// one uniform segment count, each face a grid or staggered rows of near-isosceles triangles.
enum class TessLayout { Grid, Quadtree, Strips };

struct TessellateOptions {
  TessMode mode = TessMode::Adaptive;
  int grid = 8;              // Uniform: N x N per quad face (per n-gon sub-face)
  double tolerance = 1e-3;   // Adaptive: max deviation, relative to the control bbox diagonal
  int max_level = 14;        // Adaptive: finest edge level (R 2^max_level segments per base edge)
  int max_passes = 64;       // Adaptive: at most this many measure-and-split rounds (each splits
                             // the leaves above the tolerance once)
  int root_grid = 0;         // Adaptive: each patch starts as R x R root cells (R <= 64); 0: the
                             // odd R in 1..15 giving the fewest triangles (probed at 4x tolerance)
  int measure_samples = 4;   // dense check: barycentric lattice of this order per triangle, plus
                             // its centroid (Uniform: 0 skips the check; Adaptive: at least 2)
  TessPrimitive primitive = TessPrimitive::Triangles;
  bool fields = true;        // compute normals, curvatures and directions at the vertices
};

// Where a deviation was measured: base face, its (u, v) and the distance there.
struct DeviationSample {
  double distance = 0;
  int face = -1;
  double u = 0, v = 0;
};

struct Tessellation {
  Polygons polygons;  // points on the limit surface; triangles (and quads in Quads mode)
  // Per vertex: where it was evaluated (base face, Bfr (u, v)) and what was found there.
  std::vector<int> face;
  std::vector<double> u, v;
  std::vector<Vec3> normal, dir1, dir2;     // unit; dir* NaN at an EV
  std::vector<double> K, H, k1, k2;         // NaN where undefined (at an EV)
  std::vector<char> at_ev, overflow;        // curvature undefined / saturated (clamped to +-inf)
  std::vector<char> approximate;            // evaluated approximately (LimitPoint::exact false)
  int approximate_vertices = 0;
  // Per output polygon: its base face and, per corner (parallel to face_vertices), the
  // corner's (u, v) in that face (a shared vertex may have been evaluated from another face).
  std::vector<int> polygon_face;
  std::vector<std::array<double, 2>> corner_uv;
  std::vector<int> face_level;  // per base face: Uniform: N; Adaptive quadtrees: finest edge level
                                // L_f of its leaves (R 2^L_f segments per base edge); Strips: the
                                // larger of its two chord counts; -1 for holes
  double diagonal = 0;          // control bounding-box diagonal
  double tolerance = 0;         // absolute tolerance asked (Adaptive), 0 for Uniform
  DeviationSample max_deviation;  // measured (absolute): Uniform by measure_deviation; Adaptive the
                                  // largest leaf measurement, equal to measure_deviation of the output
  TessLayout layout = TessLayout::Grid;  // Uniform: Grid; Adaptive: Quadtree or Strips
  int root_grid = 1;            // Adaptive quadtrees: R of the root grid (R 2^L segments per base edge)
  int passes = 0;               // Adaptive: measure-and-split rounds done
  bool tolerance_met = true;    // Adaptive: false when max_level stopped the refinement

  size_t n_vertices() const { return polygons.points.size(); }
  size_t n_polygons() const { return polygons.n_faces(); }
  size_t n_triangles() const;  // quads count as two
};

// Throws EvalError (one line) for bad options (grid < 1, tolerance <= 0 ...).
Tessellation tessellate(const Mesh& mesh, const LimitEvaluator& eval, const TessellateOptions& opts = {});

// Dense check: per output triangle (quads as two), the limit surface at the barycentric
// lattice points of order `order` (excluding the corners) and the centroid against the flat
// triangle; returns the largest point-to-triangle distance, and fills per_polygon (if given)
// with each polygon's largest. Parallel (TBB). Adaptive output reports exactly this value.
DeviationSample measure_deviation(const Tessellation& t, const LimitEvaluator& eval, int order,
                                  std::vector<double>* per_polygon = nullptr);

// Distance from p to the triangle (a, b, c) (closest point, Ericson 5.1.5).
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// Diagonal of the bounding box of the mesh's control points.
double control_bbox_diagonal(const Mesh& mesh);

}  // namespace subdiv
