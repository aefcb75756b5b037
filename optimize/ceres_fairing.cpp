// One fairing solve with Ceres: the least-squares form (one residual block per face, the
// face's support vertices as parameter blocks, fixed ones held constant) for the trust-region
// solvers, the energy and its gradient over the free coordinates for the line-search ones.
#include "optimize/internal/ceres_fairing.h"

#include "optimize/energy_density.h"

#include <ceres/ceres.h>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <memory>

namespace subdiv::optimize::internal {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

namespace {

DensityWeights sample_weights(const FairingEnergy& E, int s) {
  const EnergyWeights& w = E.weights();
  const FairingQuadrature& Q = E.quadrature();
  DensityWeights dw;
  dw.area = w.area / (E.diagonal() * E.diagonal()) * Q.w_area[s];
  dw.willmore = w.willmore * Q.w_curv[s];
  dw.thinplate = w.thinplate * Q.w_curv[s];
  return dw;
}

// Residuals of the samples of one face.
class FaceCost : public ceres::CostFunction {
 public:
  FaceCost(const FairingEnergy& E, int face, std::vector<int> samples)
      : E_(E), face_(face), samples_(std::move(samples)) {
    DensityWeights probe;
    probe.area = E.weights().area, probe.willmore = E.weights().willmore, probe.thinplate = E.weights().thinplate;
    rc_ = residual_count(probe);
    set_num_residuals(static_cast<int>(samples_.size()) * rc_);
    const int m = E.quadrature().stencils.support_size(face);
    for (int j = 0; j < m; ++j) mutable_parameter_block_sizes()->push_back(3);
  }

  bool Evaluate(double const* const* params, double* out, double** jacobians) const override {
    const LimitStencilTable& T = E_.quadrature().stencils;
    const int m = T.support_size(face_);
    std::vector<Vec3> pts(m);
    for (int j = 0; j < m; ++j) pts[j] = Vec3(params[j][0], params[j][1], params[j][2]);
    PointJet jac[7];
    const int rows = num_residuals();
    if (jacobians)
      for (int j = 0; j < m; ++j)
        if (jacobians[j]) std::fill(jacobians[j], jacobians[j] + 3 * rows, 0.0);
    for (size_t i = 0; i < samples_.size(); ++i) {
      const int s = samples_[i];
      PointJet d;
      d.fill(Vec3(0, 0, 0));
      const long b = T.begin(s);
      for (int j = 0; j < m; ++j) {
        const StencilWeights& w = T.weight(b + j);
        for (int c = 0; c < kStencilParts; ++c) d[c] += w[c] * pts[j];
      }
      bool degenerate = false;
      double* r = out + i * rc_;
      optimize::residuals(d, sample_weights(E_, s), r, jacobians ? jac : nullptr, &degenerate);
      for (int k = 0; k < rc_; ++k)
        if (!std::isfinite(r[k])) return false;
      if (!jacobians) continue;
      for (int j = 0; j < m; ++j) {
        if (!jacobians[j]) continue;
        const StencilWeights& w = T.weight(b + j);
        for (int k = 0; k < rc_; ++k) {
          Vec3 g(0, 0, 0);
          for (int c = 0; c < kStencilParts; ++c) g += w[c] * jac[k][c];
          double* row = jacobians[j] + 3 * (i * rc_ + k);
          row[0] = g[0], row[1] = g[1], row[2] = g[2];
        }
      }
    }
    return true;
  }

 private:
  const FairingEnergy& E_;
  int face_;
  std::vector<int> samples_;
  int rc_ = 0;
};

// sqrt(w_fidelity) / d (X - X0) for one vertex.
class FidelityCost : public ceres::SizedCostFunction<3, 3> {
 public:
  FidelityCost(double scale, const Vec3& x0) : scale_(scale), x0_(x0) {}
  bool Evaluate(double const* const* p, double* r, double** jac) const override {
    for (int i = 0; i < 3; ++i) r[i] = scale_ * (p[0][i] - x0_[i]);
    if (jac && jac[0])
      for (int i = 0; i < 9; ++i) jac[0][i] = (i % 4 == 0) ? scale_ : 0.0;
    return true;
  }

