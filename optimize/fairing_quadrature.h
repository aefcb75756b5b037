// fairing_quadrature: the fixed quadrature over the exact limit surface on which fairing
// energies are minimised: sample points (with limit stencils) and weights, built once per
// problem.
//
// The patches are those of subdiv::limit_patches() (one per quad, one per n-gon sub-face),
// each integrated like subdiv::integrate does: a tensor Gauss-Legendre rule of order
// `order` on squares, split h-adaptively on the mesh's own geometry (a square is split in four
// while the rule on it and on its quarters disagree, see QuadratureOptions); a patch with an extraordinary corner
// is cut into quadrants, and the EV quadrant into Stam's rings (tiles of side 2^-n of the
// quadrant), rings n = 1..R with R the smallest ring after which the geometric tail
// r^R / (1 - r) is below `ring_tol` (r the decay ratio of the slowest energy in use, from
// the EV's eigenvalues, see integrate.h), with order `order` while a ring carries more than
// 1% of the quadrant (r^(n-1) >= 1e-2), one less down to 1e-4 and 2 beyond; the last ring's
// weight is multiplied by
// 1 / (1 - r), which adds the geometric tail. Each sample's derivatives are in the chart of
// its own tile (side 2^-chart of the face parameter), so the weights are those of the rule
// on [0, 1]^2 and nothing overflows near an EV.
#pragma once

#include "mesh/mesh.h"
#include "subdiv/eval/limit_stencil.h"

#include <vector>

namespace subdiv::optimize {

struct QuadratureOptions {
  int order = 4;            // Gauss-Legendre points per direction on each tile
  int split = 0;            // regular patches are split into at least 2^split x 2^split squares
  int max_split = 3;        // ... and at most 2^max_split x 2^max_split (h-adaptivity)
  double adapt_tol = 1e-6;  // a square is split while the rule on it and on its quarters differ
                            // by more than adapt_tol of the integrand's total, shared by area
  double ring_tol = 1e-9;   // relative tail at which the rings around an EV stop
  bool curvature = true;    // energies with curvature are used (slower ring decay)
  int max_rings = 200;
};

struct FairingQuadrature {
  LimitStencilTable stencils;
  // Per sample: quadrature weight for area-like integrands (area, volume) and for
  // curvature integrands (their ring tails decay at different rates).
  std::vector<double> w_area, w_curv;
  int rings = 0;         // deepest ring used around an EV
  int ev_quadrants = 0;  // EV quadrants cut into rings
  double build_seconds = 0;
  int n_samples() const { return stencils.n_samples(); }
};

//! Build the samples, weights and stencils of `mesh` (positions unused).
FairingQuadrature build_fairing_quadrature(const Mesh& mesh, const QuadratureOptions& opts = {});

}  // namespace subdiv::optimize
