// energy_density: the fairing integrands at one point of the limit surface, from the point's
// position and derivatives in some chart (a, b = first, uu, uv, vv = second derivatives),
// with their analytic gradients with respect to those six vectors.
//
// With N = a x b, J = |N| (the area element), E, F, G the first fundamental form and
// l = uu.N, m = uv.N, n = vv.N the second form times J:
//   area       J
//   volume     P.N / 3                     (enclosed volume, divergence theorem)
//   Willmore   H^2 J = S^2 / (4 J^5),      S = E n - 2 F m + G l
//   thin plate (k1^2 + k2^2) J = (4 H^2 - 2 K) J = S^2 / J^5 - 2 (l n - m^2) / J^3
// Willmore and thin plate are invariant under a common scaling of (a, b, uu, uv, vv), so
// they are evaluated after scaling by a power of two (exact; no under/overflow in J^5).
// The least-squares residuals whose squares sum to these densities are given too: N / sqrt(J)
// (three of them: Gauss-Newton on a single sqrt(J) would not see the normal turn, and would
// converge only linearly to a flat optimum), H sqrt(J), and sqrt(J) (A11, sqrt(2) A12, A22)
// with A the shape operator in an orthonormal tangent frame (|A|_F^2 = k1^2 + k2^2).
#pragma once

#include "subdiv/eval/limit_stencil.h"

namespace subdiv::optimize {

//! Point quantities, in StencilPart order: P, a (Du), b (Dv), uu, uv, vv.
using PointJet = StencilValues;

struct DensityWeights {
  double area = 0, volume = 0, willmore = 0, thinplate = 0;
};

struct Densities {
  double area = 0, volume = 0, willmore = 0, thinplate = 0;
  bool degenerate = false;  // J == 0 (or not finite): curvature terms are zero and not meaningful
};

//! The four densities at one point; when `grad` is given, adds the gradient of
//! sum_k weight_k * density_k with respect to the six vectors to it.
Densities densities(const PointJet& d, const DensityWeights& w, PointJet* grad);

//! Residuals: N / sqrt(J) (area, 3), H sqrt(J) (Willmore), sqrt(J) (A11, sqrt2 A12, A22)
//! (thin plate, 3), each times sqrt(weight), with their gradients (jac: one PointJet per
//! residual). Returns the number written (0..7): area if w.area > 0, then Willmore if
//! w.willmore > 0, then thin plate if w.thinplate > 0. All zero when degenerate.
int residuals(const PointJet& d, const DensityWeights& w, double* r, PointJet* jac, bool* degenerate);

//! Number of residuals residuals() writes for these weights.
int residual_count(const DensityWeights& w);

}  // namespace subdiv::optimize
