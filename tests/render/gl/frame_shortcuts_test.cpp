// The renderer's per-frame shortcuts against the direct computation they replace:
//   * the baked ground visibility (render/gl/ground_bake.h) against the shadow-map filter
//     evaluated at every ground pixel, for hard / PCF / PCSS and a low and a high light;
//   * deferred object shading (one shade a pixel from the G-buffer) against forward
//     shading, without MSAA (where both shade the same point: near-identical) and with 4x
//     MSAA (coverage copy: differs only along edges);
//   * the bake is redone when the light or the shadow filter changes, not for the camera
//     or the environment.
#include "gl_test_context.h"
#include "render/core/primitive_shapes.h"
#include "render/gl/renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

using namespace subdiv;
using namespace subdiv::render;

namespace {

struct Diff {
  double mean = 0, frac_off = 0;  // mean |difference| (8-bit), fraction of values off by > 12
  size_t n = 0;
};

// Compares two 8-bit renders over the pixels where `which` says (from the probe pass).
Diff compare(const Image& a, const Image& b, const ShadowProbe& p, float which_min, float which_max) {
  Diff d;
  size_t off = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      float w = p.pixels[size_t(y) * p.width + x].w;
      if (w < which_min || w > which_max) continue;
      for (int c = 0; c < 3; ++c) {
        int e = std::abs(int(a.at(x, y)[c]) - int(b.at(x, y)[c]));
        d.mean += e, off += e > 12, d.n += 1;
      }
    }
  if (d.n) d.mean /= double(d.n), d.frac_off = double(off) / double(d.n);
  return d;
}

Renderer& scene(Renderer& r) {
  // A sphere and a box above the ground: curved and straight shadow edges.
  Polygons p = uv_sphere(Vec3(-0.6, 1.0, 0.0), 0.6, 32, 64);
  Polygons b = box(Vec3(0.3, 0.0, -0.4), Vec3(1.1, 0.9, 0.4));
  SurfaceMesh m = triangulate(p), mb = triangulate(b);
  compute_vertex_normals(m);
  uint32_t base = uint32_t(m.positions.size());
  for (size_t i = 0; i < mb.positions.size(); ++i) m.positions.push_back(mb.positions[i]);
  compute_vertex_normals(mb);
  for (const auto& n : mb.normals) m.normals.push_back(n);
  for (uint32_t t : mb.triangles) m.triangles.push_back(base + t);
  r.set_surface(m);
  return r;
}

}  // namespace

TEST(FrameShortcuts, BakedGroundMatchesPerPixelShadows) {
  SUBDIV_REQUIRE_GL();
  Renderer r;
  scene(r);
  Camera cam = Camera::framed(r.bounds(), 20.0f, 35.0f, 1.3f);
  RenderSettings s;
  s.width = s.height = 256;
  s.samples = 1;
  for (float elevation : {25.0f, 60.0f})
    for (ShadowMode mode : {ShadowMode::Hard, ShadowMode::Pcf, ShadowMode::Pcss}) {
      s.light_elevation_deg = elevation;
      s.shadows.mode = mode;
      ShadowProbe probe = r.probe_ground_shadows(cam, s);
      s.ground_bake_size = 0;
      r.render(cam, s);
      Image direct = r.read_image();
      s.ground_bake_size = 1024;
      r.render(cam, s);
      Image baked = r.read_image();
      // Ground pixels (probe w = visibility in [0, 1]); the shadowed ones on their own too.
      Diff all = compare(direct, baked, probe, 0.0f, 1.0f), dark = compare(direct, baked, probe, 0.0f, 0.5f);
      SCOPED_TRACE("light elevation " + std::to_string(elevation) + ", shadow mode " + std::to_string(int(mode)));
      ASSERT_GT(dark.n, 300u);  // the scene does cast shadows on the ground
      // Measured: mean <= 0.07 (all) / 0.41 (shadowed), <= 0.04% off by > 12.
      EXPECT_LT(all.mean, 0.25);
      EXPECT_LT(all.frac_off, 0.002);
      EXPECT_LT(dark.mean, 1.0);
    }
}

TEST(FrameShortcuts, DeferredShadingMatchesForward) {
  SUBDIV_REQUIRE_GL();
  Renderer r;
  scene(r);
  Camera cam = Camera::framed(r.bounds(), -30.0f, 20.0f, 1.0f);
  RenderSettings s;
  s.width = s.height = 200;
  s.shadows.mode = ShadowMode::Pcf;
  ShadowProbe probe = r.probe_ground_shadows(cam, s);
  for (Shading mode : {Shading::Phong, Shading::Curvature, Shading::Env, Shading::Mirror})
    for (int samples : {1, 4}) {
      s.shading = mode;
      s.samples = samples;
      s.deferred_shading = false;
      r.render(cam, s);
      Image forward = r.read_image();
      s.deferred_shading = true;
      r.render(cam, s);
      Image deferred = r.read_image();
      Diff obj = compare(forward, deferred, probe, ShadowProbe::kObject, ShadowProbe::kObject);
      Diff whole = compare(forward, deferred, probe, -10.0f, 10.0f);
      SCOPED_TRACE("shading " + std::to_string(int(mode)) + ", samples " + std::to_string(samples));
      ASSERT_GT(obj.n, 3000u);
      // One sample: the same surface point, normal stored as half floats (measured mean
      // <= 0.005). 4x MSAA: edges take a neighbour's colour (measured mean <= 0.06, <= 0.12%
      // of the image's values off by > 12).
      EXPECT_LT(obj.mean, samples == 1 ? 0.05 : 0.3);
      EXPECT_LT(obj.frac_off, samples == 1 ? 0.0002 : 0.003);
      EXPECT_LT(whole.frac_off, samples == 1 ? 0.0002 : 0.004);
    }
}

TEST(FrameShortcuts, GroundBakeRedoneOnlyWhenShadowsChange) {
  SUBDIV_REQUIRE_GL();
  Renderer r;
  scene(r);
  Camera cam = Camera::framed(r.bounds());
  RenderSettings s;
  s.width = s.height = 64;
  s.shadows.map_size = 512;
  s.ground_bake_size = 256;
  r.render(cam, s);
  EXPECT_EQ(r.ground_bakes(), 1);
  cam.orbit(40.0f, 10.0f);
  s.env_rotation_deg = 90.0f;
  s.env_intensity = 0.5f;
  r.render(cam, s);
  EXPECT_EQ(r.ground_bakes(), 1);  // camera and environment: nothing to redo
  s.light_azimuth_deg += 5.0f;
  r.render(cam, s);
  EXPECT_EQ(r.ground_bakes(), 2);
  s.shadows.pcf_radius_texels = 4.0f;
  r.render(cam, s);
  EXPECT_EQ(r.ground_bakes(), 3);
  s.shadows.mode = ShadowMode::None;  // no shadows: no bake
  r.render(cam, s);
  EXPECT_EQ(r.ground_bakes(), 3);
}
