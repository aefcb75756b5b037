// Public entry points of the limit-surface tessellation (subdiv/tessellate/tessellate.h): options,
// the dense deviation check and geometry helpers. The builders live in tess_uniform.cpp
// (N x N grids) and tess_adaptive.cpp (restricted quadtrees); tess_common.cpp holds what
// they share.
#include "subdiv/tessellate/tessellate.h"

#include "subdiv/tessellate/internal/tess_internal.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace subdiv {

size_t Tessellation::n_triangles() const {
  size_t n = 0;
  for (size_t f = 0; f < polygons.n_faces(); ++f) n += polygons.face_size(f) - 2;
  return n;
}

double point_triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab | ap, d2 = ac | ap;
  if (d1 <= 0 && d2 <= 0) return (p - a).norm();
  const Vec3 bp = p - b;
  const double d3 = ab | bp, d4 = ac | bp;
  if (d3 >= 0 && d4 <= d3) return (p - b).norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + ab * (d1 / (d1 - d3)))).norm();
  const Vec3 cp = p - c;
  const double d5 = ab | cp, d6 = ac | cp;
  if (d6 >= 0 && d5 <= d6) return (p - c).norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + ac * (d2 / (d2 - d6)))).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return (p - (b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6))))).norm();
  const double denom = 1.0 / (va + vb + vc);
  if (!std::isfinite(denom)) {  // degenerate triangle: nearest of its edges' end points
    return std::min({(p - a).norm(), (p - b).norm(), (p - c).norm()});
  }
  return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

double control_bbox_diagonal(const Mesh& mesh) {
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (auto v : mesh.poly.vertices()) {
    lo.minimize(mesh.poly.point(v));
    hi.maximize(mesh.poly.point(v));
  }
  return mesh.poly.n_vertices() ? (hi - lo).norm() : 0.0;
}

double tess::triangle_deviation(const LimitEvaluator& eval, int f, const Vec3& a, const Vec3& b, const Vec3& c,
                                const UV& ua, const UV& ub, const UV& uc, int order, DeviationSample& best) {
  double worst = 0;
  auto sample = [&](double wa, double wb, double wc) {
    const double u = wa * ua[0] + wb * ub[0] + wc * uc[0];
    const double v = wa * ua[1] + wb * ub[1] + wc * uc[1];
    const double d = point_triangle_distance(eval.evaluate(f, u, v).P, a, b, c);
    worst = std::max(worst, d);
    if (d > best.distance) best = {d, f, u, v};
  };
  for (int i = 0; i <= order; ++i)
    for (int j = 0; i + j <= order; ++j) {
      const int k = order - i - j;
      if (i == order || j == order || k == order) continue;
      sample(double(i) / order, double(j) / order, double(k) / order);
    }
  // And the centroid: where a bump vanishing at the corners peaks, and where the lattice
  // misses most of it (order 4 sees 84% of a quadratic bump).
  sample(1.0 / 3, 1.0 / 3, 1.0 / 3);
  return worst;
}

DeviationSample measure_deviation(const Tessellation& t, const LimitEvaluator& eval, int order,
                                  std::vector<double>* per_polygon, ProgressStage* progress) {
  order = std::max(order, 2);
  const auto& P = t.polygons;
  const int np = static_cast<int>(P.n_faces());
  if (per_polygon) per_polygon->assign(np, 0.0);
  tbb::enumerable_thread_specific<DeviationSample> local;
  auto pt = [&](int i) { return Vec3(P.points[i][0], P.points[i][1], P.points[i][2]); };
  tbb::parallel_for(tbb::blocked_range<int>(0, np, 64), [&](const tbb::blocked_range<int>& range) {
    DeviationSample& best = local.local();
    for (int p = range.begin(); p != range.end(); ++p) {
      const int o = P.face_offsets[p], n = P.face_size(p), f = t.polygon_face[p];
      double worst = 0;
      for (int tri = 0; tri + 2 < n; ++tri) {  // fan (0, tri+1, tri+2)
        const int c[3] = {o, o + tri + 1, o + tri + 2};
        worst = std::max(worst, tess::triangle_deviation(eval, f, pt(P.face_vertices[c[0]]), pt(P.face_vertices[c[1]]),
                                                         pt(P.face_vertices[c[2]]), t.corner_uv[c[0]],
                                                         t.corner_uv[c[1]], t.corner_uv[c[2]], order, best));
      }
      if (per_polygon) (*per_polygon)[p] = worst;
      if (progress) progress->item();
    }
  });
  DeviationSample out;
  for (const auto& s : local)
    if (s.distance > out.distance) out = s;
  return out;
}

Tessellation tessellate(const Mesh& mesh, const LimitEvaluator& eval, const TessellateOptions& opts) {
  if (opts.mode == TessMode::Uniform && opts.grid < 1)
    throw EvalError("grid must be >= 1, got " + std::to_string(opts.grid));
  if (opts.mode == TessMode::Adaptive && !(opts.tolerance > 0 && std::isfinite(opts.tolerance)))
    throw EvalError("tolerance must be > 0, got " + std::to_string(opts.tolerance));
  if (opts.max_level < 1 || opts.max_level > 14) throw EvalError("max_level must be in [1, 14]");
  if (opts.mode == TessMode::Adaptive && opts.max_passes < 1) throw EvalError("max_passes must be >= 1");
  if (opts.mode == TessMode::Adaptive && (opts.root_grid < 0 || opts.root_grid > 64))
    throw EvalError("root_grid must be in [0, 64]");
  const tess::BaseTopology T = tess::base_topology(mesh, eval);
  Tessellation t;
  t.diagonal = control_bbox_diagonal(mesh);
  ProgressCounter progress(opts.progress, 1000);
  if (opts.mode == TessMode::Uniform) {
    const size_t build_share = opts.measure_samples > 0 ? 500 : 1000;
    ProgressStage build(progress, 0, build_share, size_t(T.n_faces()));
    tess::build_uniform(mesh, eval, T, opts, t, opts.progress ? &build : nullptr);
    if (opts.measure_samples > 0) {
      ProgressStage measure(progress, build_share, 1000 - build_share, t.polygons.n_faces());
      t.max_deviation = measure_deviation(t, eval, opts.measure_samples, nullptr, opts.progress ? &measure : nullptr);
    }
    progress.finish();
    return t;
  }
  t.tolerance = opts.tolerance * t.diagonal;
  tess::build_adaptive(mesh, eval, T, opts, t, &progress);
  progress.finish();
  return t;
}

}  // namespace subdiv
