#include "subdiv/integrals/integrate.h"

#include <atomic>
#include <cstdio>

#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/eval/internal/sector_eigen.h"
#include "subdiv/eval/internal/stam_eigen.h"
#include "subdiv/integrals/internal/series_tail.h"
#include "subdiv/refine/topology.h"

#include <Eigen/Eigenvalues>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace subdiv {

QuadratureRule gauss_legendre(int n) {
  if (n < 1) throw std::invalid_argument("gauss_legendre: order must be >= 1");
  // Golub-Welsch: the nodes are the eigenvalues of the symmetric Jacobi matrix of the
  // Legendre recurrence; each is then polished by Newton on P_n, and the weight taken as
  // 2 / ((1 - x^2) P_n'(x)^2), which is more accurate than the eigenvector formula.
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(n, n);
  for (int k = 1; k < n; ++k) J(k, k - 1) = J(k - 1, k) = k / std::sqrt(4.0 * k * k - 1.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(J, Eigen::EigenvaluesOnly);
  QuadratureRule rule;
  for (int i = 0; i < n; ++i) {
    double x = es.eigenvalues()(i), dp = 1;
    for (int it = 0; it < 3; ++it) {
      double p0 = 1, p1 = x;  // P_0, P_1
      for (int k = 2; k <= n; ++k) {
        double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (x * p1 - p0) / (x * x - 1);  // P_n'(x)
      x -= p1 / dp;
    }
    rule.nodes.push_back(0.5 * (x + 1));
    rule.weights.push_back(1.0 / ((1 - x * x) * dp * dp));  // 2/(...) halved for [0,1]
  }
  return rule;
}

const char* integrand_name(Integrand i) {
  switch (i) {
    case Integrand::Area:
      return "area";
    case Integrand::Volume:
      return "volume";
    case Integrand::K:
      return "K";
    case Integrand::H:
      return "H";
    case Integrand::H2:
      return "H2";
    case Integrand::ThinPlate:
      return "k1^2+k2^2";
  }
  return "?";
}

std::string patch_issue_text(unsigned char issue) {
  std::string s;
  auto add = [&](const char* w) { s += (s.empty() ? "" : ", ") + std::string(w); };
  if (issue & kIssueNotFinite) add("an integrand is not finite");
  if (issue & kIssueOrderLimit) add("Gauss orders disagree at the order and split limits");
  if (issue & kIssueRingLimit) add("EV rings above the tolerance at the ring depth limit");
  if (issue & kIssueDiverging) add("EV rings that do not shrink (the integral diverges at the vertex)");
  if (issue & kIssueBudget) add("the evaluation budget (--max-evaluations) was reached");
  return s;
}

namespace {

constexpr int kOrders[] = {4, 6, 8, 12, 16, 20, 24, 32};

// Absolute resolution of patch parameters near an EV: a few ulps of numbers in [1, 4)
// (n-gon sub-faces map to face coordinates up to about 3, at half scale).
constexpr double kParamResolution = 16 * std::numeric_limits<double>::epsilon();

struct Accum {
  IntegralValues value{}, error{};
  long evaluations = 0;
  int deepest_ring = 0;
  bool converged = true;
  unsigned char issue = 0;                            // PatchIssue bits
  std::array<bool, kIntegrandCount> unresolved{};     // orders still disagree at the limits
  void add(const IntegralValues& v, const IntegralValues& e) {
    for (int i = 0; i < kIntegrandCount; ++i) value[i] += v[i], error[i] += e[i];
  }
};

// Integrands times the area element |Du x Dv| of the patch parameter, at one point.
IntegralValues integrands(const LimitPoint& lp) {
  const Differential d = differential(lp);
  // |du x dv| * 4^depth, with du, dv scaled by a power of two first (no under/overflow).
  const double m1 = std::max({std::abs(lp.du[0]), std::abs(lp.du[1]), std::abs(lp.du[2]), std::abs(lp.dv[0]),
                              std::abs(lp.dv[1]), std::abs(lp.dv[2])});
  IntegralValues f{};
  if (!(m1 > 0) || d.degenerate || d.undefined_at_ev) return f;  // measure zero
  const int e1 = std::ilogb(m1);
  const Vec3 a = lp.du * std::ldexp(1.0, -e1), b = lp.dv * std::ldexp(1.0, -e1);
  const double jac = std::ldexp(OpenMesh::cross(a, b).norm(), 2 * (e1 + lp.depth));
  f[static_cast<int>(Integrand::Area)] = jac;
  f[static_cast<int>(Integrand::Volume)] = OpenMesh::dot(lp.P, d.normal) * jac / 3;
  f[static_cast<int>(Integrand::K)] = d.K * jac;
  f[static_cast<int>(Integrand::H)] = d.H * jac;
  f[static_cast<int>(Integrand::H2)] = d.H * d.H * jac;
  f[static_cast<int>(Integrand::ThinPlate)] = (d.k1 * d.k1 + d.k2 * d.k2) * jac;
  return f;
}

IntegralValues scaled(const IntegralValues& v, double f) {
  IntegralValues out;
  for (int i = 0; i < kIntegrandCount; ++i) out[i] = v[i] * f;
  return out;
}

// Where a square's coordinates are measured: patch (u, v) (corner < 0), or offsets from patch
// corner `corner` (PatchSurface::near_corner), `exact` if those keep full precision.
struct Frame {
  int corner = -1;
  bool exact = false;
  int depth = 0;  // the patch's structure depth (PatchSurface::structure_depth)
};

// Whether the square [x0, x0+s] x [y0, y0+s] in a frame's coordinates (offsets from a corner
// are mirrored for corners 1-3: quad_corner_uv) is not yet one sub-patch (PatchSurface::must_split,
// which takes the square's lower-left corner in patch coordinates).
bool must_split(const PatchSurface& surface, int patch, const Frame& f, double x0, double y0, double s) {
  if (!surface.must_split) return false;
  double ua, va, ub, vb;
  quad_corner_uv(f.corner, x0, y0, ua, va);
  quad_corner_uv(f.corner, x0 + s, y0 + s, ub, vb);
  return surface.must_split(patch, std::min(ua, ub), std::min(va, vb), s);
}

class PatchIntegrator {
 public:
  PatchIntegrator(const PatchSurface& s, const IntegrateOptions& o, const std::vector<QuadratureRule>& rules)
      : surface_(s), opts_(o), rules_(rules) {}

  LimitPoint point(int patch, double u, double v, const Frame& f) const {
    return f.corner < 0 ? surface_.evaluate(patch, u, v) : surface_.near_corner(patch, f.corner, u, v);
  }

  // Tensor Gauss rule on [u0, u0+s] x [v0, v0+s]; `absval` receives int |f|.
  IntegralValues quad(int patch, double u0, double v0, double s, const QuadratureRule& r, IntegralValues& absval,
                      Accum& acc, const Frame& frame) const {
    IntegralValues sum{};
    absval = {};
    const size_t n = r.nodes.size();
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = 0; j < n; ++j) {
        const double w = r.weights[i] * r.weights[j] * s * s;
        IntegralValues f = integrands(point(patch, u0 + s * r.nodes[i], v0 + s * r.nodes[j], frame));
        for (int k = 0; k < kIntegrandCount; ++k) sum[k] += w * f[k], absval[k] += w * std::abs(f[k]);
      }
    }
    acc.evaluations += static_cast<long>(n * n);
    spent_.fetch_add(static_cast<long>(n * n), std::memory_order_relaxed);
    return sum;
  }

  // p-adaptive, then h-adaptive integration of a square with no EV on it. A `frame` with a
  // corner: the square is a ring tile (or part of one) next to an EV; see kParamResolution.
  void regular_square(int patch, double u0, double v0, double s, const IntegralValues& budget, int split, Accum& acc,
                      const Frame& frame = {}) const {
    // Parameter rounding: the quadrature nodes are only placed to within kParamResolution
    // (absolute, in patch coordinates), i.e. to a relative kParamResolution / s of the
    // square, and the integrand is off by about that much relative to int |f|. Near an EV
    // at a patch corner other than (0,0) (or an n-gon centre, at face coordinates 0.5,
    // 1, 1.5, ...) the nodes are 1 - delta, and deep rings have s ~ 1e-7: the orders then
    // disagree by ~1e-9 relative however often the square is split. Such differences are
    // rounding, not quadrature error: accept them (and count them in the error). Not where
    // the surface keeps offsets from the corner exact (faces evaluated by local iteration).
    const double noise = frame.corner >= 0 && !frame.exact ? kParamResolution / s : 0.0;
    if (spent_.load(std::memory_order_relaxed) > opts_.max_evaluations) {  // stated budget: stop refining
      IntegralValues absval, v = quad(patch, u0, v0, s, rules_[0], absval, acc, frame);
      acc.add(v, absval);
      acc.converged = false;
      acc.issue |= kIssueBudget;
      return;
    }
    if (split < 60 && must_split(surface_, patch, frame, u0, v0, s)) {
      const double h = s / 2;
      const IntegralValues child = scaled(budget, 0.25);
      for (int q = 0; q < 4; ++q)
        regular_square(patch, u0 + h * (q & 1), v0 + h * (q >> 1), h, child, split + 1, acc, frame);
      return;
    }
    IntegralValues absval, prev = quad(patch, u0, v0, s, rules_[0], absval, acc, frame);
    for (size_t k = 1; k < rules_.size(); ++k) {
      IntegralValues cur = quad(patch, u0, v0, s, rules_[k], absval, acc, frame), err;
      bool finite = true;
      for (double x : cur) finite = finite && std::isfinite(x);
      if (!finite) {  // non-integrable or broken input: refining would not help
        acc.add(cur, cur);
        acc.converged = false;
        acc.issue |= kIssueNotFinite;
        return;
      }
      bool ok = true;
      std::array<bool, kIntegrandCount> within{};
      for (int i = 0; i < kIntegrandCount; ++i) {
        err[i] = std::abs(cur[i] - prev[i]);
        // Rounding floor: differences at the level of eps * int |f| are noise.
        within[i] = err[i] <= std::max({budget[i], 1e-14 * absval[i], noise * absval[i]});
        ok = ok && within[i];
      }
      if (ok) {
        acc.add(cur, err);
        return;
      }
      // Ring tiles of iterated faces split at most once: they are alike from ring to ring, and
      // what the largest order does not resolve in one is the rounding of curvature next to the
      // vertex (its normal part shrinks like (mu / lambda)^n), which splitting cannot remove.
      // Semi-sharp tags: the square is one polynomial sub-patch only from level `depth` on
      // (squares split on the same dyadic grid as the sub-patches), so splitting goes at least
      // that deep (ring tiles one level more, other squares max_split more).
      const int level = -std::ilogb(s);
      const bool deep_enough = frame.depth == 0 || level >= frame.depth + (frame.exact ? 1 : opts_.max_split);
      const int max_split = frame.exact ? std::min(opts_.max_split, 1) : opts_.max_split;
      if (static_cast<int>(k) + 1 == static_cast<int>(rules_.size()) && split >= max_split && deep_enough) {
        acc.add(cur, err);
        acc.converged = false;
        acc.issue |= kIssueOrderLimit;
        for (int i = 0; i < kIntegrandCount; ++i) acc.unresolved[i] = acc.unresolved[i] || !within[i];
        return;
      }
      prev = cur;
    }
    const double h = s / 2;
    const IntegralValues child = scaled(budget, 0.25);
    for (int q = 0; q < 4; ++q)
      regular_square(patch, u0 + h * (q & 1), v0 + h * (q >> 1), h, child, split + 1, acc, frame);
  }

  // The square of side s at patch corner `corner`, an EV: rings of tiles [0,2h]^2 minus [0,h]^2
  // (h = s 2^-n, in offsets from the corner) plus their tail.
  void ev_square(int patch, double s, const EvCorner& ev, int corner,
                 const IntegralValues& budget, Accum& acc) const {
    // The tiles in offsets from the corner (the square's EV corner is the patch's).
    const Frame frame{corner, surface_.near_exact && surface_.near_exact(patch),
                      surface_.structure_depth ? surface_.structure_depth(patch) : 0};
    const double lam = ev.lambda, mu = ev.mu;
    const double r0 = lam * lam, r1 = std::max(mu, r0), r2 = std::max({mu * mu / r0, mu, r0});
    IntegralValues ratio;
    for (int i = 0; i < kIntegrandCount; ++i) {
      auto which = static_cast<Integrand>(i);
      double r = which == Integrand::Area || which == Integrand::Volume ? r0 : which == Integrand::H ? r1 : r2;
      ratio[i] = std::clamp(r, 0.0, 0.9999);
    }
    // Each integrand's series stops on its own once its tail is within its budget (later rings
    // would only add the rounding noise of evaluations ever closer to the vertex).
    std::array<internal::RingSeries, kIntegrandCount> series;
    for (int i = 0; i < kIntegrandCount; ++i) series[size_t(i)].ratio = ratio[i];
    std::array<bool, kIntegrandCount> open;
    open.fill(true);
    std::array<int, kIntegrandCount> unresolved_rings{};  // consecutive rings the tiles did not resolve
    for (int n = 1; n <= opts_.max_ring_depth; ++n) {
      const double h = std::ldexp(s, -n);
      Accum ring;
      // Half the budget for the rings (ring n gets 2^-n of it), half for the tail; none for the
      // integrands already summed (they must not hold the tiles' orders back).
      IntegralValues ring_budget = scaled(budget, std::ldexp(1.0, -n - 1) / 3);
      for (int i = 0; i < kIntegrandCount; ++i)
        if (!open[size_t(i)] || unresolved_rings[size_t(i)] >= 8) ring_budget[i] = INFINITY;
      // Tiles of [0,2h]^2 minus [0,h]^2 in coordinates with the EV at the origin.
      const double tiles[3][2] = {{h, 0}, {h, h}, {0, h}};
      for (const auto& t : tiles) {
        regular_square(patch, t[0], t[1], h, ring_budget, 0, ring, frame);
      }
      acc.evaluations += ring.evaluations;
      acc.converged = acc.converged && ring.converged;
      acc.issue |= ring.issue;
      acc.deepest_ring = std::max(acc.deepest_ring, n);
      bool finite = true, any_open = false;
      for (int i = 0; i < kIntegrandCount; ++i) {
        if (!open[size_t(i)]) continue;
        acc.value[i] += ring.value[i];
        acc.error[i] += ring.error[i];
        finite = finite && std::isfinite(ring.value[i]);
      }
      if (!finite) {
        acc.converged = false;
        acc.issue |= kIssueNotFinite;
        return;
      }
      for (int i = 0; i < kIntegrandCount; ++i) {
        if (!open[size_t(i)]) continue;
        internal::RingSeries& x = series[size_t(i)];
        x.add(ring.value[i]);
        double tail = 0, tail_err = 0;
        x.tail(tail, tail_err);
        // Not before three rings past the semi-sharp decay: the rings before it do not follow
        // the vertex's eigenvalues (a cube corner of sharpness 5 is flat there, its curvature
        // arrives at ring 5).
        const bool done = n >= 3 + ev.decay_rings && tail_err <= std::max(budget[i] / 2, 1e-15 * x.total_abs);
        // Rings that stop shrinking (H^2 next to an infinitely sharp corner grows like log 1/r):
        // the integral diverges there, and more rings would only cost time.
        // 8 rings in a row that the tiles do not resolve: from then on this integrand no longer
        // holds the tiles' orders back (its differences still count in its error); abandoned
        // where they are not even within 1e-6 of the ring.
        if (unresolved_rings[size_t(i)] < 8)
          unresolved_rings[size_t(i)] = ring.unresolved[i] ? unresolved_rings[size_t(i)] + 1 : 0;
        const bool lost = unresolved_rings[size_t(i)] >= 8 && !(ring.error[i] <= 1e-6 * std::abs(ring.value[i]));
        if (!done && (x.diverging() || lost)) {
          acc.value[i] += tail;
          acc.error[i] = INFINITY;
          open[size_t(i)] = false;
          acc.converged = false;
          acc.issue |= x.diverging() ? kIssueDiverging : kIssueOrderLimit;
          continue;
        }
        if (done || n == opts_.max_ring_depth) {
          acc.value[i] += tail;
          acc.error[i] += tail_err;
          open[size_t(i)] = false;
          if (!done) acc.converged = false, acc.issue |= kIssueRingLimit;
        }
        any_open = any_open || open[size_t(i)];
      }
      if (!any_open) return;
    }
  }

  void patch(int p, const IntegralValues& budget, Accum& acc) const {
    std::array<EvCorner, 4> corners{};
    if (surface_.corners) corners = surface_.corners(p);
    bool any_ev = false;
    for (const auto& c : corners) any_ev = any_ev || c.is_ev;
    const Frame whole{-1, false, surface_.structure_depth ? surface_.structure_depth(p) : 0};
    if (!any_ev) {
      regular_square(p, 0, 0, 1, budget, 0, acc, whole);
      return;
    }
    // Quadrants, each holding at most one EV corner.
    const double quad_origin[4][2] = {{0, 0}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
    for (int c = 0; c < 4; ++c) {
      if (corners[c].is_ev)
        ev_square(p, 0.5, corners[c], c, scaled(budget, 0.25), acc);
      else
        regular_square(p, quad_origin[c][0], quad_origin[c][1], 0.5, scaled(budget, 0.25), 1, acc, whole);
    }
  }

 private:
  const PatchSurface& surface_;
  const IntegrateOptions& opts_;
  const std::vector<QuadratureRule>& rules_;
  mutable std::atomic<long> spent_{0};  // evaluations so far, all patches
};

}  // namespace

SurfaceIntegrals integrate_surface(const PatchSurface& surface, const IntegrateOptions& opts) {
  if (!(opts.tol > 0)) throw std::invalid_argument("integrate: tolerance must be > 0");
  std::vector<QuadratureRule> rules;
  for (int n : kOrders)
    if (n <= std::max(opts.max_order, kOrders[1])) rules.push_back(gauss_legendre(n));
  const int np = surface.n_patches;
  std::vector<Accum> per_patch(static_cast<size_t>(std::max(np, 0)));
  PatchIntegrator integrator(surface, opts, rules);
  // Scale of each integral, max(1, int |f| dA), from a coarse pass (order 4 per patch);
  // each patch gets an equal share of tol * scale.
  std::vector<IntegralValues> coarse(static_cast<size_t>(std::max(np, 0)));
  ProgressCounter progress(opts.progress, 1000);
  ProgressStage coarse_stage(progress, 0, 100, size_t(std::max(np, 0)));
  ProgressStage main_stage(progress, 100, 900, size_t(std::max(np, 0)));
  auto coarse_body = [&](int p) {
    Accum ignored;
    integrator.quad(p, 0, 0, 1, rules[0], coarse[p], ignored, Frame{});
    if (opts.progress) coarse_stage.item();
  };
  if (opts.parallel)
    tbb::parallel_for(0, np, coarse_body);
  else
    for (int p = 0; p < np; ++p) coarse_body(p);
  IntegralValues budget;
  for (int i = 0; i < kIntegrandCount; ++i) {
    double scale = 0;
    for (const auto& c : coarse) scale += c[i];
    budget[i] = opts.tol * std::max(1.0, scale) / std::max(np, 1);
  }
  auto body = [&](int p) {
    integrator.patch(p, budget, per_patch[p]);
    if (opts.progress) main_stage.item();
  };
  if (opts.parallel)
    tbb::parallel_for(0, np, body);
  else
    for (int p = 0; p < np; ++p) body(p);
  progress.finish();
  SurfaceIntegrals out;
  out.patch_issue.reserve(per_patch.size());
  out.patch_error.reserve(per_patch.size());
  for (const Accum& a : per_patch) {  // fixed order: deterministic sums
    out.patch_issue.push_back(a.issue);
    out.patch_error.push_back(a.error);
    for (int i = 0; i < kIntegrandCount; ++i) out.value[i] += a.value[i], out.error[i] += a.error[i];
    out.evaluations += a.evaluations;
    out.deepest_ring = std::max(out.deepest_ring, a.deepest_ring);
    out.converged = out.converged && a.converged;
    out.budget_reached = out.budget_reached || (a.issue & kIssueBudget);
  }
  return out;
}

int euler_characteristic(const Mesh& mesh) {
  const PolyMesh& m = mesh.poly;
  auto is_hole = [&](PolyMesh::FaceHandle f) {
    return f.is_valid() && f.idx() < static_cast<int>(mesh.face_hole.size()) && mesh.face_hole[f.idx()];
  };
  long faces = 0, edges = 0, vertices = 0;
  for (auto f : m.faces()) faces += !is_hole(f);
  for (auto e : m.edges()) {
    auto f0 = m.face_handle(m.halfedge_handle(e, 0)), f1 = m.face_handle(m.halfedge_handle(e, 1));
    edges += (f0.is_valid() && !is_hole(f0)) || (f1.is_valid() && !is_hole(f1));
  }
  for (auto v : m.vertices()) {
    bool used = false;
    for (auto f : m.vf_range(v)) used = used || !is_hole(f);
    vertices += used;
  }
  return static_cast<int>(vertices - edges + faces);
}

bool is_closed(const Mesh& mesh) {
  const PolyMesh& m = mesh.poly;
  if (m.n_faces() == 0) return false;
  for (auto f : m.faces())
    if (f.idx() < static_cast<int>(mesh.face_hole.size()) && mesh.face_hole[f.idx()]) return false;
  for (auto e : m.edges())
    if (m.is_boundary(e)) return false;
  return true;
}

LimitIntegrals integrate_limit_surface(const Mesh& mesh, const IntegrateOptions& opts) {
  LimitEvaluator eval(mesh);
  LimitIntegrals out;
  out.integrals = integrate_surface(limit_patch_surface(mesh, eval), opts);
  out.closed = is_closed(mesh);
  for (int f = 0; f < eval.n_faces(); ++f)
    if (eval.face_method(f) != FaceMethod::Hole && !eval.face_is_exact(f)) out.exact = false;
  for (const LimitPatch& p : limit_patches(mesh, eval)) out.patch_face.push_back(p.face);
  GaussBonnetOptions gb;
  gb.tol = opts.tol * 1e-3;
  gb.parallel = opts.parallel;
  out.gauss_bonnet = gauss_bonnet_terms(mesh, eval, gb);
  const GaussBonnetTerms& t = out.gauss_bonnet;
  out.euler_characteristic = t.chi_surface;
  out.piecewise_smooth = t.crease_edges + t.boundary_edges + t.corner_vertices + t.dart_vertices > 0;
  out.gauss_bonnet_total = out.integrals[Integrand::K] + t.boundary_sum();
  out.gauss_bonnet_residual = t.applicable ? std::abs(out.gauss_bonnet_total - 2 * M_PI * t.chi_pieces)
                                           : std::numeric_limits<double>::quiet_NaN();
  // The identity checks the integrals: converged only when its residual is within the
  // tolerance (relative to the size of its terms, as each integral's), whatever the terms'
  // own estimates say.
  if (t.applicable) {
    const double scale = std::max({1.0, std::abs(out.integrals[Integrand::K]), 2 * M_PI * std::abs(t.chi_pieces)});
    const double allowed = 10 * opts.tol * scale;
    if (!(out.gauss_bonnet_residual <= allowed)) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "residual %.3g is above the tolerance %.2g (10 tol max(1, |int K dA|, 2 pi |chi|)); the terms' "
                    "error estimates sum to %.2g",
                    out.gauss_bonnet_residual, allowed, out.integrals.error[static_cast<int>(Integrand::K)] +
                    t.kg_creases_error + t.kg_boundary_error + t.corner_error);
      out.gauss_bonnet.converged = false;
      out.gauss_bonnet.unconverged.push_back(buf);
    }
  }
  return out;
}

}  // namespace subdiv
