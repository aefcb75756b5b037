#include "optimize/fairing_quadrature.h"

#include "optimize/energy_density.h"
#include "subdiv/integrals/integrate.h"
#include "subdiv/eval/limit_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace subdiv::optimize {

namespace {

struct Builder {
  const LimitEvaluator& eval;
  const std::vector<QuadratureRule>& rules;  // by order (index = order)
  int order;
  bool curvature;
  std::vector<LimitSample>& samples;
  std::vector<double>& w_area;
  std::vector<double>& w_curv;
  long probes = 0;  // evaluations spent on choosing the splits

  static LimitSample sample_at(const LimitPatch& p, double u, double v, int chart) {
    LimitSample s;
    s.face = p.face;
    s.u = p.sub < 0 ? u : p.u0 + 0.5 * u;
    s.v = p.sub < 0 ? v : p.v0 + 0.5 * v;
    s.chart = chart;
    return s;
  }
  static int chart_of(const LimitPatch& p, double side) { return -std::ilogb(side) + (p.sub >= 0 ? 1 : 0); }

  // Tensor rule on the tile [x0, x0 + side] x [y0, y0 + side] of patch p; tail factors fa, fc.
  void tile(const LimitPatch& p, double x0, double y0, double side, double fa, double fc, int q = 0) {
    const QuadratureRule& rule = rules[q > 0 ? q : order];
    const int e = chart_of(p, side);  // side is a power of two
    const size_t n = rule.nodes.size();
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j) {
        samples.push_back(sample_at(p, x0 + side * rule.nodes[i], y0 + side * rule.nodes[j], e));
        const double w = rule.weights[i] * rule.weights[j];
        w_area.push_back(w * fa);
        w_curv.push_back(w * fc);
      }
  }

  // The adaptivity integrand on a tile by the order-`order` rule, evaluated on the mesh's
  // own geometry: (k1^2 + k2^2) dA with curvature energies, else dA.
  double integral(const LimitPatch& p, double x0, double y0, double side) {
    const QuadratureRule& rule = rules[order];
    const int e = chart_of(p, side);
    double sum = 0;
    for (size_t i = 0; i < rule.nodes.size(); ++i)
      for (size_t j = 0; j < rule.nodes.size(); ++j) {
        const LimitSample s = sample_at(p, x0 + side * rule.nodes[i], y0 + side * rule.nodes[j], e);
        const LimitPoint lp = eval.evaluate(s.face, s.u, s.v);
        ++probes;
        const Densities dn = densities(chart_values(lp, e), DensityWeights{}, nullptr);
        sum += rule.weights[i] * rule.weights[j] * (curvature ? dn.thinplate : dn.area);
      }
    return sum;
  }

  // A tile, split in four while the rule on it and on its quarters differ by more than
  // `budget` (shared out by parameter area), at most `depth` times.
  void adaptive(const LimitPatch& p, double x0, double y0, double side, double budget, int depth, double fa = 1,
                double fc = 1, int q = 0) {
    // Semi-sharp bands: split down to the sub-patches (the same test as integrate's), so that
    // every tile's rule sees one polynomial piece; the bands are thinner than any tile's nodes.
    if (side > 0x1p-30 && semi_sharp_must_split(p, x0, y0, side)) {
      const double h = side / 2;
      for (int k = 0; k < 4; ++k)
        adaptive(p, x0 + h * (k & 1), y0 + h * (k >> 1), h, budget / 4, std::max(depth - 1, 0), fa, fc, q);
      return;
    }
    if (depth > 0) {
      const double h = side / 2;
      const double whole = integral(p, x0, y0, side);
      double parts = 0;
      for (int k = 0; k < 4; ++k) parts += integral(p, x0 + h * (k & 1), y0 + h * (k >> 1), h);
      if (!(std::abs(whole - parts) <= budget)) {
        for (int k = 0; k < 4; ++k)
          adaptive(p, x0 + h * (k & 1), y0 + h * (k >> 1), h, budget / 4, depth - 1, fa, fc, q);
        return;
      }
    }
    tile(p, x0, y0, side, fa, fc, q);
  }

  void square(const LimitPatch& p, double x0, double y0, double side, int split, double budget, int max_split) {
    const int k = 1 << split;
    const double h = side / k;
    for (int a = 0; a < k; ++a)
      for (int b = 0; b < k; ++b) adaptive(p, x0 + a * h, y0 + b * h, h, budget * h * h, max_split - split);
  }
};

}  // namespace

