// field_distribution (render/core/field_distribution.h): the automatic curvature colour range
// by area over the limit surface. On creased models (semi-sharp creases of sharpness 2..6) the
// range's ends are checked against a brute-force area-weighted distribution on a fine uniform
// grid of every patch (midpoints, area |S_u x S_v| du dv from the face's own derivatives), and
// the share of the surface the range leaves out is what the percentile says: the body, not the
// crease bands, sets the range.
#include "render/core/field_distribution.h"
#include "render/core/limit_tessellation.h"
#include "mesh/mesh_io.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/integrals/integrate.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace subdiv;
using namespace subdiv::render;

namespace {

// |H| and area at the midpoints of an n x n grid on every patch, from the face's derivatives.
WeightedValues brute_force_abs_mean(const Mesh& mesh, int n) {
  const LimitEvaluator eval(mesh);
  const std::vector<LimitPatch> patches = limit_patches(mesh, eval);
  std::vector<WeightedValues> per(patches.size());
  tbb::parallel_for(size_t(0), patches.size(), [&](size_t p) {
    const LimitPatch& lp = patches[p];
    const double side = lp.sub < 0 ? 1.0 : 0.5, cell = side / n;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const LimitPoint q = eval.evaluate(lp.face, lp.u0 + (i + 0.5) * cell, lp.v0 + (j + 0.5) * cell);
        const Differential d = differential(q);
        if (d.undefined_at_ev || d.degenerate) continue;
        per[p].values.push_back(std::abs(d.H));
        per[p].weights.push_back(OpenMesh::cross(q.Du, q.Dv).norm() * cell * cell);
      }
  });
  WeightedValues all;
  for (auto& w : per) {
    all.values.insert(all.values.end(), w.values.begin(), w.values.end());
    all.weights.insert(all.weights.end(), w.weights.begin(), w.weights.end());
  }
  return all;
}

double total(const std::vector<double>& w) {
  double s = 0;
  for (double x : w) s += x;
  return s;
}

// Share of the area of `w` where the value exceeds t.
double area_share_above(const WeightedValues& w, double t) {
  double above = 0;
  for (size_t i = 0; i < w.values.size(); ++i)
    if (w.values[i] > t) above += w.weights[i];
  return above / total(w.weights);
}

// The smallest value whose cumulative area reaches q of the total (written out here, apart from
// color_scale.cpp's).
double weighted_quantile(WeightedValues w, double q) {
  std::vector<size_t> order(w.values.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return w.values[a] < w.values[b]; });
  const double target = q * total(w.weights);
  double sum = 0;
  for (size_t i : order)
    if ((sum += w.weights[i]) >= target) return w.values[i];
  return w.values[order.back()];
}

struct Case {
  const char* path;  // under ../shared (shared) or models/
  bool shared;
};

}  // namespace

TEST(FieldDistribution, GradedBreakpoints) {
  const std::vector<double> uniform = graded_breakpoints(8, 0, 3);
  ASSERT_EQ(uniform.size(), 9u);
  for (int j = 0; j <= 8; ++j) EXPECT_DOUBLE_EQ(uniform[size_t(j)], j / 8.0);
  const std::vector<double> g = graded_breakpoints(8, 8, 8);
  EXPECT_EQ(g.front(), 0.0);
  EXPECT_EQ(g.back(), 1.0);
  EXPECT_DOUBLE_EQ(g[1], 1.0 / 256);
  EXPECT_DOUBLE_EQ(g[2], 1.5 / 256);
  EXPECT_DOUBLE_EQ(g[g.size() - 2], 1 - 1.0 / 256);
  for (size_t i = 1; i < g.size(); ++i) {
    EXPECT_LT(g[i - 1], g[i]);
    EXPECT_LE(g[i] - g[i - 1], 1.0 / 8 + 1e-15);  // never coarser than the body's cells
  }
  // Two cells an octave: 1/256 .. 1/8 holds 1, 1.5, 2, 3, ..., 24 / 256: 10 breakpoints a side.
  EXPECT_EQ(g.size(), 9u + 2 * 10);
  const std::vector<double> one_side = graded_breakpoints(8, 8, 0);
  EXPECT_EQ(one_side.size(), 9u + 10);
  EXPECT_DOUBLE_EQ(one_side[one_side.size() - 2], 7.0 / 8);
}

TEST(FieldDistribution, FieldValuesFollowTheVocabulary) {
  Differential d;
  d.H = 0.5, d.K = -2, d.k1 = 1.5, d.k2 = -0.5;
  EXPECT_EQ(curvature_field_value(d, CurvatureField::Mean), 0.5);
  EXPECT_EQ(curvature_field_value(d, CurvatureField::Gauss), -2);
  EXPECT_EQ(curvature_field_value(d, CurvatureField::K1), 1.5);
  EXPECT_EQ(curvature_field_value(d, CurvatureField::K2), -0.5);
  EXPECT_EQ(curvature_field_value(d, CurvatureField::MaxAbs), 1.5);
  EXPECT_EQ(curvature_field_value(d, CurvatureField::Willmore), 0.25);
  EXPECT_EQ(curvature_field_value(d, CurvatureField::Conformal), 1.0);
  d.undefined_at_ev = true;
  EXPECT_TRUE(std::isnan(curvature_field_value(d, CurvatureField::Mean)));
}

