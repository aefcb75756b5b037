// fairing: move chosen control points so that the exact Catmull-Clark limit surface minimises
// a weighted mix of area, Willmore (int H^2 dA), thin-plate (int k1^2 + k2^2 dA) and
// fidelity energies (fairing_energy.h), with the others fixed, optionally keeping the
// enclosed volume or the area. Solved with Ceres: trust-region least squares
// (Levenberg-Marquardt or dogleg, sparse normal Cholesky) on the energy's residual form, or
// the line-search GradientProblemSolver (L-BFGS, nonlinear conjugate gradient) on E and its
// analytic gradient.
//
// Constraints: where every weighted term is scale invariant (Willmore, thin plate) and no
// vertex is fixed, the kept quantity is restored exactly by scaling about the centroid
// after the solve (volume is homogeneous of degree 3, area of degree 2). Otherwise an
// augmented-Lagrangian outer loop adds lambda c + rho/2 c^2 (c the relative violation) and
// corrects the quadrature's target by the difference to subdiv::integrate's value, until
// integrate's value is within `keep_tol` of the input's.
//
// Energies before and after are measured by subdiv::integrate (exact to its tolerance), not
// by the fixed quadrature the solver uses; the report gives both.
#pragma once

#include "mesh/mesh.h"
#include "optimize/fairing_energy.h"
#include "subdiv/integrals/integrate.h"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace subdiv::optimize {

enum class Solver { LevenbergMarquardt, Dogleg, LBFGS, NonlinearCG };
enum class Keep { None, Volume, Area };

const char* solver_name(Solver s);  // "lm", "dogleg", "lbfgs", "ncg"
const char* keep_name(Keep k);      // "none", "volume", "area"

struct IterationInfo {
  int iteration = 0;  // over all outer (constraint) rounds
  int outer = 0;      // augmented-Lagrangian round (0 without one)
  EnergyTerms terms;  // at the current iterate (fixed quadrature)
  double gradient_norm = 0, step_norm = 0;
  double relative_change = 0;  // |energy change| / max(|E|, floor) of this step (0 at the start)
  double elapsed = 0;          // seconds since the solve began
};

struct FairingOptions {
  EnergyWeights weights;
  Solver solver = Solver::LBFGS;  // measured fastest on every test problem (docs/OPTIMIZE.md)
  Keep keep = Keep::None;
  int max_iterations = 200;  // every iteration counts: constraint rounds and quadrature rebuilds included
  // Stopping (docs/OPTIMIZE.md, "When it stops"): converged when the gradient's max norm times the
  // bounding-box diagonal d (dE/dX d is dimensionless) is at most `gtol`; or when the relative
  // energy change is at most `tol` and the gradient then stops falling (no halving within 10
  // iterations, at most 100 more); or when a step is below `xtol` relative to the points (Ceres'
  // parameter tolerance). The energy change alone stops a quadratic minimum at |x - x*| ~ sqrt(tol):
  // the gradient, linear in the distance, resolves it to 1e-8 and below.
  double tol = 1e-10;   // relative change of the energy
  double gtol = 1e-10;  // |dE/dX|_max * d
  double xtol = 1e-14;  // relative step
  // Energies below absolute_energy_floor() are "zero": the relative energy change and the quadrature
  // check are taken against max(|E|, energy_floor * scale), scale = w_area + 4 pi (w_willmore +
  // w_thinplate) + w_fidelity (each term's natural size: A / d^2 ~ 1, a round sphere's 4 pi).
  double energy_floor = 1e-6;
  // Fidelity in a unit a user can reason about: when > 0, weights.fidelity is set (it must be 0)
  // so that a root-mean-square displacement of the free vertices of D times the bounding-box
  // diagonal costs as much as the other terms at the input (measured by integrate):
  // w = max(E_other(X0), floor) / (n_free D^2). The optimum moves less than D d (moving further
  // costs more than all the other terms could gain). FairingResult::fidelity_weight reports w.
  double fidelity_displacement = 0;
  double keep_tol = 1e-9;  // relative violation allowed for the kept quantity
  QuadratureOptions quadrature;
  double integrate_tol = 1e-9;  // tolerance of the before/after integrals
  int threads = 2;
  double fold_ratio = 1e-6;  // area element below this fraction of its input value: folded
  // The fixed quadrature's objective must agree with integrate's within this (relative);
  // else the quadrature is rebuilt finer (order + 2, ring_tol / 100) and the solve goes on,
  // at most twice: an optimiser can hide curvature between fixed samples.
  double quadrature_check = 1e-4;
  const std::atomic<bool>* stop = nullptr;                        // set (e.g. by a signal handler): stop cleanly
  std::function<void(const IterationInfo&)> on_iteration;         // one call per iteration
  std::function<void(int, const std::vector<Vec3>&)> on_iterate;  // the accepted iterate
  // Called as each phase begins: "integrals_before", "quadrature" (stencils included), "solve",
  // "integrals_check" (the quadrature check, the kept quantity), "integrals_after".
  std::function<void(const char*)> on_phase;
};

