// Regression: small renders compared with golden images in tests/data/golden/ with a
// per-pixel tolerance (llvmpipe is deterministic here, other drivers differ slightly).
// Regenerate after an intended change with SUBDIV_UPDATE_GOLDEN=1 (then inspect them).
#include "gl_test_context.h"
#include "mesh/mesh_io.h"
#include "render/core/primitive_shapes.h"
#include "render/gl/renderer.h"
#include "render/core/scene_geometry.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

using namespace subdiv;
using namespace subdiv::render;

namespace {

Mesh test_cube() {
  Polygons p = box(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5));
  p.points[7] = {0.9, 0.9, 0.9};  // pull one corner: no symmetry hides a flipped axis
  return build_mesh(p, "test cube");
}

EnvMap gradient_env() {
  EnvMap m;
  m.width = 64, m.height = 32;
  m.rgb.resize(size_t(m.width) * m.height * 3);
  for (int j = 0; j < m.height; ++j)
    for (int i = 0; i < m.width; ++i)
      m.set_texel(
          i, j,
          Eigen::Vector3f(0.2f + 1.5f * float(i) / m.width, 1.2f - float(j) / m.height, 0.4f + (i / 8 + j / 8) % 2));
  return m;
}

void check_golden(const std::string& name, const Image& img) {
  std::string path = subdiv::test::source_dir() + "/tests/data/golden/" + name + ".png";
  if (std::getenv("SUBDIV_UPDATE_GOLDEN")) {
    write_png(img, path);
    std::printf("updated %s\n", path.c_str());
    return;
  }
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " missing (SUBDIV_UPDATE_GOLDEN=1 writes it)";
  Image gold = read_png(path);
  ASSERT_EQ(gold.width, img.width);
  ASSERT_EQ(gold.height, img.height);
  size_t off = 0;
  double sum = 0;
  for (size_t i = 0; i < img.rgba.size(); ++i) {
    int d = std::abs(int(img.rgba[i]) - int(gold.rgba[i]));
    sum += d;
    off += d > 12;
  }
  double mean = sum / double(img.rgba.size());
  EXPECT_LE(double(off) / double(img.rgba.size()), 0.005) << name << ": " << off << " channel values differ by > 12";
  EXPECT_LT(mean, 1.0) << name << ": mean absolute difference " << mean;
}

Image render_cube(const SceneOptions& so, RenderSettings s, bool env = false) {
  Renderer r;
  Mesh mesh = test_cube();
  SceneGeometry g = build_scene(mesh, so);
  r.set_surface(g.surface);
  r.set_cage(g.cage);
  r.set_wire(g.wire);
  if (env) {
    EnvLightingOptions eo;
    eo.base_size = 32, eo.levels = 3, eo.supersample = 1;
    r.set_environment(gradient_env(), eo);
  }
  s.width = s.height = 128;
  s.field_label = g.field_label;
  Camera cam = Camera::framed(r.bounds(), 30.0f, 25.0f, 1.0f);
  r.render(cam, s);
  return r.read_image();
}

}  // namespace

TEST(GoldenImage, PhongPcfCage) {
  SUBDIV_REQUIRE_GL();
  RenderSettings s;
  s.show_cage = true;
  s.shadows.mode = ShadowMode::Pcf;
  check_golden("phong_pcf_cage", render_cube(SceneOptions{2}, s));
}

TEST(GoldenImage, HardShadowWireframe) {
  SUBDIV_REQUIRE_GL();
  RenderSettings s;
  s.show_wire = true;
  s.shadows.mode = ShadowMode::Hard;
  check_golden("hard_wire", render_cube(SceneOptions{1}, s));
}

TEST(GoldenImage, CurvatureWithColorBar) {
  SUBDIV_REQUIRE_GL();
  RenderSettings s;
  s.shading = Shading::Curvature;
  s.tone_map.curve = ToneMapCurve::Linear;
  SceneOptions so;
  so.curvature = true;
  so.grid = 8;
  check_golden("curvature_mean", render_cube(so, s));
}

TEST(GoldenImage, EnvGlossyAndMirror) {
  SUBDIV_REQUIRE_GL();
  RenderSettings s;
  s.shading = Shading::Env;
  s.shadows.mode = ShadowMode::Pcss;
  check_golden("env_pcss", render_cube(SceneOptions{3}, s, true));
  s.shading = Shading::Mirror;
  s.env_rotation_deg = 60.0f;
  check_golden("mirror_rotated", render_cube(SceneOptions{3}, s, true));
}
