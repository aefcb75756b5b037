//! \file
//! tessellate: a triangle (or quad) mesh of the Catmull-Clark limit surface, every vertex
//! evaluated exactly on it (LimitEvaluator, limit_eval.h) with its normal, curvatures and
//! principal directions (differential.h) and the (face, u, v) it came from. What `subdiv
//! tessellate`, `subdiv curvature`, the renderer's display meshes and the curvature fields
//! (curvature_field.h) are built from: either a fixed N x N grid per patch, or an adaptive
//! tessellation whose flat triangles stay within a tolerance of the limit surface, measured,
//! not estimated. Method, results and limits: docs/TESSELLATION.md.
//!
//! Domain: each base quad is one patch in its (u, v); an n-gon is n patches, Bfr's quad
//! sub-faces (sub-face k has corner k at local (0,0), the midpoint of edge k at (1,0), the
//! face centre at (1,1), the midpoint of edge k-1 at (0,1)). Reported (u, v) are always in the
//! base face's Bfr parameterization (limit_eval.h), as LimitEvaluator::evaluate takes them.
//!
//! Modes:
//!   Uniform   every patch an N x N grid. A base edge is sampled once at the finer of its two
//!             faces' rates; a cell next to a finer side is a fan around its centre.
//!   Adaptive  every patch a quadtree, restricted so that leaves sharing a side (also across
//!             n-gon spokes and base edges) differ by at most one level; a leaf is split while
//!             its measured deviation (its own output triangles against the limit surface at a
//!             barycentric lattice) exceeds the tolerance, and after a split only new leaves and
//!             leaves whose transition sides changed are measured again. A leaf next to finer
//!             ones is a fan around its centre through the finer sides' midpoints (transition
//!             cell), any other leaf a quad. Levels are edge levels: 2^L segments per base edge
//!             (quad cells at depth L, n-gon sub-face cells at depth L - 1) on a root grid
//!             of R x R cells per patch (R 2^L segments; odd R in 1..15 tried, fewest kept).
//!             On all-quad meshes (Triangles, R not fixed) chord strips are tried too and
//!             kept when they need fewer triangles (tess_strips.cpp; where each wins:
//!             docs/TESSELLATION.md, step 6).
//! Crack-free joins: every vertex has one name (base vertex, base edge + position, or face
//! interior) and is evaluated once, from one owning face (the smaller index), so both sides of
//! a shared edge hold bitwise-equal positions; there are no T-junctions. Hole faces are omitted.
//! Units: distances and tolerances in the mesh's length units unless said to be relative to the
//! control bounding-box diagonal (TessellateOptions::tolerance).
//! Implementation: tessellate.cpp (entry points, measure), tess_uniform.cpp, tess_adaptive.cpp,
//! tess_strips.cpp, tess_common.cpp (topology, evaluation, concatenation).
#pragma once

#include "mesh/mesh.h"
#include "mesh/progress.h"
#include "subdiv/eval/limit_eval.h"

#include <array>
#include <vector>

