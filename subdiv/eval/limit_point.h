//! \file
//! limit_point: one evaluated point of the Catmull-Clark limit surface, what
//! LimitEvaluator::evaluate (limit_eval.h) returns and what differential.h, limit_stencil.h,
//! the tessellation and the integrals consume: the position, first and second partial
//! derivatives in two parameterizations, and how exact the point is.
//!
//! Parameterization: (u, v) is the base face's Bfr parameterization (OpenSubdiv Bfr; quads
//! [0,1]^2 with corners 0..3 at (0,0), (1,0), (1,1), (0,1), n-gons tiled by quad sub-faces,
//! see limit_eval.h). Derivatives are with respect to those u, v, in the mesh's length units.
//!
//! Near an extraordinary vertex (EV) the derivatives with respect to the base face's (u,v)
//! grow without bound (like (2 lambda)^n at subdivision depth n, lambda the subdominant
//! eigenvalue of Stam 1998). The evaluator therefore also returns the derivatives in the
//! parameterization of the sub-tile it evaluated (d*), which are always representable;
//! differential geometry (normal, curvature) is computed from those, since it does not depend
//! on the parameterization. D* = d* scaled by 2^depth (first derivatives) or 4^depth (second):
//! they saturate to +-inf when the true value exceeds the double range, and `overflow` says so.
#pragma once

#include "mesh/mesh.h"

namespace subdiv {

//! \brief Position and derivatives of the limit surface at one (face, u, v).
struct LimitPoint {
  Vec3 P{0, 0, 0};  // position on the limit surface
  // With respect to the base face's (u, v) (Bfr's parameterization of the face).
  Vec3 Du{0, 0, 0}, Dv{0, 0, 0}, Duu{0, 0, 0}, Duv{0, 0, 0}, Dvv{0, 0, 0};
  // With respect to the evaluated sub-tile's own parameterization; always finite.
  Vec3 du{0, 0, 0}, dv{0, 0, 0}, duu{0, 0, 0}, duv{0, 0, 0}, dvv{0, 0, 0};
  // Scale exponent of the local parameterization: D = d * 2^depth (first), d * 4^depth
  // (second). For B-spline tiles it is the tile's subdivision level; deep near an EV it is
  // chosen so that first and second derivatives both stay representable (it then differs
  // from `level` and can be < 0).
  int depth = 0;
  // Second derivatives for curvature: duu, duv, dvv plus tangential multiples of du, dv (the
  // 2-jet of the same surface in a chart with the same first derivatives). Near an EV the
  // true second derivatives have a large tangential part (from the subdominant eigenvalue)
  // that swamps their normal component in rounding; these have it removed. Curvature from
  // (du, dv, duu_c, duv_c, dvv_c) equals curvature from (du, dv, duu, duv, dvv) exactly in
  // exact arithmetic, and stays accurate at any depth. Equal to duu.. away from EVs.
  Vec3 duu_c{0, 0, 0}, duv_c{0, 0, 0}, dvv_c{0, 0, 0};
  int level = 0;               // subdivision level of the evaluated tile (0: the base face)
  bool exact = true;           // false: approximated by local refinement, see error_bound
  double error_bound = 0.0;    // bound on the position error when !exact (absolute)
  bool at_ev = false;          // (u,v) is an extraordinary vertex: Du/Dv/curvature undefined there
  bool overflow = false;       // some D* saturated to +-inf because the true value exceeds 1e308
  Vec3 normal_at_ev{0, 0, 0};  // when at_ev: unit normal from the limit tangent masks/eigenvectors
};

//! \brief (u, v) of the point at offsets (x, y) >= 0 from quad corner `corner` (0..3 at (0,0),
//! (1,0), (1,1), (0,1)) along u and v. (1 - x keeps x only to 2^-53 absolute: where that matters
//! see LimitEvaluator::evaluate_near_corner.)
inline void quad_corner_uv(int corner, double x, double y, double& u, double& v) {
  u = corner == 1 || corner == 2 ? 1 - x : x;
  v = corner >= 2 ? 1 - y : y;
}

}  // namespace subdiv