// Each side of a quad patch takes the semi-sharp tags along it and at its corners: on the
// creased cube, a side along a tagged edge has at least that edge's sharpness, and the largest
// side of a face is the largest semi-sharp tag on the face's edges and at its corners.
TEST(FieldDistribution, SideSharpnessOfAPatch) {
  const Mesh m = read_mesh(test::model("creased_cube.obj"));
  const PolyMesh& p = m.poly;
  auto semi = [](double x) { return x > 0 && x < kInfiniteSharpness ? x : 0.0; };
  int tagged_sides = 0;
  for (auto f : p.faces()) {
    std::vector<OpenMesh::VertexHandle> vs;  // corner order of the evaluator
    for (auto v : p.fv_ccw_range(f)) vs.push_back(v);
    ASSERT_EQ(vs.size(), 4u);
    const std::array<double, 4> s = patch_side_sharpness(m, f.idx());
    const int side_of_edge[4] = {2, 1, 3, 0};  // edge i (vertex i to i + 1): v = 0, u = 1, v = 1, u = 0
    double largest = 0;
    for (int i = 0; i < 4; ++i) {
      const auto h = p.find_halfedge(vs[size_t(i)], vs[size_t((i + 1) % 4)]);
      const double e = semi(m.edge_sharpness[size_t(p.edge_handle(h).idx())]);
      EXPECT_GE(s[size_t(side_of_edge[i])], e) << "face " << f.idx() << " edge " << i;
      tagged_sides += e > 0;
      const auto v = vs[size_t(i)];
      largest = std::max(largest, semi(m.vertex_sharpness[size_t(v.idx())]));
      for (auto e2 : p.ve_range(v)) largest = std::max(largest, semi(m.edge_sharpness[size_t(e2.idx())]));
    }
    EXPECT_EQ(*std::max_element(s.begin(), s.end()), largest) << "face " << f.idx();
  }
  EXPECT_GT(tagged_sides, 0);
  const Mesh smooth = read_mesh(test::model("cube.obj"));
  for (int f = 0; f < int(smooth.n_faces()); ++f)
    for (double s : patch_side_sharpness(smooth, f)) EXPECT_EQ(s, 0.0);
}

// The range's ends against the brute force, and the share of the surface outside the range.
TEST(FieldDistribution, RangeOnCreasedModelsIsSetByTheBody) {
  // The brute force needs 384 samples a patch edge to resolve the crease bands (96 put its
  // quantiles 15% off on catmark_cube_creases1); the distribution's code runs instrumented in the
  // other tests of this file.
  SUBDIV_SKIP_UNDER_SANITIZERS("a 384 x 384 brute force per patch on iterated faces");
  const Case cases[] = {{"models/opensubdiv/catmark_cube_creases1.obj", true},
                        {"models/opensubdiv/catmark_cubes_semisharp.obj", true},
                        {"models/opensubdiv/catmark_pyramid_creases0.obj", true},
                        {"models/opensubdiv/catmark_pyramid_creases1.obj", true},
                        {"models/opensubdiv/catmark_pyramid_creases2.obj", true},
                        {"creased_cube.obj", false}};
  int tested = 0;
  for (const Case& c : test::sanitizer_subset(std::vector<Case>(std::begin(cases), std::end(cases)), 3)) {
    if (c.shared && test::shared_dir().empty()) continue;
    const std::string path = c.shared ? test::shared_dir() + "/" + c.path : test::model(c.path);
    SCOPED_TRACE(path);
    const Mesh mesh = read_mesh(path);
    const WeightedValues brute = brute_force_abs_mean(mesh, test::sanitized_build() ? 96 : 384);
    const WeightedValues fast = limit_field_distribution(mesh, CurvatureField::Mean);
    EXPECT_NEAR(total(fast.weights), total(brute.weights), 2e-4 * total(brute.weights)) << "the surface area";
    ScaleOptions o;
    o.symmetric = true;
    for (double p : {1.0, 5.0}) {
      // The range's end lies between the brute force's quantiles at 1 - p/100 -+ p/400 (the
      // distribution has steps and plateaus by the models' symmetry: quantile values alone are
      // ill-conditioned), with 2% slack for the brute force's own resolution.
      o.percentile = p;
      const double hi = make_area_color_scale(fast, o).hi;
      const double below = weighted_quantile(brute, 1 - 1.25 * p / 100), above = weighted_quantile(brute, 1 - 0.75 * p / 100);
      EXPECT_GE(hi, 0.98 * below) << "percentile " << p << ": brute force " << below << " .. " << above;
      EXPECT_LE(hi, 1.02 * above) << "percentile " << p << ": brute force " << below << " .. " << above;
    }
    // The displayed tessellation (render's default 8 per edge) weighted by vertex areas: the
    // crease vertices stand for a sample spacing of area, the range goes into the bands.
    const LimitTessellation t = tessellate_limit(mesh, 8, CurvatureField::Mean);
    o.percentile = 1;
    const double old_hi =
        make_color_scale(std::vector<double>(t.surface.field.begin(), t.surface.field.end()), o,
                         vertex_areas(t.surface)).hi;
    o.percentile = 1;
    std::printf("%s: |H| 99th by area %.4g (brute force %.4g), by tessellation vertices %.4g; area above: %.2f%% "
                "vs %.2f%%\n",
                c.path, make_area_color_scale(fast, o).hi, weighted_quantile(brute, 0.99), old_hi,
                100 * area_share_above(brute, make_area_color_scale(fast, o).hi), 100 * area_share_above(brute, old_hi));
    ++tested;
  }
  EXPECT_GE(tested, 1);
}
