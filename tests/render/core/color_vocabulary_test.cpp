// The one curvature-to-colour vocabulary (curvature_field.h, color_scale.h, colormap.h,
// color_bar.h): names round trip, robust and symmetric ranges against a brute-force sort, log
// scales against their closed forms, and the legend's pixels against the colour map.
#include "render/core/color_bar.h"
#include "render/core/color_scale.h"
#include "render/core/colormap.h"
#include "render/core/surface_mesh.h"
#include "mesh/mesh_io.h"
#include "subdiv/tessellate/tessellate.h"
#include "test_paths.h"
#include "subdiv/tessellate/curvature_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

using namespace subdiv;
using namespace subdiv::render;

namespace {

TEST(ColorVocabulary, FieldNamesRoundTripAndAliasesParse) {
  for (CurvatureField f : kCurvatureFields) EXPECT_EQ(parse_curvature_field(curvature_field_name(f)), f);
  EXPECT_EQ(parse_curvature_field("Gaussian"), CurvatureField::Gauss);
  EXPECT_EQ(parse_curvature_field("H"), CurvatureField::Mean);
  EXPECT_EQ(parse_curvature_field("max"), CurvatureField::K1);
  EXPECT_EQ(parse_curvature_field("min"), CurvatureField::K2);
  EXPECT_THROW(parse_curvature_field("nope"), std::invalid_argument);
  EXPECT_EQ(parse_curvature_field("h2"), CurvatureField::Willmore);
  EXPECT_EQ(parse_curvature_field("conformal_willmore"), CurvatureField::Conformal);
  EXPECT_EQ(parse_curvature_field("H2-K"), CurvatureField::Conformal);
  EXPECT_EQ(curvature_field_names(), "mean, gauss, k1, k2, maxabs, willmore, conformal");
  EXPECT_FALSE(curvature_field_signed(CurvatureField::Willmore));
  EXPECT_FALSE(curvature_field_signed(CurvatureField::Conformal));
  EXPECT_FALSE(curvature_field_signed(CurvatureField::MaxAbs));
  EXPECT_TRUE(curvature_field_signed(CurvatureField::K2));
  for (ColorMap m : {ColorMap::CoolWarm, ColorMap::Viridis, ColorMap::Magma})
    EXPECT_EQ(parse_color_map(color_map_name(m)), m);
  EXPECT_EQ(parse_color_map("diverging"), ColorMap::CoolWarm);
  EXPECT_THROW(parse_color_map("rainbow"), std::invalid_argument);
}

TEST(ColorVocabulary, RangesParseInBothSpellings) {
  EXPECT_EQ(parse_color_range("-1.5,2"), std::make_pair(-1.5, 2.0));
  EXPECT_EQ(parse_color_range("-1.5:2"), std::make_pair(-1.5, 2.0));
  EXPECT_EQ(parse_color_range("1e-3,4e3"), std::make_pair(1e-3, 4e3));
  for (const char* bad : {"", "1", "2,1", "1,1", "a,b", "1,2,3", "1:2,3", "nan,1", "1,inf", "1 ,2x", ",2"})
    EXPECT_THROW(parse_color_range(bad), std::invalid_argument) << bad;
}

// Nearest rank of the p-th percentile, by sorting (the reference).
double rank(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  return v[size_t(std::llround(p / 100.0 * double(v.size() - 1)))];
}

TEST(ColorVocabulary, RobustAndSymmetricRangesAreThePercentiles) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.3, 2.0);
  std::vector<double> v(1001);
  for (double& x : v) x = g(rng);
  std::vector<double> with_spikes = v;
  with_spikes.push_back(std::nan(""));
  with_spikes.push_back(INFINITY);
  ScaleOptions o;
  o.percentile = 5;
  const ColorScale robust = make_color_scale(with_spikes, o);  // non-finite values ignored
  EXPECT_EQ(robust.lo, rank(v, 5));
  EXPECT_EQ(robust.hi, rank(v, 95));
  o.symmetric = true;
  const ColorScale sym = make_color_scale(with_spikes, o);
  std::vector<double> mag(v.size());
  std::transform(v.begin(), v.end(), mag.begin(), [](double x) { return std::abs(x); });
  EXPECT_EQ(sym.hi, rank(mag, 95));
  EXPECT_EQ(sym.lo, -sym.hi);
  EXPECT_EQ(scale_to_unit(sym, 0.0), 0.5);
  EXPECT_TRUE(std::isnan(scale_to_unit(sym, std::nan(""))));
  EXPECT_EQ(scale_to_unit(sym, INFINITY), 1.0);
  o.range = std::make_pair(-1.0, 3.0);
  const ColorScale fixed = make_color_scale(v, o);
  EXPECT_EQ(fixed.lo, -1.0);
  EXPECT_EQ(fixed.hi, 3.0);
  EXPECT_DOUBLE_EQ(scale_to_unit(fixed, 0.0), 0.25);
  o.range = std::make_pair(2.0, 1.0);
  EXPECT_THROW(make_color_scale(v, o), std::invalid_argument);
}

