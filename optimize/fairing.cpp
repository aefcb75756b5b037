#include "optimize/fairing.h"

#include "optimize/internal/ceres_fairing.h"
#include "subdiv/refine/topology.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace subdiv::optimize {

namespace {

using internal::now_seconds;

void set_points(Mesh& m, const std::vector<Vec3>& X) {
  for (auto v : m.poly.vertices()) m.poly.set_point(v, X[v.idx()]);
}

void validate(const Mesh& mesh, const std::vector<char>& fixed, const FairingOptions& o) {
  const EnergyWeights& w = o.weights;
  if (!(w.area > 0 || w.willmore > 0 || w.thinplate > 0 || w.fidelity > 0))
    throw std::invalid_argument("no energy term has a positive weight");
  if (fixed.size() != mesh.n_vertices()) throw std::invalid_argument("fixed-vertex flags do not match the mesh");
  const long n_fixed = std::count_if(fixed.begin(), fixed.end(), [](char c) { return c != 0; });
  if (n_fixed == static_cast<long>(fixed.size()))
    throw std::invalid_argument("every vertex is fixed: nothing to optimise");
  const bool closed = is_closed(mesh);
  if (o.keep == Keep::Volume && !closed)
    throw std::invalid_argument("--keep volume needs a closed mesh (this one has a boundary or holes)");
  if (closed && w.area > 0 && o.keep == Keep::None && w.fidelity == 0 && n_fixed == 0)
    throw std::invalid_argument(
        "a closed surface minimising area with nothing kept, fixed or held by fidelity collapses to a point: "
        "add --keep volume, --fix or a fidelity weight");
  if (o.max_iterations < 0) throw std::invalid_argument("max iterations must be >= 0");
  if (!(o.tol > 0)) throw std::invalid_argument("tolerance must be > 0");
}

}  // namespace

double absolute_energy_floor(const FairingOptions& o) {
  const EnergyWeights& w = o.weights;
  return o.energy_floor * (w.area + 4 * M_PI * (w.willmore + w.thinplate) + w.fidelity);
}

