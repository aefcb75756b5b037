// limit_iterate: exact limit evaluation by local refinement, for the faces the closed-form
// patches of limit_eval.h do not cover at level 0 (irregular boundary, crease and corner
// vertices, darts, semi-sharp tags, interior valence 2, n-gons with sharp tags).
//
// The face is refined locally around the evaluated point only, with the full sharpness
// rules of refine_level.h (so the neighbourhood evolves exactly as in the full mesh), until
// the sub-face containing (u, v) is a patch with a closed form: a regular smooth or sharp
// B-spline patch (sharp_patch.h), or a smooth neighbourhood evaluated by Stam's method.
// Semi-sharp tags decay on the way, so this is "refine until the sharpness is spent". Every
// point other than an irregular vertex itself reaches such a patch after about
// log2(1 / distance) steps; the result is exact (no truncation, only rounding). At an
// irregular vertex (stationary: it never becomes regular) the position is the vertex's
// limit mask (limit_mask.h), curvature is undefined (at_ev) and the normal is f's side's
// tangent plane from the eigenvectors of the local subdivision matrix (Zorin & Kristjansson
// 2002), the sign from a point just inside the face.
//
// Precision: the local points are kept as offsets from a moving origin, rescaled by a power
// of two each level, so first derivatives keep full relative precision at any depth. The
// normal part of the second derivatives shrinks relative to the tangential part like
// (mu / lambda)^n at depth n (lambda, mu the vertex's two leading eigenvalues); its rounding
// error relative to itself grows like 1e-16 (lambda / mu)^n, so curvature within about
// 2^-30 of an irregular boundary vertex is good to about 1e-7 only (Stam's patches around
// interior vertices have no such loss). Points that reach `max_depth` without a closed form
// (closer than 2^-max_depth to an irregular vertex) are estimated bilinearly and flagged
// approximate with a convex-hull bound.
#pragma once

#include "mesh/mesh.h"
#include "subdiv/eval/limit_point.h"

#include <memory>

namespace subdiv {

class IteratedEvaluator {
 public:
  IteratedEvaluator(const Mesh& mesh, int max_depth);
  ~IteratedEvaluator();
  // (u, v) in the face's Bfr domain.
  void evaluate(int face, double u, double v, LimitPoint& p) const;
  // The point at offsets (x, y) >= 0 from corner `corner` of quad `face` along u and v
  // (u = x or 1 - x, v = y or 1 - y), with x and y kept exact however small (evaluate() at
  // 1 - x keeps x only to 2^-53 absolute). `subface` >= 0: of that sub-face of an n-gon (its
  // own [0,1]^2, derivatives still in the face's coordinates).
  void evaluate_near_corner(int face, int corner, double x, double y, LimitPoint& p, int subface = -1) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace subdiv
