#include "render/core/field_distribution.h"

#include "subdiv/eval/limit_eval.h"
#include "subdiv/integrals/integrate.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace subdiv::render {

double curvature_field_value(const Differential& d, CurvatureField k) {
  if (d.undefined_at_ev) return std::numeric_limits<double>::quiet_NaN();
  switch (k) {
    case CurvatureField::Mean:
      return d.H;
    case CurvatureField::Gauss:
      return d.K;
    case CurvatureField::K1:
      return d.k1;
    case CurvatureField::K2:
      return d.k2;
    case CurvatureField::MaxAbs:
      return std::max(std::abs(d.k1), std::abs(d.k2));
    case CurvatureField::Willmore:
      return d.H * d.H;
    case CurvatureField::Conformal:
      return 0.25 * (d.k1 - d.k2) * (d.k1 - d.k2);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> graded_breakpoints(int cells, int depth_low, int depth_high) {
  cells = std::max(cells, 1);
  const double h = 1.0 / cells;
  std::vector<double> x{0.0, 1.0};
  for (int j = 1; j < cells; ++j) x.push_back(j * h);
  // Two cells an octave towards a graded end: 2^-depth * {1, 2, 3, 4, 6, 8, 12, ...} below h.
  for (int end = 0; end < 2; ++end) {
    const double unit = std::ldexp(1.0, -std::clamp(end == 0 ? depth_low : depth_high, 0, 60));
    for (double octave = unit; octave < h; octave *= 2)
      for (double m : {1.0, 1.5})
        if (m * octave < h) x.push_back(end == 0 ? m * octave : 1 - m * octave);
  }
  std::sort(x.begin(), x.end());
  x.erase(std::unique(x.begin(), x.end()), x.end());
  return x;
}

std::array<double, 4> patch_side_sharpness(const Mesh& mesh, int face, int sub) {
  const PolyMesh& m = mesh.poly;
  const auto fh = m.face_handle(static_cast<unsigned>(face));
  std::vector<OpenMesh::VertexHandle> vs;  // in the evaluator's corner order (topology.cpp)
  for (auto v : m.fv_ccw_range(fh)) vs.push_back(v);
  const int n = static_cast<int>(vs.size());
  auto semi = [](double x) { return x > 0 && x < kInfiniteSharpness ? x : 0.0; };
  auto edge_of = [&](int i) { return m.edge_handle(m.find_halfedge(vs[size_t(i)], vs[size_t((i + 1) % n)])); };
  auto edge_s = [&](OpenMesh::EdgeHandle e) {
    return e.is_valid() && size_t(e.idx()) < mesh.edge_sharpness.size() ? semi(mesh.edge_sharpness[size_t(e.idx())])
                                                                         : 0.0;
  };
  // Face vertex i's tags that are not this face's edges: its corner sharpness and the
  // semi-sharp edges leaving it away from the face (their bands touch the face at the corner).
  auto vertex_s = [&](int i) {
    const auto v = vs[size_t(i)];
    double s = size_t(v.idx()) < mesh.vertex_sharpness.size() ? semi(mesh.vertex_sharpness[size_t(v.idx())]) : 0.0;
    const auto own0 = edge_of(i), own1 = edge_of((i + n - 1) % n);
    for (auto e : m.ve_range(v))
      if (e != own0 && e != own1) s = std::max(s, edge_s(e));
    return s;
  };
  auto side = [&](int i) {  // face side from vertex i to i + 1, with both corners
    return std::max({edge_s(edge_of(i)), vertex_s(i), vertex_s((i + 1) % n)});
  };
  if (sub < 0 && n == 4) return {side(3), side(1), side(0), side(2)};  // u = 0, u = 1, v = 0, v = 1
  // n-gon sub-face `sub`: corner 0 at face vertex `sub`, corner 2 at the centre; its low sides
  // lie along the halves of the face's edges at that vertex, its high sides inside the face.
  const int k = std::clamp(sub, 0, n - 1);
  const double low = std::max({edge_s(edge_of(k)), edge_s(edge_of((k + n - 1) % n)), vertex_s(k)});
  return {low, 0.0, low, 0.0};
}

namespace {

// |du x dv| * 4^depth (the area element of the patch parameter), du and dv scaled by a power
// of two first so that nothing under- or overflows (as integrate.cpp's integrands()).
double area_element(const LimitPoint& lp) {
  const double m1 = std::max({std::abs(lp.du[0]), std::abs(lp.du[1]), std::abs(lp.du[2]), std::abs(lp.dv[0]),
                              std::abs(lp.dv[1]), std::abs(lp.dv[2])});
  if (!(m1 > 0) || !std::isfinite(m1)) return 0;
  const int e1 = std::ilogb(m1);
  const Vec3 a = lp.du * std::ldexp(1.0, -e1), b = lp.dv * std::ldexp(1.0, -e1);
  return std::ldexp(OpenMesh::cross(a, b).norm(), 2 * (e1 + lp.depth));
}

// The samples of one patch: 2 x 2 Gauss points in every cell of the tensor grid x by y.
void sample_patch(const PatchSurface& s, int patch, const std::vector<double>& x, const std::vector<double>& y,
                  CurvatureField k, WeightedValues& out) {
  static const double g = 0.5 / std::sqrt(3.0);  // Gauss-Legendre nodes 1/2 -+ g, weights 1/2
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    for (size_t j = 0; j + 1 < y.size(); ++j) {
      const double du = x[i + 1] - x[i], dv = y[j + 1] - y[j];
      for (double a : {0.5 - g, 0.5 + g}) {
        for (double b : {0.5 - g, 0.5 + g}) {
          const LimitPoint lp = s.evaluate(patch, x[i] + a * du, y[j] + b * dv);
          const Differential d = differential(lp);
          if (d.degenerate || d.undefined_at_ev) continue;
          const double w = area_element(lp) * 0.25 * du * dv, value = curvature_field_value(d, k);
          if (!(w > 0) || !std::isfinite(w) || std::isnan(value)) continue;
          out.values.push_back(value);
          out.weights.push_back(w);
        }
      }
    }
  }
}

}  // namespace

WeightedValues limit_field_distribution(const Mesh& mesh, CurvatureField k, const FieldDistributionOptions& o) {
  const LimitEvaluator eval(mesh);
  const std::vector<LimitPatch> patches = limit_patches(mesh, eval);
  const PatchSurface surface = limit_patch_surface(mesh, eval);
  const int n = std::min(surface.n_patches, static_cast<int>(patches.size()));
  std::vector<WeightedValues> per(static_cast<size_t>(n));
  auto depth = [&](double s) { return s > 0 ? std::min(static_cast<int>(std::ceil(s)) + o.finer, o.max_depth) : 0; };
  auto one = [&](int p) {
    const std::array<double, 4> s = patch_side_sharpness(mesh, patches[size_t(p)].face, patches[size_t(p)].sub);
    try {
      sample_patch(surface, p, graded_breakpoints(o.cells, depth(s[0]), depth(s[1])),
                   graded_breakpoints(o.cells, depth(s[2]), depth(s[3])), k, per[size_t(p)]);
    } catch (const EvalError&) {  // a face the evaluator cannot take: left out, as the tessellation does
      per[size_t(p)] = {};
    }
  };
  if (o.parallel)
    tbb::parallel_for(0, n, one);
  else
    for (int p = 0; p < n; ++p) one(p);
  WeightedValues all;
  size_t total = 0;
  for (const auto& w : per) total += w.values.size();
  all.values.reserve(total), all.weights.reserve(total);
  for (const auto& w : per) {
    all.values.insert(all.values.end(), w.values.begin(), w.values.end());
    all.weights.insert(all.weights.end(), w.weights.begin(), w.weights.end());
  }
  return all;
}

}  // namespace subdiv::render