namespace {

void phase(const FairingOptions& o, const char* name) {
  if (o.on_phase) o.on_phase(name);
}

// FairingOptions::fidelity_displacement: the weight at which an RMS move of D d of the free
// vertices costs as much as the other terms at the input (integrate's values).
double fidelity_weight(const Mesh& mesh, const std::vector<char>& fixed, FairingOptions opts,
                       const LimitIntegrals& before) {
  opts.weights.fidelity = 0;
  const EnergyWeights& w = opts.weights;
  const double d = bbox_diagonal(mesh_points(mesh));
  const double other = w.area * before.integrals[Integrand::Area] / (d * d) +
                       w.willmore * before.integrals[Integrand::H2] +
                       w.thinplate * before.integrals[Integrand::ThinPlate];
  const double n_free = static_cast<double>(std::count(fixed.begin(), fixed.end(), 0));
  const double D = opts.fidelity_displacement;
  return std::max(other, absolute_energy_floor(opts)) / (n_free * D * D);
}

double kept_value(const LimitIntegrals& I, Keep k) {
  return k == Keep::Volume ? I.integrals[Integrand::Volume] : I.integrals[Integrand::Area];
}

// One solve on a fixed quadrature: unconstrained, or the augmented-Lagrangian rounds that
// hold the kept quantity (measured by integrate, the quadrature's bias corrected each round).
internal::InnerResult solve_constrained(const FairingEnergy& E, const std::vector<char>& fixed,
                                        const FairingOptions& opts, bool scaling, FairingResult& R,
                                        std::vector<Vec3>& X, int& iterations, double t0) {
  IntegrateOptions io;
  io.tol = opts.integrate_tol;
  internal::Penalty P;
  const EnergyTerms start = E.evaluate(X, nullptr);
  if (opts.keep != Keep::None && !scaling) {
    P.kept = opts.keep == Keep::Volume ? FairingEnergy::Kept::Volume : FairingEnergy::Kept::Area;
    Mesh cur = R.mesh;
    set_points(cur, X);
    const double exact = kept_value(integrate_limit_surface(cur, io), opts.keep);
    const double Mq = opts.keep == Keep::Volume ? start.volume : start.area;
    P.target = R.kept_before - (exact - Mq);  // the quadrature's value at the input's kept quantity
    P.rho = 100 * std::max(1.0, std::abs(start.total));
  }
  internal::InnerResult inner;
  double last_c = INFINITY;
  for (int outer = 0;; ++outer) {
    // --max-iter counts every iteration: each round gets what the earlier ones left.
    FairingOptions round = opts;
    round.max_iterations = opts.max_iterations - iterations;
    if (round.max_iterations <= 0 && (outer > 0 || iterations > 0)) {
      inner.status = FairingStatus::MaxIterations;
      inner.message = "iteration limit " + std::to_string(opts.max_iterations) + " reached over " +
                      std::to_string(outer) + " constraint round(s) and the quadrature rebuilds";
      break;
    }
    inner = internal::solve_inner(E, fixed, P, round, X, iterations, outer, t0, R.history);
    iterations += inner.iterations;
    R.solver_report += (R.solver_report.empty() ? "" : "\n") + inner.report;
    R.outer_rounds = outer + 1;
    if (P.kept == FairingEnergy::Kept::None) break;
    if (inner.status != FairingStatus::Converged && inner.status != FairingStatus::MaxIterations) break;
    Mesh cur = R.mesh;
    set_points(cur, X);
    const double t = now_seconds();
    const double exact = kept_value(integrate_limit_surface(cur, io), opts.keep);
    R.integrate_seconds += now_seconds() - t;
    const EnergyTerms q = E.evaluate(X, nullptr);
    const double Mq = P.kept == FairingEnergy::Kept::Volume ? q.volume : q.area;
    const double c_exact = (exact - R.kept_before) / R.kept_before;
    if (std::abs(c_exact) <= opts.keep_tol || outer >= 15 || inner.status == FairingStatus::MaxIterations) break;
    const double c = (Mq - P.target) / P.target;
    P.lambda += P.rho * c;
    if (std::abs(c_exact) > 0.25 * last_c) P.rho *= 10;
    last_c = std::abs(c_exact);
    P.target = R.kept_before - (exact - Mq);
  }
  return inner;
}

// Scale invariant terms, nothing fixed: the kept quantity restored exactly by scaling about the
// centroid (volume is homogeneous of degree 3 in the points, area of degree 2).
void restore_by_scaling(const Mesh& mesh, const FairingOptions& opts, double kept_before, std::vector<Vec3>& X) {
  IntegrateOptions io;
  io.tol = opts.integrate_tol;
  Mesh cur = mesh;
  set_points(cur, X);
  const double now = kept_value(integrate_limit_surface(cur, io), opts.keep);
  const double s = opts.keep == Keep::Volume ? std::cbrt(kept_before / now) : std::sqrt(kept_before / now);
  Vec3 c(0, 0, 0);
  for (const Vec3& x : X) c += x;
  c /= static_cast<double>(X.size());
  for (Vec3& x : X) x = c + s * (x - c);
}

// A converged run whose kept quantity (integrate's) is still off is not converged.
void check_kept(const FairingOptions& opts, FairingResult& R) {
  if (opts.keep == Keep::None || !R.after_measured) return;
  R.kept_after = kept_value(R.after, opts.keep);
  if (R.status == FairingStatus::Converged &&
      std::abs(R.kept_after - R.kept_before) > opts.keep_tol * std::abs(R.kept_before)) {
    R.status = FairingStatus::MaxIterations;
    R.message = std::string("the kept ") + keep_name(opts.keep) + " is off by " +
                std::to_string((R.kept_after - R.kept_before) / R.kept_before) + " relative";
  }
}

}  // namespace