namespace subdiv {

//! Fixed grid or tolerance-driven refinement (see the file comment).
enum class TessMode { Uniform, Adaptive };
//! Output primitives: all triangles, or regular cells kept as quads (transition cells are fans).
enum class TessPrimitive { Triangles, Quads };
//! What the tessellation built: Uniform grids; in Adaptive mode per-patch quadtrees, or
//! (all-quad meshes in Triangles mode, when it needs fewer triangles) chord strips: every chord
//! of the base mesh (quad strip) one uniform segment count, each face a grid or staggered rows
//! of near-isosceles triangles.
enum class TessLayout { Grid, Quadtree, Strips };

//! Options of tessellate(); the defaults are the CLI's.
struct TessellateOptions {
  TessMode mode = TessMode::Adaptive;
  int grid = 8;             // Uniform: N x N per quad face (per n-gon sub-face)
  double tolerance = 1e-3;  // Adaptive: max deviation, relative to the control bbox diagonal
  int max_level = 14;       // Adaptive: finest edge level (R 2^max_level segments per base edge)
  int max_passes = 64;      // Adaptive: at most this many measure-and-split rounds (each splits
                            // the leaves above the tolerance once)
  int root_grid = 0;        // Adaptive: each patch starts as R x R root cells (R <= 64); 0: the
                            // odd R in 1..15 giving the fewest triangles (probed at 4x tolerance)
  int measure_samples = 4;  // dense check: barycentric lattice of this order per triangle, plus
                            // its centroid (Uniform: 0 skips the check; Adaptive: at least 2)
  TessPrimitive primitive = TessPrimitive::Triangles;
  bool fields = true;  // compute normals, curvatures and directions at the vertices
  // Reports per mille of the estimated work (total 1000): Uniform: the faces built, then the
  // polygons measured; Adaptive: the root-grid probes (30%), the refinement to the tolerance
  // (55%), the output (15%).
  ProgressFn progress{};
};

//! Where a deviation was measured: base face, its (u, v) and the distance there.
struct DeviationSample {
  double distance = 0;  //!< absolute, mesh units (0 when nothing was measured)
  int face = -1;        //!< base face (-1 when nothing was measured)
  double u = 0, v = 0;  //!< Bfr (u, v) in that face
};

//! \brief The result of tessellate(): the polygons, per-vertex evaluation data and fields,
//! per-polygon origin, and what the adaptive refinement did. Per-vertex arrays are parallel
//! to polygons.points; the field arrays (normal, dir1, dir2, K, H, k1, k2) are empty when
//! TessellateOptions::fields is false.
struct Tessellation {
  Polygons polygons;  // points on the limit surface; triangles (and quads in Quads mode)
  // Per vertex: where it was evaluated (base face, Bfr (u, v)) and what was found there.
  std::vector<int> face;
  std::vector<double> u, v;
  std::vector<Vec3> normal, dir1, dir2;  // unit; dir* NaN at an EV
  std::vector<double> K, H, k1, k2;      // NaN where undefined (at an EV)
  std::vector<char> at_ev, overflow;     // curvature undefined / saturated (clamped to +-inf)
  std::vector<char> approximate;         // evaluated approximately (LimitPoint::exact false)
  int approximate_vertices = 0;
  // Per output polygon: its base face and, per corner (parallel to face_vertices), the
  // corner's (u, v) in that face (a shared vertex may have been evaluated from another face).
  std::vector<int> polygon_face;
  std::vector<std::array<double, 2>> corner_uv;
  std::vector<int> face_level;           // per base face: Uniform: N; Adaptive quadtrees: finest edge level
                                         // L_f of its leaves (R 2^L_f segments per base edge); Strips: the
                                         // larger of its two chord counts; -1 for holes
  double diagonal = 0;                   // control bounding-box diagonal
  double tolerance = 0;                  // absolute tolerance asked (Adaptive), 0 for Uniform
  DeviationSample max_deviation;         // measured (absolute): Uniform by measure_deviation; Adaptive the
                                         // largest leaf measurement, equal to measure_deviation of the output
  TessLayout layout = TessLayout::Grid;  // Uniform: Grid; Adaptive: Quadtree or Strips
  int root_grid = 1;                     // Adaptive quadtrees: R of the root grid (R 2^L segments per base edge)
  int passes = 0;                        // Adaptive: measure-and-split rounds done
  bool tolerance_met = true;             // Adaptive: false when max_level stopped the refinement

  //! \brief Number of output vertices.
  size_t n_vertices() const { return polygons.points.size(); }
  //! \brief Number of output polygons (triangles and quads).
  size_t n_polygons() const { return polygons.n_faces(); }
  //! \brief Number of triangles, quads counted as two.
  size_t n_triangles() const;
};

//! \brief Tessellate the limit surface of `mesh`.
//! \param mesh  the control mesh.
//! \param eval  an evaluator built from `mesh` (LimitEvaluator(mesh, ...)); every vertex is
//!              evaluated with it. Tessellation is parallel (TBB), so `eval` is used from several
//!              threads at once (its evaluate is const).
//! \param opts  mode, resolution or tolerance, primitives and fields (TessellateOptions).
//! \pre `eval` was built from `mesh` (same topology and points).
//! \throw EvalError (one line) for bad options: grid < 1 (Uniform); tolerance not finite and
//!        > 0, max_passes < 1 or root_grid outside [0, 64] (Adaptive); max_level outside
//!        [1, 14] (either mode). Also EvalError when the output would exceed 2^31 vertices or
//!        face-vertices, and from `eval` (a face that needs local iteration while iteration is
//!        disabled).
Tessellation tessellate(const Mesh& mesh, const LimitEvaluator& eval, const TessellateOptions& opts = {});

//! \brief Dense check of a tessellation against the limit surface.
//!
//! Per output triangle (quads as two, fan from corner 0), the limit surface at the barycentric
//! lattice points of order `order` (excluding the corners) and the centroid against the flat
//! triangle. Parallel (TBB). Adaptive output reports exactly this value (max_deviation).
//! \param t            a tessellation made with `eval` (its polygon_face and corner_uv are used).
//! \param eval         the evaluator `t` was made with.
//! \param order        lattice order; values below 2 are raised to 2.
//! \param per_polygon  if not null, resized to t.n_polygons() and filled with each polygon's
//!                     largest distance.
//! \param progress     if not null, told of each polygon measured.
//! \return the largest point-to-triangle distance (absolute) and where it was found.
DeviationSample measure_deviation(const Tessellation& t, const LimitEvaluator& eval, int order,
                                  std::vector<double>* per_polygon = nullptr, ProgressStage* progress = nullptr);

//! \brief Euclidean distance from p to the closed triangle (a, b, c) (closest point, C. Ericson,
//! "Real-Time Collision Detection", 2005, 5.1.5). A degenerate triangle gives the distance to
//! the nearest of its corners.
double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

//! \brief Diagonal of the axis-aligned bounding box of the mesh's control points (0 for a mesh
//! without vertices); the unit of TessellateOptions::tolerance.
double control_bbox_diagonal(const Mesh& mesh);

}  // namespace subdiv
