// limit_eval: exact evaluation of the Catmull-Clark limit surface at arbitrary (u, v).
//
// What it is for: a LimitEvaluator is built once per mesh (it copies what it needs, so it
// may outlive the mesh); then evaluate(face, u, v) returns the position and first and
// second partial derivatives (LimitPoint), from any number of threads at once. It is the
// exact-evaluation counterpart of OpenSubdiv Bfr's SurfaceFactory + Surface, with the same
// parameterization: quads have corners 0,1,2,3 at (0,0), (1,0), (1,1), (0,1); an n-gon
// (n != 4) is tiled by n quad sub-faces of size 0.5, sub-face k at (k % udim, k / udim)
// (Bfr's Parameterization::QUAD_SUBFACES, udim = 2 for n = 3, 3 for 5..9, 1 + isqrt(n - 1)
// above).
//
// Methods (FaceMethod): regular quads are bicubic B-spline patches; quads with one interior
// extraordinary vertex (EV) use J. Stam, "Exact Evaluation of Catmull-Clark Subdivision
// Surfaces at Arbitrary Parameter Values", SIGGRAPH 1998; n-gons and quads with several
// EVs are refined locally first (one or two steps) and their sub-quads evaluated as above.
// Quads at boundaries and infinitely sharp creases and corners whose corners are regular
// are B-splines with phantom points. The rest (irregular boundary/crease/corner vertices,
// darts, semi-sharp tags, interior valence 2) are refined locally per point until the
// point lies in one of those patches: exact too, in O(log(1/distance to the irregular
// vertex)) steps. Only points closer than 2^-max_iteration_depth to such a vertex are
// approximated, with LimitPoint::exact = false and an absolute position bound in
// error_bound.
//
// Cost model: construction analyses the topology (the method of every face) and builds
// only what that analysis needs (locally refined and sharp faces); the B-spline and Stam
// patches of the other faces are built on their first evaluation (thread-safe).
#pragma once

#include "mesh/mesh.h"
#include "subdiv/eval/limit_point.h"

#include <memory>
#include <stdexcept>

namespace subdiv {

//! Options of a LimitEvaluator.
struct EvalOptions {
  //! Local refinement depth limit of iterated faces (1100 reaches u, v = 1e-300).
  int max_iteration_depth = 1100;
  //! Faces without a closed-form patch are evaluated by local iteration (else evaluating
  //! them throws).
  bool allow_iteration = true;
};

//! How a face is evaluated.
enum class FaceMethod {
  Hole,          //!< hole face: not part of the surface, cannot be evaluated
  Regular,       //!< one bicubic B-spline patch, phantom points at sharp edges (exact)
  Stam,          //!< one patch with an EV at a corner (exact)
  LocalRefined,  //!< refined locally into B-spline / Stam tiles (exact)
  Iterated       //!< refined per point until it lies in a closed-form patch (exact)
};

//! Thrown by evaluation for a face out of range, a hole face, a point outside the face's
//! domain or an iterated face with iteration disabled.
class EvalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

//! The exact limit surface of a mesh, evaluated per face at Bfr (u, v) coordinates.
class LimitEvaluator {
 public:
  //! \brief Analyse `mesh` (tags included: sharpness, holes, scheme options) for evaluation.
  //! \param mesh the control mesh; copied as needed, it need not outlive the evaluator.
  //! \param opts local iteration settings.
  //! \throw std::bad_alloc when out of memory.
  explicit LimitEvaluator(const Mesh& mesh, const EvalOptions& opts = {});
  ~LimitEvaluator();
  LimitEvaluator(LimitEvaluator&&) noexcept;
  LimitEvaluator& operator=(LimitEvaluator&&) noexcept;

  //! Number of faces of the base mesh (holes included).
  int n_faces() const;
  //! \brief Number of vertices of base face `face`.
  //! \pre 0 <= face < n_faces().
  int face_size(int face) const;
  //! \brief How `face` is evaluated.
  //! \throw std::out_of_range for a face out of range.
  FaceMethod face_method(int face) const;
  //! \brief Whether `face` can be evaluated: not a hole, and not an iterated face with
  //! iteration disabled (every method is exact).
  //! \throw std::out_of_range for a face out of range.
  bool face_is_exact(int face) const;
  //! (u, v) lies in the face's Bfr parameter domain (closed; for n-gons the union of the
  //! sub-face squares). False for hole faces and faces out of range.
  bool face_domain_contains(int face, double u, double v) const;

  //! \brief The limit point (position, derivatives, curvature data) at (u, v) of `face`.
  //! Thread-safe: may be called concurrently (the face's patch is built on first use).
  //! \throw EvalError for a face out of range, a hole face, (u, v) outside the domain or
  //! an iterated face with EvalOptions::allow_iteration off.
  LimitPoint evaluate(int face, double u, double v) const;
  //! \brief The limit point at offsets (x, y) >= 0 from corner `corner` (0..3 at (0,0),
  //! (1,0), (1,1), (0,1)) of quad `face`: (u, v) = (x or 1 - x, y or 1 - y), derivatives in
  //! (u, v) as evaluate() gives them. For faces evaluated by local iteration x and y stay
  //! exact however small (integrals around irregular corners sample them down to 2^-400;
  //! evaluate(face, 1 - x, v) keeps x only to 2^-53 absolute); other faces use evaluate().
  //! `subface` >= 0: corner `corner` of that quad sub-face of an n-gon (Bfr's sub-face k, the
  //! square [k % udim, +1/2] x [k / udim, +1/2] of face coordinates), offsets in the sub-face's
  //! own unit square, derivatives in the face's coordinates as evaluate() gives them.
  //! \throw EvalError as evaluate(), or for a face that is not a quad (n-gon: a sub-face out
  //! of range).
  LimitPoint evaluate_near_corner(int face, int corner, double x, double y, int subface = -1) const;
  //! \brief Batch form for many points of one face.
  //! \param uv n (u, v) pairs. \param out n results.
  //! \throw EvalError as evaluate(); points before the offending one are written.
  void evaluate(int face, const double* uv, int n, LimitPoint* out) const;

  //! Counts of the construction's analysis.
  struct Stats {
    int regular_faces = 0, stam_faces = 0, local_refined_faces = 0, iterated_faces = 0, hole_faces = 0;
    int sharp_regular_faces = 0;  //!< of regular_faces: boundary / crease / corner patches
    //! Patches over all faces (those of Regular and Stam faces are counted at construction
    //! and built on first evaluation).
    int bspline_tiles = 0, stam_tiles = 0;
    int max_valence = 0;  //!< largest EV valence of a Stam patch
  };
  //! The analysis counts (fixed at construction).
  const Stats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! \brief Stam evaluation of one patch in isolation.
//! \param valence N of the interior EV at the quad's corner 0.
//! \param points the 2N+8 control points, in the order of gather_corner_patch()
//! (eval/internal/face_neighborhood.h).
//! \param u,v in the quad's parameterization (EV at (0,0)).
LimitPoint evaluate_ev_patch(int valence, const Vec3* points, double u, double v);

//! \brief The limit point at mesh vertex `vertex` (a corner of its first non-hole face).
//! \pre `eval` was built from `mesh`.
//! \throw EvalError if every face at the vertex is a hole.
LimitPoint evaluate_at_vertex(const LimitEvaluator& eval, const Mesh& mesh, int vertex);

}  // namespace subdiv