FairingResult fair(const Mesh& mesh, const std::vector<char>& fixed, const FairingOptions& options) {
  FairingOptions opts = options;
  if (opts.fidelity_displacement > 0) {
    if (opts.weights.fidelity > 0)
      throw std::invalid_argument("a fidelity weight and a fidelity displacement: give one of them");
    opts.weights.fidelity = 1;  // for validate(); set from the input's energies below
  }
  validate(mesh, fixed, opts);
  FairingResult R;
  R.mesh = mesh;
  IntegrateOptions io;
  io.tol = opts.integrate_tol;
  double t = now_seconds();
  phase(opts, "integrals_before");
  R.before = integrate_limit_surface(mesh, io);
  R.integrate_seconds += now_seconds() - t;
  if (opts.fidelity_displacement > 0) opts.weights.fidelity = fidelity_weight(mesh, fixed, opts, R.before);
  R.fidelity_weight = opts.weights.fidelity;
  if (opts.keep != Keep::None) R.kept_before = kept_value(R.before, opts.keep);

  QuadratureOptions qo = opts.quadrature;
  qo.curvature = opts.weights.uses_curvature();
  if (opts.keep == Keep::Volume) qo.order = std::max(qo.order, 5);  // P.n dA is a degree-8 polynomial per tile
  const std::vector<Vec3> X0 = mesh_points(mesh);
  std::vector<Vec3> X = X0;
  const long n_fixed = std::count_if(fixed.begin(), fixed.end(), [](char c) { return c != 0; });
  const bool scaling = opts.keep != Keep::None && opts.weights.scale_invariant() && n_fixed == 0;
  R.constraint_method = opts.keep == Keep::None ? "none" : scaling ? "scaling" : "augmented-lagrangian";
  const double t0 = now_seconds();
  int iterations = 0;
  internal::InnerResult inner;
  std::unique_ptr<FairingQuadrature> Q;
  std::unique_ptr<FairingEnergy> E;
  for (int round = 0;; ++round) {
    t = now_seconds();
    phase(opts, "quadrature");
    Q = std::make_unique<FairingQuadrature>(build_fairing_quadrature(mesh, qo));
    R.stencil_seconds += now_seconds() - t;
    R.samples = Q->n_samples();
    R.rings = Q->rings;
    R.quadrature_order = qo.order;
    R.stencil_colours = Q->stencils.build_stats().colours;
    R.stencil_probes = Q->stencils.build_stats().probes;
    E = std::make_unique<FairingEnergy>(*Q, X0, opts.weights);
    if (round == 0) R.quadrature_before = E->evaluate(X0, nullptr);
    phase(opts, "solve");
    inner = solve_constrained(*E, fixed, opts, scaling, R, X, iterations, t0);
    if (inner.status != FairingStatus::Converged && inner.status != FairingStatus::MaxIterations) break;
    // The optimiser may hide curvature between the fixed samples: compare with integrate.
    Mesh cur = mesh;
    set_points(cur, X);
    t = now_seconds();
    phase(opts, "integrals_check");
    const LimitIntegrals I = integrate_limit_surface(cur, io);
    R.integrate_seconds += now_seconds() - t;
    const EnergyTerms q = E->evaluate(X, nullptr);
    const EnergyWeights& w = opts.weights;
    const double d2 = E->diagonal() * E->diagonal();
    const double exact = w.area * I.integrals[Integrand::Area] / d2 + w.willmore * I.integrals[Integrand::H2] +
                         w.thinplate * I.integrals[Integrand::ThinPlate] + w.fidelity * q.fidelity;
    // Against a floor tied to the surface's size: an energy that reached (near) zero (a plane's
    // Willmore) leaves a difference of rounding size, not a mismatch.
    R.quadrature_mismatch = std::abs(q.total - exact) / std::max(std::abs(exact), absolute_energy_floor(opts));
    if (R.quadrature_mismatch <= opts.quadrature_check) break;
    if (round == 2 || iterations >= opts.max_iterations) {
      inner.status = FairingStatus::QuadratureMismatch;
      char text[240];
      std::snprintf(text, sizeof text,
                    "the fixed quadrature (order %d) gives the objective %.10g, integrate %.10g: %.2e relative after "
                    "%d rebuild(s), above the check %.2g",
                    qo.order, q.total, exact, R.quadrature_mismatch, round, opts.quadrature_check);
      inner.message = text;
      break;
    }
    qo.order += 2;
    qo.ring_tol /= 100;
    ++R.quadrature_rebuilds;
  }
  R.solve_seconds = now_seconds() - t0;
  R.iterations = iterations;
  R.status = inner.status;
  R.message = inner.message;
  R.estimated_remaining = inner.remaining;

  if (scaling) restore_by_scaling(mesh, opts, R.kept_before, X);
  for (size_t v = 0; v < X.size(); ++v)
    if (fixed[v]) X[v] = X0[v];  // bit-identical (they never move; this makes it explicit)
  set_points(R.mesh, X);
  R.quadrature_after = E->evaluate(X, &R.gradient);
  if (R.status != FairingStatus::Interrupted) {  // an interrupted run ends now, unmeasured
    t = now_seconds();
    phase(opts, "integrals_after");
    R.after = integrate_limit_surface(R.mesh, io);
    R.integrate_seconds += now_seconds() - t;
    R.after_measured = true;
  }
  check_kept(opts, R);
  if (R.message.empty()) R.message = status_name(R.status);
  return R;
}

}  // namespace subdiv::optimize
