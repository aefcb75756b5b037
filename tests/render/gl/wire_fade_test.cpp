// Wire and cage at any density (RenderSettings::line_fade): a dense level in a small frame must
// not turn the surface black, while a coarse wire stays as visible as without fading. The same
// renders with fading off show the old black patch, so the measure can fail.
#include "gl_test_context.h"
#include "mesh/mesh_io.h"
#include "render/core/primitive_shapes.h"
#include "render/core/scene_geometry.h"
#include "render/gl/renderer.h"

#include <gtest/gtest.h>

using namespace subdiv;
using namespace subdiv::render;

namespace {

// Mean luminance (0..255) of the central square (half the frame: on the box).
double centre_luminance(const Image& img) {
  double sum = 0;
  int n = 0;
  for (int y = img.height / 4; y < 3 * img.height / 4; ++y)
    for (int x = img.width / 4; x < 3 * img.width / 4; ++x, ++n) {
      const std::uint8_t* p = &img.rgba[4 * (size_t(y) * img.width + x)];
      sum += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    }
  return sum / n;
}

// How much the wire darkens the box: 1 - wired / plain luminance.
double darkening(int level, int size, bool fade) {
  const Mesh box_mesh = build_mesh(box(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)), "box");
  const SceneGeometry g = build_scene(box_mesh, SceneOptions{level});
  Renderer r;
  r.set_surface(g.surface);
  r.set_wire(g.wire);
  RenderSettings s;
  s.width = s.height = size;
  s.shadows.mode = ShadowMode::None;
  s.show_ground = false;
  s.line_fade = fade;
  const Camera c = Camera::framed(r.bounds(), 35, 20, 1);
  r.render(c, s);
  const double plain = centre_luminance(r.read_image());
  s.show_wire = true;
  r.render(c, s);
  return 1.0 - centre_luminance(r.read_image()) / plain;
}

TEST(WireFade, DenseLevelsStayReadableCoarseWireStays) {
  SUBDIV_REQUIRE_GL();
  // Level 5 in 96 x 96: 32 segments a cube face, about 2 pixels apart.
  const double dense_opaque = darkening(5, 96, false), dense_faded = darkening(5, 96, true);
  // Level 1 in 256 x 256: segments about 60 pixels long.
  const double coarse_opaque = darkening(1, 256, false), coarse_faded = darkening(1, 256, true);
  std::printf("darkening: dense %.3f opaque, %.3f faded; coarse %.3f opaque, %.3f faded\n", dense_opaque, dense_faded,
              coarse_opaque, coarse_faded);
  EXPECT_GT(dense_opaque, 0.5);  // the old black patch
  EXPECT_LT(dense_faded, 0.2);   // readable surface
  EXPECT_GT(coarse_faded, 0.02);  // a coarse wire is still drawn ...
  EXPECT_NEAR(coarse_faded, coarse_opaque, 0.15 * coarse_opaque);  // ... nearly as dark as before
}

}  // namespace

namespace {

// All panels share one background: a curvature frame (tone-mapped linearly) shows the same
// background pixels as a lit one (filmic); the sheet's curvature panel was lighter before.
TEST(WireFade, CurvatureAndLitFramesShareTheBackground) {
  SUBDIV_REQUIRE_GL();
  const Mesh box_mesh = build_mesh(box(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5)), "box");
  SceneOptions so{2};
  so.curvature = true;
  const SceneGeometry g = build_scene(box_mesh, so);
  Renderer r;
  r.set_surface(g.surface);
  RenderSettings s;
  s.width = s.height = 64;
  s.show_ground = false;
  const Camera c = Camera::framed(r.bounds(), 35, 20, 1);
  r.render(c, s);
  const Image lit = r.read_image();
  s.shading = Shading::Curvature;
  s.tone_map.curve = ToneMapCurve::Linear;
  s.field_label = g.field_label;
  r.render(c, s);
  const Image curv = r.read_image();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(int(lit.rgba[k]), int(curv.rgba[k]), 2) << "channel " << k;  // top left
}

}  // namespace