// The robust range by area: a weight counts like that many copies of its value; and two
// tessellations of Spot of different density (uniform grid 8, adaptive to 1e-3, as `render` and
// `curvature` sample) give the same range by area where the plain vertex percentiles differ
// (+-37.5 against +-30.5 before).
TEST(ColorVocabulary, RobustRangeByAreaIgnoresSamplingDensity) {
  ScaleOptions sym;
  sym.symmetric = true;
  EXPECT_EQ(make_color_scale({1, 2, 3, 4}, sym, {1, 1, 1, 1}).hi, 4);
  EXPECT_EQ(make_color_scale({1, 2, 3, 4}, sym, {100, 1, 1, 1}).hi, 3);  // 99% of the weight is below 4
  ScaleOptions plain;
  plain.percentile = 10;
  const ColorScale w = make_color_scale({5, 1, 2, 3}, plain, {1, 0, 0, 1});  // zero weights drop out
  EXPECT_EQ(w.lo, 3);
  EXPECT_EQ(w.hi, 5);

  SUBDIV_REQUIRE_SHARED();
  const Mesh mesh = read_mesh(test::shared_dir() + "/models/meshes/spot_control_mesh.obj");
  const LimitEvaluator eval(mesh);
  double by_area[2], by_vertex[2];
  for (int k = 0; k < 2; ++k) {
    TessellateOptions o;
    o.mode = k == 0 ? TessMode::Uniform : TessMode::Adaptive;
    o.grid = 8;
    o.tolerance = 1e-3;
    const Tessellation t = tessellate(mesh, eval, o);
    const std::vector<double> h = curvature_values(t, CurvatureField::Mean);
    by_area[k] = make_color_scale(h, sym, vertex_areas(t.polygons)).hi;
    by_vertex[k] = make_color_scale(h, sym).hi;
  }
  std::printf("99th percentile of |H|: by area %.4g / %.4g, by vertex %.4g / %.4g\n", by_area[0], by_area[1],
              by_vertex[0], by_vertex[1]);
  EXPECT_NEAR(by_area[1] / by_area[0], 1.0, 0.05);
  EXPECT_GT(std::abs(by_vertex[1] / by_vertex[0] - 1.0), 0.1);  // what the vertex count gave
}

TEST(ColorVocabulary, LogScalesMatchTheirClosedForms) {
  ScaleOptions o;
  o.log = true;
  o.range = std::make_pair(1e-3, 10.0);
  const ColorScale s = make_color_scale({}, o);
  EXPECT_NEAR(scale_to_unit(s, 1e-3), 0.0, 1e-15);
  EXPECT_NEAR(scale_to_unit(s, 0.1), 0.5, 1e-15);  // the geometric middle
  EXPECT_NEAR(scale_to_unit(s, 10.0), 1.0, 1e-15);
  EXPECT_EQ(scale_to_unit(s, -1.0), 0.0);
  o.range = std::make_pair(0.0, 1.0);
  EXPECT_THROW(make_color_scale({}, o), std::invalid_argument);  // a magnitude's log needs lo > 0
  o.symmetric = true;
  o.range = std::make_pair(-4.0, 4.0);
  const ColorScale sl = make_color_scale({}, o);
  EXPECT_DOUBLE_EQ(sl.lin, 4e-3);
  EXPECT_DOUBLE_EQ(scale_to_unit(sl, 0.0), 0.5);
  const double a = std::log10(1 + 4.0 / sl.lin), x = std::log10(1 + 1.0 / sl.lin);
  EXPECT_NEAR(scale_to_unit(sl, 1.0), 0.5 + 0.5 * x / a, 1e-15);
  for (double t : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(scale_to_unit(s, unit_to_scale(s, t)), t, 1e-12);
    EXPECT_NEAR(scale_to_unit(sl, unit_to_scale(sl, t)), t, 1e-12);
  }
}

TEST(ColorVocabulary, LegendPixelsAreTheColourMap) {
  ScaleOptions o;
  o.range = std::make_pair(-2.0, 2.0);
  o.symmetric = true;
  const ColorScale s = make_color_scale({}, o);
  const ColorBar bar = color_bar_legend(ColorMap::Viridis, s, "mean curvature H");
  const std::vector<std::uint8_t> rgb = rasterize_color_bar(bar);
  ASSERT_EQ(rgb.size(), size_t(bar.width) * bar.height * 3);
  auto pixel = [&](int x, int y) {
    const std::uint8_t* p = &rgb[3 * (size_t(y) * bar.width + x)];
    return std::array<std::uint8_t, 3>{p[0], p[1], p[2]};
  };
  const int x = (bar.bar_x0 + bar.bar_x1) / 2;
  EXPECT_EQ(pixel(x, bar.bar_top), color_map_color8(ColorMap::Viridis, 1.0));
  EXPECT_EQ(pixel(x, bar.bar_bottom), color_map_color8(ColorMap::Viridis, 0.0));
  const int mid = (bar.bar_top + bar.bar_bottom + 1) / 2;
  EXPECT_EQ(pixel(x, mid),
            color_map_color8(ColorMap::Viridis, double(bar.bar_bottom - mid) / (bar.bar_bottom - bar.bar_top)));
  ASSERT_EQ(bar.ticks.size(), 5u);
  EXPECT_EQ(bar.ticks.front().first, -2.0);
  EXPECT_EQ(bar.ticks[2].first, 0.0);
  EXPECT_EQ(bar.ticks.back().second, "2");
  // The title is drawn: some black pixels above the bar.
  int ink = 0;
  for (int y = 0; y < bar.bar_top; ++y)
    for (int xx = 0; xx < bar.width; ++xx) ink += pixel(xx, y) == std::array<std::uint8_t, 3>{0, 0, 0};
  EXPECT_GT(ink, 50);
  // On an image: round ticks -2 .. 2, the middle one exactly 0 for a symmetric range, with a
  // real minus sign (U+2212).
  const ColorBar on = color_bar_on_image(256, 256, ColorMap::CoolWarm, s, "H");
  ASSERT_EQ(on.ticks.size(), 5u);
  EXPECT_EQ(on.ticks[0].second, "\u22122");
  EXPECT_EQ(on.ticks[2].second, "0");
  EXPECT_EQ(on.ticks[4].second, "2");
  EXPECT_GT(on.bar_bottom, on.bar_top);
}

}  // namespace
