// limit_eval: exact evaluation of the Catmull-Clark limit surface at arbitrary (u, v).
//
// Built once per mesh; then evaluate(face, u, v) returns the position and first and second
// partial derivatives (LimitPoint). The parameterization of a face is exactly OpenSubdiv
// Bfr's: quads have corners 0,1,2,3 at (0,0), (1,0), (1,1), (0,1); an n-gon (n != 4) is
// tiled by n quad sub-faces of size 0.5, sub-face k at (k % udim, k / udim) (Bfr's
// Parameterization::QUAD_SUBFACES, udim = 2 for n = 3, 3 for 5..9, 1 + isqrt(n - 1) above).
//
// Methods: regular quads are bicubic B-spline patches; quads with one interior
// extraordinary vertex (EV) use J. Stam, "Exact Evaluation of Catmull-Clark Subdivision
// Surfaces at Arbitrary Parameter Values", SIGGRAPH 1998 (eigenstructure in stam_eigen.h);
// n-gons and quads with several EVs are refined locally first (one or two steps) and
// their sub-quads evaluated as above. Quads at boundaries and infinitely sharp creases and
// corners whose corners are regular are B-splines with phantom points (sharp_patch.h).
// The rest (irregular boundary/crease/corner vertices, darts, semi-sharp tags, interior
// valence 2) are refined locally per point until the point lies in one of those patches
// (limit_iterate.h): exact too, in O(log(1/distance to the irregular vertex)) steps.
// Only points closer than 2^-max_iteration_depth to such a vertex are approximated, with
// LimitPoint::exact = false and an absolute position bound in error_bound.
#pragma once

#include "mesh/mesh.h"
#include "subdiv/eval/limit_point.h"

#include <memory>
#include <stdexcept>

namespace subdiv {

struct EvalOptions {
  // Local refinement depth limit of iterated faces (1100 reaches u, v = 1e-300).
  int max_iteration_depth = 1100;
  // Faces without a closed-form patch are evaluated by local iteration (else evaluating
  // them throws).
  bool allow_iteration = true;
};

// How a face is evaluated.
enum class FaceMethod {
  Hole,         // hole face: not part of the surface, cannot be evaluated
  Regular,      // one bicubic B-spline patch, phantom points at sharp edges (exact)
  Stam,         // one patch with an EV at a corner (exact)
  LocalRefined, // refined locally into B-spline / Stam tiles (exact)
  Iterated      // refined per point until it lies in a closed-form patch (exact)
};

class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class LimitEvaluator {
 public:
  explicit LimitEvaluator(const Mesh& mesh, const EvalOptions& opts = {});
  ~LimitEvaluator();
  LimitEvaluator(LimitEvaluator&&) noexcept;
  LimitEvaluator& operator=(LimitEvaluator&&) noexcept;

  int n_faces() const;
  int face_size(int face) const;           // number of vertices of the base face
  FaceMethod face_method(int face) const;
  bool face_is_exact(int face) const;      // not a hole (every method is exact)
  // (u, v) lies in the face's Bfr parameter domain (closed; for n-gons the union of the
  // sub-face squares). False for hole faces and faces out of range.
  bool face_domain_contains(int face, double u, double v) const;

  // Throws EvalError for a face out of range, a hole face or (u, v) outside the domain.
  LimitPoint evaluate(int face, double u, double v) const;
  // Batch form for many points of one face: uv holds n (u, v) pairs.
  void evaluate(int face, const double* uv, int n, LimitPoint* out) const;

  struct Stats {
    int regular_faces = 0, stam_faces = 0, local_refined_faces = 0, iterated_faces = 0,
        hole_faces = 0;
    int sharp_regular_faces = 0;  // of regular_faces: boundary / crease / corner patches
    int bspline_tiles = 0, stam_tiles = 0;  // patches built, over all faces
    int max_valence = 0;
  };
  const Stats& stats() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// Stam evaluation of one patch in isolation: `points` are the 2N+8 control points of a quad
// with an interior EV of valence N at its corner 0, in the order of gather_corner_patch()
// (face_neighborhood.h); (u, v) in the quad's parameterization (EV at (0,0)).
LimitPoint evaluate_ev_patch(int valence, const Vec3* points, double u, double v);

// Convenience: evaluate the limit point at a mesh vertex (the corner of one of its faces).
LimitPoint evaluate_at_vertex(const LimitEvaluator& eval, const Mesh& mesh, int vertex);

}  // namespace subdiv
