//! \file
//! differential: differential geometry of the limit surface at one evaluated point, what the
//! curvature maps, the tessellation's per-vertex fields and the integrals (total curvature,
//! Willmore energy) are made of.
//!
//! From a LimitPoint (limit_point.h) differential() gives the normal, a tangent frame, the first
//! and second fundamental forms, Gaussian and mean curvature, principal curvatures and
//! directions (M. do Carmo, "Differential Geometry of Curves and Surfaces", 1976, 3.3).
//! Everything is computed from the derivatives in the evaluated sub-tile's own
//! parameterization (LimitPoint::du, dv and the curvature-safe second derivatives duu_c,
//! duv_c, dvv_c; duu, duv, dvv when those are all zero), which stay representable near an
//! extraordinary vertex; curvature does not depend on the parameterization.
//!
//! Accuracy: derivatives are rescaled by exact powers of two before any product is formed and
//! no cancelling H^2 - K is formed (the method is described in differential.cpp), so the result
//! is as accurate as the derivatives it is given (docs/ACCURACY.md); curvature whose true
//! magnitude exceeds the double range saturates to +-inf with `overflow` set.
//!
//! Conventions: n = du x dv / |du x dv| (outward for counter-clockwise faces seen from
//! outside); H = (k1 + k2) / 2 with the sign that gives H = +1/r on a sphere of radius r with
//! outward normals (so H = -<Laplace-Beltrami x, n> / 2); k1 >= k2. Curvatures are in inverse
//! mesh length units (K in inverse squared units).
#pragma once

#include "subdiv/eval/limit_point.h"

namespace subdiv {

//! \brief Differential geometry at one limit point. At an extraordinary vertex only the normal
//! and tangent frame are defined (undefined_at_ev); elsewhere nothing is NaN.
struct Differential {
  Vec3 normal{0, 0, 0};                         // unit normal; LimitPoint::normal_at_ev at an extraordinary vertex
  Vec3 tangent_u{0, 0, 0}, tangent_v{0, 0, 0};  // orthonormal frame: du direction, normal x it
  // Fundamental forms in the sub-tile's parameterization (that of LimitPoint::du ...). They
  // are the true values there and may under- or overflow for points extremely close to an
  // EV; the curvatures below never depend on that. NaN at an EV.
  double E = 0, F = 0, G = 0;         // first:  du.du, du.dv, dv.dv
  double L = 0, M = 0, N = 0;         // second: duu.n, duv.n, dvv.n (sign as in do Carmo)
  double K = 0, H = 0;                // Gaussian, mean (H = +1/r on an outward sphere)
  double k1 = 0, k2 = 0;              // principal curvatures, k1 >= k2
  Vec3 dir1{0, 0, 0}, dir2{0, 0, 0};  // unit principal directions in 3D (NaN at an EV)
  bool undefined_at_ev = false;       // at an EV: curvature, forms and directions are NaN
  bool overflow = false;              // some curvature saturated to +-inf (true value > 1e308)
  bool degenerate = false;            // du x dv == 0 off an EV (degenerate control geometry):
                                      // normal and curvature are 0, not meaningful; or du, dv
                                      // parallel to rounding (the chart folds, as it does deep
                                      // at a one-face crease corner): normal kept, curvature 0
                                      // and not meaningful
};

//! \brief Differential geometry at an evaluated limit point.
//! \param p  a point from LimitEvaluator::evaluate (or any LimitPoint with consistent du, dv,
//!           duu.., depth; at_ev and normal_at_ev are honoured).
//! \return never NaN off an EV; see Differential's flags for EVs, overflow and degenerate charts.
Differential differential(const LimitPoint& p);

}  // namespace subdiv
