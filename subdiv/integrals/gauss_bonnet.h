// gauss_bonnet: the boundary and corner terms of the generalised Gauss-Bonnet identity for a
// piecewise-smooth Catmull-Clark limit surface (infinitely sharp creases and corners).
//
// The limit surface S is smooth except along the curves of infinitely sharp edges and at
// infinitely sharp corners. Cut along the crease graph G (the infinitely sharp edges with two
// faces and the boundary edges, i.e. edges with one non-hole face), S falls into smooth
// pieces, each a surface with piecewise-smooth boundary; Gauss-Bonnet on each piece, summed:
//
//   int_S K dA + sum_creases (int kg ds on both sides) + int_boundary kg ds
//     + sum over piece corners (pi - interior angle) + sum over cone points (2 pi - total angle)
//   = 2 pi chi(pieces),   chi(pieces) = chi(S) - chi(G),  chi(G) = V_G - E_G.
//
// (Equivalently, with the corner terms of each vertex raised by (2 - k) pi for its k incident
// edges of G, the right side is 2 pi chi(S).) kg is the geodesic curvature of an edge curve
// c(t) on one face, kg = c'' . (N x c') / |c'|^3 with that face's normal N, the face's edges
// run counter-clockwise (the face on the left), so int kg ds = int c''.(N x c') / |c'|^2 dt.
// It is integrated along every face edge on G (quad sub-faces of n-gons: the two halves) by
// adaptive Gauss-Legendre quadrature (orders 8 and 16 compared, bisection where they differ,
// which grades the intervals towards irregular vertices). Smooth interior edges need no
// term: both faces give the same curve with opposite orientation and the same normal.
//
// Piece corners, by the vertex's final (stationary) rule: a crease vertex (two infinitely
// sharp edges) has interior angle pi on each side (the crease curve is a C1 cubic B-spline
// and each side is tangent-plane continuous there), so its term is 0; a dart (one such edge)
// has one piece corner of interior angle 2 pi (term -pi). At a corner vertex (infinitely sharp
// vertex, or three or more infinitely sharp edges), at the ends of hole boundaries and where
// rules mix, the interior angle of each piece (the faces between two edges of G) is the sum
// of its faces' corner angles, each the angle between the limit tangents of the face's two
// edges at the vertex: from c'(tau) - tau c''(tau) along each edge at tau = 2^-20 .. 2^-25,
// Aitken-extrapolated (the angles converge geometrically, like (mu/lambda)^k at an irregular
// corner), the difference of two extrapolations taken as the error. An infinitely sharp
// corner with no sharp edge is a cone point: its term is 2 pi minus the sum of its face angles.
#pragma once

#include "mesh/mesh.h"

#include <string>
#include <vector>

namespace subdiv {

class LimitEvaluator;

//! Options of gauss_bonnet_terms().
struct GaussBonnetOptions {
  //! Absolute target error of the geodesic-curvature integrals, shared by the edge sides.
  double tol = 1e-11;
  //! Bisection depth limit of one edge's quadrature.
  int max_split = 60;
  //! Evaluation limit of one edge side's quadrature (then it is reported as not converged).
  long max_evaluations = 200000;
  //! Edge sides in parallel (TBB).
  bool parallel = true;
};

//! The terms of the generalised Gauss-Bonnet identity except int K dA (see integrate.h).
struct GaussBonnetTerms {
  bool applicable = true;      //!< false: non-manifold edges (see not_applicable)
  std::string not_applicable;  //!< why the identity is not evaluated
  int chi_surface = 0;         //!< V - E + F of the non-hole faces (those integrated)
  int chi_crease_graph = 0;    //!< V_G - E_G of the crease graph G (sharp and boundary edges)
  int chi_pieces = 0;          //!< chi_surface - chi_crease_graph: sum of the pieces' chi
  int crease_edges = 0;        //!< infinitely sharp edges with two faces
  int boundary_edges = 0;      //!< edges with one non-hole face
  int corner_vertices = 0;     //!< vertices whose piece corners are measured (corner rule, holes)
  int dart_vertices = 0;       //!< crease ends inside a smooth region (term -pi each)
  int cone_vertices = 0;       //!< infinitely sharp corners with no sharp edge
  int sector_wedges = 0;       //!< piece corners whose angle came from the sector eigen-analysis
  double kg_creases = 0;       //!< int kg ds along both sides of every crease curve
  double kg_boundary = 0;      //!< int kg ds along the boundary curves
  double corner_angles = 0;    //!< sum of (pi - interior angle) and cone terms
  double kg_creases_error = 0, kg_boundary_error = 0, corner_error = 0;  //!< estimates
  long evaluations = 0;                                                  //!< limit-surface evaluations used
  bool converged = true;                                                 //!< every edge and corner met its tolerance
  std::vector<std::string> unconverged;  //!< where and why, one line each ("face 12 edge 2: ...")
  //! The left side without int K dA.
  double boundary_sum() const { return kg_creases + kg_boundary + corner_angles; }
};

//! True when the mesh has infinitely sharp edges or vertices (level-0 tags, sharpness >= 10).
//! \param mesh control mesh
bool has_infinitely_sharp_features(const Mesh& mesh);

//! Crease, boundary and corner terms of the generalised Gauss-Bonnet identity.
//! \param mesh control mesh (the one `eval` was built from)
//! \param eval its limit evaluator
//! \param opts quadrature tolerance and limits
GaussBonnetTerms gauss_bonnet_terms(const Mesh& mesh, const LimitEvaluator& eval, const GaussBonnetOptions& opts = {});

}  // namespace subdiv