FairingQuadrature build_fairing_quadrature(const Mesh& mesh, const QuadratureOptions& opts) {
  const auto t0 = std::chrono::steady_clock::now();
  FairingQuadrature Q;
  const LimitEvaluator eval(mesh);
  const std::vector<LimitPatch> patches = limit_patches(mesh, eval);
  const int order = std::max(2, opts.order);
  std::vector<QuadratureRule> rules(order + 1);
  for (int q = 1; q <= order; ++q) rules[q] = gauss_legendre(q);
  std::vector<LimitSample> samples;
  Builder B{eval, rules, order, opts.curvature, samples, Q.w_area, Q.w_curv};
  // The adaptivity budget: adapt_tol of the integrand's total (a coarse pass, one tile per
  // quadrant: not exact near EVs, but it sets the scale), an equal share per patch, and a
  // tile of side h (patch units) gets h^2 of its patch's share.
  double total = 0;
  for (const LimitPatch& p : patches)
    for (int k = 0; k < 4; ++k) total += std::abs(B.integral(p, 0.5 * (k & 1), 0.5 * (k >> 1), 0.5));
  const double budget = opts.adapt_tol * std::max(total, 1e-300) / std::max<size_t>(patches.size(), 1);
  for (const LimitPatch& p : patches) {
    bool any_ev = false;
    for (const EvCorner& c : p.corners) any_ev = any_ev || c.is_ev;
    if (!any_ev) {
      B.square(p, 0, 0, 1, opts.split, budget, opts.max_split);
      continue;
    }
    const double origin[4][2] = {{0, 0}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}};
    for (int c = 0; c < 4; ++c) {
      const double qx = origin[c][0], qy = origin[c][1];
      if (!p.corners[c].is_ev) {
        B.square(p, qx, qy, 0.5, std::max(0, opts.split - 1), budget, std::max(0, opts.max_split - 1));
        continue;
      }
      ++Q.ev_quadrants;
      const double lam = p.corners[c].lambda, mu = p.corners[c].mu;
      const double r0 = std::clamp(lam * lam, 0.0, 0.9999);
      const double r2 = std::clamp(std::max({mu * mu / (lam * lam), mu, lam * lam}), 0.0, 0.9999);
      const double r = opts.curvature ? r2 : r0;
      int R = static_cast<int>(std::ceil(std::log(opts.ring_tol * (1 - r)) / std::log(r)));
      // Not before three rings past the decay of semi-sharp tags (the rings before it do not
      // follow the eigenvalues; integrate.h's EvCorner::decay_rings).
      R = std::clamp(std::max(R, p.corners[c].decay_rings + 3), 3, opts.max_rings);
      Q.rings = std::max(Q.rings, R);
      const bool flip_u = c == 1 || c == 2, flip_v = c == 2 || c == 3;
      for (int n = 1; n <= R; ++n) {
        const double h = std::ldexp(0.5, -n);
        // Ring n carries about r^(n-1) of the quadrant's integral: deep rings need less
        // relative accuracy, so a lower order (Gauss order 2 errs by about 1e-3 there).
        const double share = n <= p.corners[c].decay_rings + 1 ? 1.0 : std::pow(r, n - 1 - p.corners[c].decay_rings);
        const int q = share >= 1e-2 ? order : share >= 1e-4 ? std::max(2, order - 1) : std::min(order, 2);
        const double fa = n == R ? 1 / (1 - r0) : 1, fc = n == R ? 1 / (1 - r2) : 1;
        const double tiles[3][2] = {{h, 0}, {h, h}, {0, h}};
        for (const auto& t : tiles) {
          const double tu = flip_u ? qx + 0.5 - t[0] - h : qx + t[0];
          const double tv = flip_v ? qy + 0.5 - t[1] - h : qy + t[1];
          if (share >= 1e-2 && opts.max_split > 1)  // ring n: 2^-n of its quadrant's quarter share
            B.adaptive(p, tu, tv, h, budget * std::ldexp(0.25, -n) / 3, 2, fa, fc, q);
          else
            B.adaptive(p, tu, tv, h, 0, 0, fa, fc, q);  // one tile, or the semi-sharp sub-patches
        }
      }
    }
  }
  Q.stencils = build_limit_stencils(mesh, samples);
  Q.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return Q;
}

}  // namespace subdiv::optimize