 private:
  double scale_;
  Vec3 x0_;
};

// sqrt(rho/2) (c + lambda/rho) over every free vertex (a dense row).
class PenaltyCost : public ceres::CostFunction {
 public:
  PenaltyCost(const FairingEnergy& E, const Penalty& P, const std::vector<Vec3>& X, std::vector<int> free)
      : E_(E), P_(P), X_(X), free_(std::move(free)) {
    set_num_residuals(1);
    for (size_t j = 0; j < free_.size(); ++j) mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* params, double* r, double** jac) const override {
    std::vector<Vec3> X = X_;
    for (size_t j = 0; j < free_.size(); ++j) X[free_[j]] = Vec3(params[j][0], params[j][1], params[j][2]);
    std::vector<Vec3> g;
    const EnergyTerms t = E_.evaluate(X, nullptr, P_.kept, jac ? &g : nullptr);
    const double M = P_.kept == FairingEnergy::Kept::Volume ? t.volume : t.area;
    const double c = (M - P_.target) / P_.target, sr = std::sqrt(P_.rho / 2);
    r[0] = sr * (c + P_.lambda / P_.rho);
    if (!std::isfinite(r[0])) return false;
    if (jac)
      for (size_t j = 0; j < free_.size(); ++j)
        if (jac[j])
          for (int i = 0; i < 3; ++i) jac[j][i] = sr / P_.target * g[free_[j]][i];
    return true;
  }

 private:
  const FairingEnergy& E_;
  const Penalty& P_;
  const std::vector<Vec3>& X_;
  std::vector<int> free_;
};

// The terms at the last point the line-search solvers evaluated (usually the accepted one):
// the monitor reuses them instead of evaluating the energy once more.
struct TermsCache {
  std::vector<Vec3> X;
  EnergyTerms terms;
  bool valid = false;
};

// E + penalty over the free coordinates, for the line-search solvers.
class GradientFunction : public ceres::FirstOrderFunction {
 public:
  GradientFunction(const FairingEnergy& E, const Penalty& P, const std::vector<Vec3>& X, std::vector<int> free,
                   TermsCache* cache, const std::atomic<bool>* stop)
      : E_(E), P_(P), X_(X), free_(std::move(free)), cache_(cache), stop_(stop) {}
  int NumParameters() const override { return 3 * static_cast<int>(free_.size()); }
  bool Evaluate(const double* y, double* cost, double* gradient) const override {
    // A stop request fails every evaluation at once, so that a line search in progress (many
    // evaluations, seconds each in a sanitizer build) ends within one evaluation, not one iteration.
    if (stop_ && stop_->load()) return false;
    scratch_ = X_;
    for (size_t j = 0; j < free_.size(); ++j) scratch_[free_[j]] = Vec3(y[3 * j], y[3 * j + 1], y[3 * j + 2]);
    const bool pen = P_.kept != FairingEnergy::Kept::None;
    const EnergyTerms t = E_.evaluate(scratch_, gradient ? &g_ : nullptr, P_.kept, gradient && pen ? &gk_ : nullptr);
    if (cache_) cache_->X = scratch_, cache_->terms = t, cache_->valid = true;
    double c = 0;
    if (pen) c = ((P_.kept == FairingEnergy::Kept::Volume ? t.volume : t.area) - P_.target) / P_.target;
    *cost = t.total + (pen ? P_.lambda * c + 0.5 * P_.rho * c * c : 0.0);
    if (!std::isfinite(*cost)) return false;
    if (gradient) {
      const double kc = pen ? (P_.lambda + P_.rho * c) / P_.target : 0.0;
      for (size_t j = 0; j < free_.size(); ++j) {
        Vec3 g = g_[free_[j]];
        if (pen) g += kc * gk_[free_[j]];
        for (int i = 0; i < 3; ++i) gradient[3 * j + i] = g[i];
      }
    }
    return true;
  }

