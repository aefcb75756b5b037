// The on-image colour bar lies in a margin band the object does not cover (issue 14,
// requirement 3): a curvature render of Spot (whose horns the old title box covered) has no
// object pixel in the band, the object is centred in the part left of it, and the band shows
// the bar's colours and the labels' ink, set in the TrueType label font.
#include "gl_test_context.h"
#include "mesh/mesh_io.h"
#include "render/core/color_bar.h"
#include "render/core/scene_geometry.h"
#include "render/gl/renderer.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace subdiv;
using namespace subdiv::render;

namespace {

struct Mask {
  int width = 0, height = 0;
  std::vector<char> object;
  int count = 0, in_band = 0, x_min = 1 << 30, x_max = -1;
};

Mask object_mask(Renderer& r, const Camera& cam, RenderSettings s, int band_x0) {
  s.shadows.mode = ShadowMode::None;
  const ShadowProbe p = r.probe_ground_shadows(cam, s);
  Mask m;
  m.width = p.width, m.height = p.height;
  m.object.resize(p.pixels.size());
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const bool on = p.pixels[size_t(y) * p.width + x].w == ShadowProbe::kObject;
      m.object[size_t(y) * p.width + x] = on;
      if (!on) continue;
      ++m.count, m.in_band += x >= band_x0;
      m.x_min = std::min(m.x_min, x), m.x_max = std::max(m.x_max, x);
    }
  return m;
}

std::string spot_path() {
  const std::string shared = subdiv::test::shared_dir();
  return shared.empty() ? "" : shared + "/models/meshes/spot_control_mesh.obj";
}

}  // namespace

TEST(LegendMargin, SpotCurvatureRenderLeavesTheBarsBandFree) {
  SUBDIV_REQUIRE_GL();
  const std::string path = spot_path();
  if (path.empty() || !std::filesystem::exists(path)) GTEST_SKIP() << "shared models not found (SUBDIV_SHARED_DIR)";
  Renderer r;
  SceneOptions so;
  so.curvature = true;
  so.level = 2;
  SceneGeometry g = build_scene(read_mesh(path), so);
  r.set_surface(g.surface);
  RenderSettings s;
  s.width = s.height = 320;
  s.shading = Shading::Curvature;
  s.tone_map.curve = ToneMapCurve::Linear;
  s.field_label = g.field_label;
  s.samples = 1;
  const int band_x0 = s.width - color_bar_margin(s.width, s.height, s.field_label);
  EXPECT_FLOAT_EQ(view_aspect(s), float(band_x0) / float(s.height));
  // Framed as `render` frames (to the frame's aspect, then shrunk into the view), to the view's
  // aspect (filling it), and closer than the default (the margin still stays free: the view is
  // off-axis, not clipped, but Spot at 0.8 fits the view).
  for (float aspect : {1.0f, view_aspect(s)}) {
    for (float distance : {1.0f, 0.8f}) {
      Camera cam = Camera::framed(r.bounds(), 150.0f, 15.0f, distance, aspect);
      const Mask m = object_mask(r, cam, s, band_x0);
      ASSERT_GT(m.count, 2000) << "aspect " << aspect << " distance " << distance;
      EXPECT_EQ(m.in_band, 0) << "aspect " << aspect << " distance " << distance << ": object pixels in the band";
      // Centred in the view: the bounding-box centre projects to its middle.
      EXPECT_NEAR(0.5 * (m.x_min + m.x_max), 0.5 * band_x0, 0.12 * band_x0);
    }
  }
  // Without the bar the view is the whole frame again.
  RenderSettings plain = s;
  plain.show_color_bar = false;
  EXPECT_FLOAT_EQ(view_aspect(plain), 1.0f);
  Camera cam = Camera::framed(r.bounds(), 150.0f, 15.0f, 1.0f, 1.0f);
  const Mask whole = object_mask(r, cam, plain, band_x0);
  EXPECT_NEAR(0.5 * (whole.x_min + whole.x_max), 0.5 * s.width, 0.12 * s.width);  // centred in the frame

  // The image: the bar shows the colour map, its labels are dark ink right of it in the band.
  s.color_map = ColorMap::CoolWarm;
  r.render(cam, s);
  const Image img = r.read_image();
  const ColorBar bar = color_bar_on_image(s.width, s.height, ColorMap::CoolWarm, r.auto_field_scale(), s.field_label);
  EXPECT_EQ(bar.margin_x0, band_x0);
  const int x = (bar.bar_x0 + bar.bar_x1) / 2;
  for (int y : {bar.bar_top + 2, (bar.bar_top + bar.bar_bottom) / 2, bar.bar_bottom - 2}) {
    const double t = double(bar.bar_bottom - y) / double(bar.bar_bottom - bar.bar_top);
    const auto want = color_map_color8(ColorMap::CoolWarm, t);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(int(img.at(x, y)[k]), int(want[size_t(k)]), 6) << "row " << y;
  }
  int ink = 0;
  for (int y = bar.bar_top; y <= bar.bar_bottom; ++y)
    for (int xx = bar.bar_x1 + 2; xx < s.width; ++xx) {
      const std::uint8_t* p = img.at(xx, y);
      ink += p[0] < 100 && p[1] < 100 && p[2] < 100;
    }
  EXPECT_GT(ink, 60) << "tick labels";
}
