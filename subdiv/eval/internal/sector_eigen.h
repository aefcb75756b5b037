// sector_eigen: eigen-analysis of the local subdivision matrix of one sector of a vertex
// (D. Zorin and D. Kristjansson, "Evaluation of Piecewise Smooth Subdivision Surfaces",
// The Visual Computer 2002), for the vertices no closed form covers: boundary, crease and
// corner vertices with an irregular number of faces, darts, interior valence 2.
//
// The sector of face f at vertex v is the set of faces around v reached from f without
// crossing a sharp edge; with infinitely sharp edges its one-ring (v, the edge neighbours
// and face diagonals of its faces, all quads) maps onto the child one-ring (the vertex
// point of v, the edge points, the face points) by a matrix S, built here by refining unit
// vectors with the full rules of refine_level.h. The left eigenvectors of S for the
// eigenvalues below 1 are the limit masks of the sector's eigenmodes: the two leading ones
// give the limit tangents, and the eigenvalues give the decay of ring areas and curvature.
#pragma once

#include "subdiv/refine/topology.h"

#include <vector>

namespace subdiv {

struct SectorMode {
  double lambda;  // real eigenvalue below 1 (complex ones are left out)
  Vec3 tangent;   // the left eigenvector applied to the points (zero when none given)
};

// Modes of the sector of quad f at vertex v of L, descending. False if a face of the sector
// is not a quad or the eigen-solver fails.
bool sector_eigen(const Level& L, const VertexFaces& vf, const SchemeOptions& options, const Vec3* P, int v, int f,
                  std::vector<SectorMode>& modes);

// Unit normal of the sector's tangent plane, t1 x t2 of its two leading modes; `reference`
// (a normal measured just inside the face) sets the sign and picks the pair where the
// second eigenvalue ties with others. False without a clear answer (more than about 25
// degrees from the reference).
bool sector_normal(const Level& L, const VertexFaces& vf, const SchemeOptions& options, const Vec3* P, int v, int f,
                   const Vec3& reference, Vec3& normal);

// Interior angle at v of the piece corner (wedge) holding face f: the faces around v between
// two infinitely sharp or boundary edges (all of them at a cone point), for Gauss-Bonnet. For
// a vertex its rule keeps fixed (corner rule) the crease neighbours' limit tangents are their
// control edges; with one face the angle is theirs. Several faces: the interior points move
// like mu^m (mu > 1/2, T's leading eigenvalue) or m 2^-m (mu = 1/2: a Jordan block with the
// crease modes), so every smooth edge ends along one direction w from the leading left
// eigenvector, and the face angles are angle(c1, w), 0, ..., 0, angle(w, c2). Exact up to
// rounding, where the angles measured on the surface converge like 0.86^m or 1/m^2.
// False where this does not apply: semi-sharp tags at v, holes, v not fixed by its rule, a
// leading eigenvalue below 1/2 with several faces, ties, or an eigen-solver failure.
bool sector_wedge_angle(const Level& L, const VertexFaces& vf, const SchemeOptions& options, const Vec3* P, int v,
                        int f, double& angle);

// Corner k of face f of L for integration (integrate.h's EvCorner): Regular; Irregular with
// ring ratios lambda = sqrt(lambda1 lambda2) (ring areas shrink like lambda1 lambda2) and mu
// = the third eigenvalue; or Decaying (semi-sharp tags still changing the rules). Refines
// once locally when faces around the corner are not quads.
enum class CornerKind { Regular, Irregular, Decaying };
CornerKind classify_corner(const Level& L, const VertexFaces& vf, const SchemeOptions& options, int f, int k,
                           double& lambda, double& mu);

// Like classify_corner(), but a Decaying corner is refined locally (2 rings around the corner's
// sub-face) until its semi-sharp tags are spent, at most `max_levels` steps: the kind it then
// has (Regular or Irregular with its eigenvalue ratios; Decaying if still changing) and in
// `levels` the steps that took (0 where the corner was not decaying). Rings around the corner
// closer than 2^-levels follow the returned kind's ratios; the outer ones do not.
CornerKind classify_corner_after_decay(const Level& L, const VertexFaces& vf, const SchemeOptions& options, int f,
                                       int k, double& lambda, double& mu, int& levels, int max_levels = 12);

}  // namespace subdiv