 private:
  const FairingEnergy& E_;
  const Penalty& P_;
  const std::vector<Vec3>& X_;
  std::vector<int> free_;
  TermsCache* cache_;
  const std::atomic<bool>* stop_;
  mutable std::vector<Vec3> scratch_, g_, gk_;
};

// Progress, frames, the stop flag and the fold check, once per accepted iterate.
class Monitor : public ceres::IterationCallback {
 public:
  Monitor(const FairingEnergy& E, const FairingOptions& o, std::vector<Vec3>& X, const double* y,
          const std::vector<int>& free, int iteration0, int outer, double t0, std::vector<IterationInfo>& history,
          const TermsCache* cache = nullptr)
      : E_(E),
        o_(o),
        X_(X),
        y_(y),
        free_(free),
        it0_(iteration0),
        outer_(outer),
        t0_(t0),
        history_(history),
        best_(X),
        cache_(cache),
        floor_(absolute_energy_floor(o)) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (y_)
      for (size_t j = 0; j < free_.size(); ++j) X_[free_[j]] = Vec3(y_[3 * j], y_[3 * j + 1], y_[3 * j + 2]);
    IterationInfo info;
    info.iteration = it0_ + s.iteration;
    info.outer = outer_;
    info.terms = cache_ && cache_->valid && cache_->X == X_ ? cache_->terms : E_.evaluate(X_, nullptr);
    info.gradient_norm = s.gradient_norm;
    info.step_norm = s.step_norm;
    info.elapsed = now_seconds() - t0_;
    last_iteration = s.iteration;
    const bool finite = std::isfinite(info.terms.total);
    if (!finite) {
      status = FairingStatus::NonFinite;
      message = "the energy became " + std::string(std::isnan(info.terms.total) ? "NaN" : "infinite") +
                " at iteration " + std::to_string(info.iteration);
      return ceres::SOLVER_ABORT;
    }
    if (info.terms.min_area_ratio < o_.fold_ratio) {
      status = FairingStatus::Degenerate;
      message = "a patch folded to zero area at iteration " + std::to_string(info.iteration) + " (face " +
                std::to_string(info.terms.min_area_face) + ": area element " +
                std::to_string(info.terms.min_area_ratio) + " of its input value)";
      return ceres::SOLVER_ABORT;
    }
    const bool step = s.iteration > 0 && s.step_is_successful;
    if (step) info.relative_change = std::abs(s.cost_change) / std::max(std::abs(s.cost + s.cost_change), floor_);
    history_.push_back(info);
    best_ = X_;
    if (o_.on_iteration) o_.on_iteration(info);
    if (o_.on_iterate) o_.on_iterate(info.iteration, X_);
    if (o_.stop && o_.stop->load()) {
      status = FairingStatus::Interrupted;
      message = "interrupted at iteration " + std::to_string(info.iteration);
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    gradient = s.gradient_max_norm * E_.diagonal();
    if (step) relative_change = info.relative_change, changes.push_back(info.relative_change);
    return stopping(s.iteration, step) ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

  // The stopping rule of FairingOptions (tol, gtol): true to stop, `converged` and `message` say why.
  bool stopping(int iteration, bool step) {
    char text[200];
    if (gradient <= o_.gtol) {
      std::snprintf(text, sizeof text, "gradient norm %.2e (|dE/dX| times the diagonal) at most --gtol %.2g", gradient,
                    o_.gtol);
      return stop_converged(text);
    }
    if (!step) return false;
    // Once a step changes the energy by at most tol, the run goes on (at most 100 iterations) only
    // while the gradient keeps halving within 10.
    if (quiet_since < 0 && relative_change > o_.tol) return false;
    if (quiet_since < 0)
      quiet_since = iteration, quiet_change = relative_change, best_gradient = gradient, improved = iteration;
    if (gradient < 0.5 * best_gradient) best_gradient = gradient, improved = iteration;
    if (iteration - improved < 10 && iteration - quiet_since < 100) return false;
    std::snprintf(text, sizeof text,
                  "relative energy change %.2e at iteration %d at most --tol %.2g, then the gradient norm stalled "
                  "at %.2e (--gtol %.2g)",
                  quiet_change, quiet_since, o_.tol, gradient, o_.gtol);
    return stop_converged(text);
  }
  bool stop_converged(const char* why) {
    converged = true;
    message = why;
    return true;
  }
  // Where the last step left the criteria ("how close" when the iteration limit stops the run).
  std::string closeness() const {
    char text[200];
    std::snprintf(text, sizeof text, "relative energy change %.2e (--tol %.2g), gradient norm %.2e (--gtol %.2g)",
                  relative_change, o_.tol, gradient, o_.gtol);
    return text;
  }
  // How far the energy still is above its limit (relative), from the rate r at which the last
  // (up to 10) steps' changes shrink: the geometric tail c r / (1 - r); NaN when they do not shrink.
  double remaining() const {
    const size_t n = changes.size();
    if (n < 5 || !(changes.back() > 0)) return NAN;
    const size_t k = std::min<size_t>(10, n - 1);
    if (!(changes[n - 1 - k] > 0)) return NAN;
    const double r = std::pow(changes.back() / changes[n - 1 - k], 1.0 / static_cast<double>(k));
    return r < 1 ? changes.back() * r / (1 - r) : NAN;
  }

  FairingStatus status = FairingStatus::Converged;
  std::string message;
  int last_iteration = 0;
  bool converged = false;  // the stopping rule ended the solve
  double gradient = INFINITY, relative_change = INFINITY;
  int quiet_since = -1;  // the first iteration whose step changed the energy by at most tol
  double quiet_change = 0, best_gradient = INFINITY;
  std::vector<double> changes;  // relative energy change of every step
  int improved = 0;
  const std::vector<Vec3>& best() const { return best_; }

 private:
  const FairingEnergy& E_;
  const FairingOptions& o_;
  std::vector<Vec3>& X_;
  const double* y_;
  const std::vector<int>& free_;
  int it0_, outer_;
  double t0_;
  std::vector<IterationInfo>& history_;
  std::vector<Vec3> best_;
  const TermsCache* cache_;
  double floor_;
};

FairingStatus status_of(ceres::TerminationType t) {
  switch (t) {
    case ceres::CONVERGENCE:
      return FairingStatus::Converged;
    case ceres::NO_CONVERGENCE:
      return FairingStatus::MaxIterations;
    case ceres::USER_SUCCESS:
      return FairingStatus::Interrupted;
    default:
      return FairingStatus::Failed;
  }
}

// Gauss-Newton steps accepted by the gradient norm, not the cost: near a flat optimum the
// cost stops resolving the remaining error (area changes like z^2, below the cost's ulp for
// z < 1e-8) while the gradient (like z) still does. Gauss-Newton on the area residuals
// N / sqrt(J) overestimates the normal curvature twice at a flat optimum, so each step halves
// the error: at most 10 steps, each kept only when the gradient's max norm falls by 10%.
int polish(ceres::Problem& problem, std::vector<Vec3>& X, const std::vector<int>& free) {
  if (free.empty() || free.size() > 20000) return 0;
  std::vector<double*> blocks;
  for (int v : free)
    if (problem.HasParameterBlock(X[v].data())) blocks.push_back(X[v].data());
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = blocks;
  auto evaluate = [&](double& cost, std::vector<double>& g, ceres::CRSMatrix* J) {
    return problem.Evaluate(eo, &cost, nullptr, &g, J);
  };
  int accepted = 0;
  for (int step = 0; step < 10; ++step) {
    double cost = 0;
    std::vector<double> g;
    ceres::CRSMatrix J;
    if (!evaluate(cost, g, &J)) break;
    const int n = J.num_cols;
    std::vector<Eigen::Triplet<double>> t;
    for (int r = 0; r < J.num_rows; ++r)
      for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) t.emplace_back(r, J.cols[k], J.values[k]);
    Eigen::SparseMatrix<double> A(J.num_rows, n);
    A.setFromTriplets(t.begin(), t.end());
    Eigen::SparseMatrix<double> H = A.transpose() * A;
    double dmax = 0;
    for (int i = 0; i < n; ++i) dmax = std::max(dmax, H.coeff(i, i));
    for (int i = 0; i < n; ++i) H.coeffRef(i, i) += 1e-12 * dmax;  // null directions (tangential)
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(H);
    if (ldlt.info() != Eigen::Success) break;
    const Eigen::VectorXd gv = Eigen::Map<const Eigen::VectorXd>(g.data(), n);
    const Eigen::VectorXd dx = ldlt.solve(-gv);
    std::vector<Vec3> saved = X;
    for (size_t b = 0; b < blocks.size(); ++b)
      for (int i = 0; i < 3; ++i) blocks[b][i] += dx[3 * b + i];
    double cost1 = 0;
    std::vector<double> g1;
    const bool ok = evaluate(cost1, g1, nullptr);
    double n0 = 0, n1 = 0;
    for (int i = 0; i < n; ++i) n0 = std::max(n0, std::abs(g[i]));
    for (size_t i = 0; ok && i < g1.size(); ++i) n1 = std::max(n1, std::abs(g1[i]));
    if (std::getenv("SUBDIV_DEBUG_POLISH"))
      std::fprintf(stderr, "polish %d: |g| %g -> %g, cost %.17g -> %.17g\n", step, n0, n1, cost, cost1);
    if (!ok || !(n1 < 0.9 * n0) || cost1 > cost * (1 + 1e-12)) {
      X = saved;
      break;
    }
    ++accepted;
  }
  return accepted;
}

// The least-squares form of E (+ penalty) over X's free points: one block per face (its samples),
// one per free vertex for fidelity, one dense row for the penalty (which reads `base`).
void add_residual_blocks(ceres::Problem& problem, const FairingEnergy& E, const std::vector<char>& fixed,
                         const Penalty& penalty, std::vector<Vec3>& X, const std::vector<int>& free,
                         const std::vector<Vec3>& base) {
  const LimitStencilTable& T = E.quadrature().stencils;
  std::vector<std::vector<int>> face_samples;
  {
    int n_faces = 0;
    for (int s = 0; s < T.n_samples(); ++s) n_faces = std::max(n_faces, T.sample(s).face + 1);
    face_samples.resize(n_faces);
    for (int s = 0; s < T.n_samples(); ++s) face_samples[T.sample(s).face].push_back(s);
  }
  const bool has_surface_terms = E.weights().area > 0 || E.weights().uses_curvature();
  if (has_surface_terms)
    for (size_t f = 0; f < face_samples.size(); ++f) {
      if (face_samples[f].empty()) continue;
      const int* sup = T.support(static_cast<int>(f));
      std::vector<double*> blocks;
      for (int j = 0; j < T.support_size(static_cast<int>(f)); ++j) blocks.push_back(X[sup[j]].data());
      problem.AddResidualBlock(new FaceCost(E, static_cast<int>(f), face_samples[f]), nullptr, blocks);
    }
  if (E.weights().fidelity > 0) {
    const double scale = std::sqrt(E.weights().fidelity) / E.diagonal();
    for (int v : free) problem.AddResidualBlock(new FidelityCost(scale, E.reference()[v]), nullptr, X[v].data());
  }
  if (penalty.kept != FairingEnergy::Kept::None) {
    std::vector<double*> blocks;
    for (int v : free) blocks.push_back(X[v].data());
    problem.AddResidualBlock(new PenaltyCost(E, penalty, base, free), nullptr, blocks);
  }
  for (size_t v = 0; v < X.size(); ++v)
    if (fixed[v] && problem.HasParameterBlock(X[v].data())) problem.SetParameterBlockConstant(X[v].data());
}

// The result of either Ceres solver: the best accepted iterate, and the monitor's verdict
// (fold, NaN, interrupt) before Ceres' own.
template <class Summary>
void finish(const Monitor& monitor, const Summary& summary, const FairingOptions& opts, std::vector<Vec3>& X,
            InnerResult& out) {
  out.iterations = monitor.last_iteration;
  out.report = summary.BriefReport();
  X = monitor.best();
  out.status = monitor.status != FairingStatus::Converged ? monitor.status : status_of(summary.termination_type);
  out.message = !monitor.message.empty() ? monitor.message : summary.message;
  if (monitor.status == FairingStatus::Converged && opts.stop && opts.stop->load()) {  // stopped mid line search
    out.status = FairingStatus::Interrupted;
    out.message = "interrupted after iteration " + std::to_string(out.iterations);
    return;
  }
  if (monitor.converged) {
    out.status = FairingStatus::Converged;
  } else if (out.status == FairingStatus::Failed && monitor.quiet_since >= 0) {
    // The line search can go no further once the energy no longer changes: the energy criterion holds.
    out.status = FairingStatus::Converged;
    out.message = "energy change at most --tol; " + monitor.closeness() + "; the line search found no lower point";
  } else if (out.status == FairingStatus::MaxIterations && monitor.quiet_since >= 0) {
    // The energy criterion held; the gradient phase after it is a refinement the limit may cut.
    out.status = FairingStatus::Converged;
    out.message = "relative energy change at most --tol from iteration " + std::to_string(monitor.quiet_since) +
                  ", the gradient still falling at the iteration limit: " + monitor.closeness();
  } else if (out.status == FairingStatus::MaxIterations) {
    out.message = "iteration limit reached: " + monitor.closeness();
    out.remaining = monitor.remaining();
    if (std::isfinite(out.remaining)) {
      char text[160];
      std::snprintf(text, sizeof text, "; the energy is about %.1e relative above its limit (the last steps' rate)",
                    out.remaining);
      out.message += text;
    }
  } else if (out.status == FairingStatus::Converged && monitor.message.empty()) {
    // Ceres' own criteria (function and gradient tolerances are 0 here): the step, or no change at all.
    const bool step = summary.message.rfind("Parameter tolerance", 0) == 0;
    out.message = std::string(step ? "the step fell below the step criterion (the solver no longer moves)"
                                   : "the energy no longer changes") +
                  ": " + monitor.closeness();
  }
}

}  // namespace

InnerResult solve_inner(const FairingEnergy& E, const std::vector<char>& fixed, const Penalty& penalty,
                        const FairingOptions& opts, std::vector<Vec3>& X, int iteration0, int outer, double t0,
                        std::vector<IterationInfo>& history) {
  std::vector<int> free;
  for (size_t v = 0; v < X.size(); ++v)
    if (!fixed[v]) free.push_back(static_cast<int>(v));
  InnerResult out;
  if (opts.solver == Solver::LBFGS || opts.solver == Solver::NonlinearCG) {
    std::vector<double> y(3 * free.size());
    for (size_t j = 0; j < free.size(); ++j)
      for (int i = 0; i < 3; ++i) y[3 * j + i] = X[free[j]][i];
    const std::vector<Vec3> base = X;
    TermsCache cache;
    ceres::GradientProblem problem(new GradientFunction(E, penalty, base, free, &cache, opts.stop));
    Monitor monitor(E, opts, X, y.data(), free, iteration0, outer, t0, history, &cache);
    ceres::GradientProblemSolver::Options o;
    o.line_search_direction_type = opts.solver == Solver::LBFGS ? ceres::LBFGS : ceres::NONLINEAR_CONJUGATE_GRADIENT;
    if (opts.solver == Solver::NonlinearCG) o.nonlinear_conjugate_gradient_type = ceres::POLAK_RIBIERE;
    o.line_search_type = ceres::WOLFE;
    o.max_num_iterations = opts.max_iterations;
    o.function_tolerance = 0;  // the monitor's rule (tol with the gradient, FairingOptions)
    o.gradient_tolerance = 0;
    o.parameter_tolerance = opts.xtol;
    o.logging_type = ceres::SILENT;
    o.update_state_every_iteration = true;
    o.callbacks.push_back(&monitor);
    ceres::GradientProblemSolver::Summary summary;
    ceres::Solve(o, problem, y.data(), &summary);
    finish(monitor, summary, opts, X, out);
    // The line search stops where the energy no longer resolves the remaining error (a quadratic
    // minimum: E - E* ~ |x - x*|^2 below the energy's ulp): Gauss-Newton steps accepted by the
    // gradient go on to --gtol. Only within four decades of it: each step assembles and factors
    // the whole Jacobian (seconds on a cage of 50k samples) for digits a fairing far from
    // --gtol does not need.
    if (out.status == FairingStatus::Converged && monitor.gradient > opts.gtol && monitor.gradient <= 1e4 * opts.gtol) {
      ceres::Problem::Options po;
      po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
      ceres::Problem residuals(po);
      add_residual_blocks(residuals, E, fixed, penalty, X, free, base);
      const int steps = polish(residuals, X, free);
      if (steps > 0) {
        std::vector<Vec3> g;
        E.evaluate(X, &g);
        double gmax = 0;
        for (int v : free)
          for (int i = 0; i < 3; ++i) gmax = std::max(gmax, std::abs(g[v][i]));
        char text[120];
        std::snprintf(text, sizeof text, "; then %d Gauss-Newton step(s) to the gradient norm %.2e", steps,
                      gmax * E.diagonal());
        out.report += " + " + std::to_string(steps) + " Gauss-Newton polish step(s)";
        if (penalty.kept == FairingEnergy::Kept::None) out.message += text;  // the penalty's gradient is not in g
      }
    }
    return out;
  }
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  const std::vector<Vec3> base = X;
  add_residual_blocks(problem, E, fixed, penalty, X, free, base);
  Monitor monitor(E, opts, X, nullptr, free, iteration0, outer, t0, history);
  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = opts.solver == Solver::Dogleg ? ceres::DOGLEG : ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  o.num_threads = opts.threads;
  o.max_num_iterations = opts.max_iterations;
  o.function_tolerance = 0;  // the monitor's rule (tol with the gradient, FairingOptions)
  o.gradient_tolerance = 0;
  o.parameter_tolerance = opts.xtol;
  o.logging_type = ceres::SILENT;
  o.update_state_every_iteration = true;
  o.callbacks.push_back(&monitor);
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  finish(monitor, summary, opts, X, out);
  if (out.status == FairingStatus::Converged) {
    const int steps = polish(problem, X, free);
    if (steps > 0) out.report += " + " + std::to_string(steps) + " Gauss-Newton polish step(s)";
  }
  return out;
}

}  // namespace subdiv::optimize::internal