//! The absolute energy below which relative comparisons use a floor instead (energy_floor above).
double absolute_energy_floor(const FairingOptions& o);

enum class FairingStatus { Converged, MaxIterations, Interrupted, NonFinite, Degenerate, QuadratureMismatch, Failed };
const char* status_name(FairingStatus s);  // "converged", "max_iterations", ...

struct FairingResult {
  Mesh mesh;  // the input with the best iterate's points (tags kept)
  FairingStatus status = FairingStatus::Failed;
  std::string message;  // what happened (and at which iteration)
  int iterations = 0;
  int outer_rounds = 0;
  EnergyTerms quadrature_before, quadrature_after;  // on the solver's fixed quadrature
  LimitIntegrals before, after;                     // subdiv::integrate
  bool after_measured = false;                      // false when interrupted: the run ends without measuring
  double kept_before = 0, kept_after = 0;           // integrate's volume or area
  double fidelity_weight = 0;                       // the weight used (derived with fidelity_displacement)
  // At the iteration limit: how far (relative) the objective is estimated above its limit, from the
  // rate at which the last steps' changes shrink (NaN when they do not, or when the run converged).
  double estimated_remaining = NAN;
  std::string constraint_method;  // "none", "scaling", "augmented-lagrangian"
  std::string solver_report;      // Ceres' brief report(s)
  int samples = 0, rings = 0, stencil_colours = 0, stencil_probes = 0;
  int quadrature_order = 0, quadrature_rebuilds = 0;
  double quadrature_mismatch = 0;  // |objective (quadrature) - objective (integrate)| / objective
  double stencil_seconds = 0, solve_seconds = 0, integrate_seconds = 0;
  std::vector<Vec3> gradient;  // dE/dX at the result (fixed quadrature), every vertex
  std::vector<IterationInfo> history;
};

//! Fair `mesh` with the vertices where fixed[v] != 0 held in place (bit-identical).
//! \throw std::invalid_argument for a problem that has no meaning (no free vertex, no
//!        energy, --keep volume on an open mesh, area alone on a closed mesh with nothing
//!        kept, fixed or held by fidelity: it would collapse).
FairingResult fair(const Mesh& mesh, const std::vector<char>& fixed, const FairingOptions& opts);

//! Energy weights from "area=1,willmore=0.1,thinplate=0,fidelity=0.01".
//! \throw std::invalid_argument naming the bad term (unknown, negative, not a number).
EnergyWeights parse_energy_spec(const std::string& spec);

//! Vertex selection: "boundary", or indices and ranges "0,5,7-12". Returns one flag per vertex.
//! \throw std::invalid_argument for an index out of range or a malformed list.
std::vector<char> parse_vertex_selection(const Mesh& mesh, const std::string& spec);

}  // namespace subdiv::optimize
