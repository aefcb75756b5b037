// Shadow artefacts against ray tracing (render/core/shadow_reference.h), on the object's own
// shadows (the probe pass with_object), the measurements of docs/RENDERING.md ("Shadows"):
//   * pattern energy: the key light's diffuse factor max(N.L, 0) * visibility, minus the same
//     with Embree's visibility (a disc light of the same size for PCSS, 256 rays; one ray for
//     hard and PCF), high-pass filtered (the residual minus its 5x5 box mean) and RMS over the
//     pixels the reference shadows (visibility < 0.98) with N.L >= 0.1. Low-frequency
//     differences (PCSS's penumbra estimate) cancel in the high pass; a dither or checker
//     pattern of the filter does not.
//   * leaks: pixels lit by the shadow map (visibility > 0.5) where the reference has umbra
//     (< 0.02), with no pixel within 2 darker than the reference (a shifted or softened edge
//     errs both ways; a leak only one way); acne the same the other way round.
// Old code (16-tap Poisson disc, 4-tap early out, IGN rotation, closed meshes drawing their
// back faces unbiased) against the new, measured on llvmpipe: Spot PCSS pattern 0.2045 ->
// 0.024, leaks 379 -> 0; the sharp genus-2 block leaks hard 27 -> 5, PCF 70 -> 2, PCSS 126 -> 0.
// Scenes: Spot (../shared) at level 3, the docs' light; models/genus2.obj (a block with two
// holes) with every edge infinitely sharp at level 3: shadows along its creases.
#include "gl_test_context.h"
#include "mesh/mesh_io.h"
#include "render/core/scene_geometry.h"
#include "render/core/shadow_reference.h"
#include "render/gl/renderer.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

using namespace subdiv;
using namespace subdiv::render;

namespace {

struct Artifacts {
  double pattern = 0;  // RMS of the high-passed residual over `region` pixels
  size_t region = 0;   // shadowed / penumbra pixels with a full 5x5 window on the lit object
  size_t leaks = 0;    // lit pixels in the reference's umbra, no pixel within 2 darker than the reference
  size_t umbra = 0;    // pixels of the reference's umbra facing the light
  size_t acne = 0;     // shadowed pixels where the reference is fully lit, none within 2 lighter
  size_t lit = 0;      // pixels where the reference is fully lit
};

struct Scene {
  SurfaceMesh surface;
  Camera camera;
  float light_az = 0, light_el = 0;
};

// Per-pixel fields of one probe: diffuse factor with the shadow map and with rays.
struct Fields {
  int w = 0, h = 0;
  std::vector<float> gl, ref, ref_vis, ndl;  // ndl < -1: not on the object
};

Fields probe(const Scene& sc, RenderSettings s) {
  Renderer r;
  r.set_surface(sc.surface);
  s.light_azimuth_deg = sc.light_az, s.light_elevation_deg = sc.light_el;
  ShadowProbe p = r.probe_ground_shadows(sc.camera, s, true);
  Fields f;
  f.w = p.width, f.h = p.height;
  size_t n = p.pixels.size();
  f.gl.assign(n, 0.0f), f.ref.assign(n, 0.0f), f.ref_vis.assign(n, 1.0f), f.ndl.assign(n, -2.0f);
  const glm::vec3 L = glm::normalize(s.to_light());
  const float eps = 2e-4f * r.surface_bounds().radius();
  std::vector<glm::vec3> points;
  std::vector<size_t> index;
  for (size_t i = 0; i < n; ++i) {
    if (p.normals[i].w != 1.0f) continue;
    glm::vec3 N(p.normals[i]);
    f.ndl[i] = glm::dot(N, L);
    f.gl[i] = std::max(f.ndl[i], 0.0f) * p.pixels[i].w;
    points.push_back(glm::vec3(p.pixels[i]) + eps * N), index.push_back(i);
  }
  RayShadowReference rays(r.surface());
  float size = s.shadows.mode == ShadowMode::Pcss ? s.shadows.light_size : 0.0f;
  std::vector<float> vis = rays.visibility(points, L, size, 256, eps);
  for (size_t k = 0; k < index.size(); ++k) {
    size_t i = index[k];
    f.ref_vis[i] = vis[k];
    f.ref[i] = std::max(f.ndl[i], 0.0f) * vis[k];
  }
  return f;
}

// Pattern energy over the shadowed / penumbra pixels; leaks and acne are one-sided errors:
// no opposite error within 2 pixels (a shifted or softened edge errs both ways).
Artifacts measure(const Fields& f, std::vector<char>* marks = nullptr) {
  Artifacts a;
  if (marks) marks->assign(f.gl.size(), 0);
  auto on = [&](int x, int y) { return x >= 0 && y >= 0 && x < f.w && y < f.h && f.ndl[size_t(y) * f.w + x] >= -1.0f; };
  double sum2 = 0;
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x) {
      size_t i = size_t(y) * f.w + x;
      if (!on(x, y) || f.ndl[i] < 0.1f) continue;
      bool full = true;
      double mean = 0, lo = 0, hi = 0;  // residual: mean, min, max over the 5x5 window
      for (int dy = -2; dy <= 2 && full; ++dy)
        for (int dx = -2; dx <= 2 && full; ++dx) {
          full = on(x + dx, y + dy);
          if (!full) break;
          size_t j = size_t(y + dy) * f.w + (x + dx);
          double r = f.gl[j] - f.ref[j];
          mean += r, lo = std::min(lo, r), hi = std::max(hi, r);
        }
      if (!full) continue;
      if (f.ref_vis[i] < 0.98f) {
        double hp = (f.gl[i] - f.ref[i]) - mean / 25.0;
        sum2 += hp * hp, ++a.region;
      }
      bool gl_lit = f.gl[i] > 0.5f * f.ndl[i];
      bool leak = f.ref_vis[i] < 0.02f && gl_lit && lo > -0.1, acne = f.ref_vis[i] > 0.98f && !gl_lit && hi < 0.1;
      a.umbra += f.ref_vis[i] < 0.02f, a.leaks += leak;
      a.lit += f.ref_vis[i] > 0.98f, a.acne += acne;
      if (marks) (*marks)[i] = leak ? 1 : acne ? 2 : 0;
    }
  a.pattern = a.region ? std::sqrt(sum2 / double(a.region)) : 0.0;
  return a;
}

// SUBDIV_SHADOW_DUMP=DIR: writes DIR/NAME-MODE.png, the shadow-map factor (left), the ray
// traced one (middle) and the residual (right, grey = 0, x2; leaks red, acne blue).
void dump(const Fields& f, const std::vector<char>& marks, const std::string& name, ShadowMode mode) {
  const char* dir = std::getenv("SUBDIV_SHADOW_DUMP");
  if (!dir) return;
  Image img(3 * f.w, f.h);
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x) {
      size_t i = size_t(y) * f.w + x;
      bool on = f.ndl[i] >= -1.0f;
      float v[3] = {f.gl[i], f.ref[i], 0.5f + 2.0f * (f.gl[i] - f.ref[i])};
      for (int k = 0; k < 3; ++k) {
        auto c = std::uint8_t(std::lround(255.0f * std::clamp(on ? v[k] : 0.15f, 0.0f, 1.0f)));
        std::uint8_t* px = img.at(k * f.w + x, y);
        px[0] = px[1] = px[2] = c, px[3] = 255;
        if (k == 2 && marks[i]) px[0] = marks[i] == 1 ? 255 : 0, px[1] = 0, px[2] = marks[i] == 2 ? 255 : 0;
      }
    }
  write_png(img, std::string(dir) + "/" + name + "-" + std::to_string(int(mode)) + ".png");
}

Artifacts run(const Scene& sc, ShadowMode mode, const char* name, int width = 512, int height = 384) {
  RenderSettings s;
  s.width = width, s.height = height;
  s.shadows.mode = mode;
  Fields f = probe(sc, s);
  std::vector<char> marks;
  Artifacts a = measure(f, &marks);
  dump(f, marks, name, mode);
  std::printf("%s, mode %d: pattern energy %.4f over %zu px; leaks %zu of %zu umbra px; acne %zu of %zu lit px\n",
              name, int(mode), a.pattern, a.region, a.leaks, a.umbra, a.acne, a.lit);
  return a;
}

Scene spot() {
  Scene sc;
  Mesh m = read_mesh(test::shared_dir() + "/models/meshes/spot_control_mesh.obj");
  sc.surface = build_scene(m, SceneOptions{3}).surface;
  Bounds b;
  b.min = b.max = sc.surface.positions.front();
  for (const auto& p : sc.surface.positions) b.min = glm::min(b.min, p), b.max = glm::max(b.max, p);
  // The docs' view (150, 25) closer: the neck, the ear's shadow on the head, the legs.
  sc.camera = Camera::framed(b, 150.0f, 25.0f, 0.55f);
  sc.light_az = 60.0f, sc.light_el = 40.0f;
  return sc;
}

// The block with two holes, every edge infinitely sharp: at level 3 still the polyhedron,
// its normals bent only in the strips of faces along the creases.
Scene holes() {
  Scene sc;
  Mesh m = read_mesh(test::model("genus2.obj"));
  m.edge_sharpness.assign(m.n_edges(), kInfiniteSharpness);
  sc.surface = build_scene(m, SceneOptions{3}).surface;
  Bounds b;
  b.min = b.max = sc.surface.positions.front();
  for (const auto& p : sc.surface.positions) b.min = glm::min(b.min, p), b.max = glm::max(b.max, p);
  sc.camera = Camera::framed(b, 20.0f, 50.0f, 0.6f);
  sc.light_az = -30.0f, sc.light_el = 35.0f;
  return sc;
}

}  // namespace

TEST(ShadowArtifacts, PcssSelfShadowHasNoPattern) {
  SUBDIV_REQUIRE_GL();
  SUBDIV_REQUIRE_SHARED();
  Artifacts a = run(spot(), ShadowMode::Pcss, "spot");
  ASSERT_GT(a.region, 2000u);  // the self-shadow is in view
  EXPECT_LT(a.pattern, 0.06);  // old code 0.2045, new 0.024
  EXPECT_LE(a.leaks, 5u);      // old 379 (the dither's lit pixels), new 0
  EXPECT_LE(a.acne, 10u);
}

TEST(ShadowArtifacts, NoLightLeaksIntoCreases) {
  SUBDIV_REQUIRE_GL();
  Scene sc = holes();
  for (ShadowMode m : {ShadowMode::Hard, ShadowMode::Pcf, ShadowMode::Pcss}) {
    Artifacts a = run(sc, m, "genus2_sharp");
    ASSERT_GT(a.umbra, 1000u);
    EXPECT_LE(a.leaks, 12u) << "mode " << int(m);  // old 27 / 70 / 126, new 5 / 2 / 0
    EXPECT_LE(a.acne, 10u) << "mode " << int(m);   // new 4
    if (m == ShadowMode::Pcss) {
      EXPECT_LT(a.pattern, 0.03);  // old 0.055, new 0.015
    }
  }
}

// Spot's hard and PCF shadows: regression bounds (old 24 / 10 leaks, new 19 / 5: the
// remaining ones sit on the horn's shadow edge, the map's resolution).
TEST(ShadowArtifacts, SpotHardAndPcfStayClean) {
  SUBDIV_REQUIRE_GL();
  SUBDIV_REQUIRE_SHARED();
  Scene sc = spot();
  for (ShadowMode m : {ShadowMode::Hard, ShadowMode::Pcf}) {
    Artifacts a = run(sc, m, "spot");
    ASSERT_GT(a.umbra, 1000u);
    EXPECT_LE(a.leaks, 30u) << "mode " << int(m);
    EXPECT_LE(a.acne, 10u) << "mode " << int(m);
    EXPECT_LT(a.pattern, 0.07) << "mode " << int(m);  // old 0.060 / 0.055, new 0.055 / 0.047
  }
}

// Frame time of a 1024x768 frame of the Spot view per shadow mode (median of 7, after two
// warm-up frames: the shadow map and the ground bake are cached, as in the viewer).
TEST(ShadowArtifactsLong, FrameTimes) {
  SUBDIV_REQUIRE_GL();
  SUBDIV_REQUIRE_SHARED();
  Scene sc = spot();
  Renderer r;
  r.set_surface(sc.surface);
  for (ShadowMode m : {ShadowMode::None, ShadowMode::Hard, ShadowMode::Pcf, ShadowMode::Pcss}) {
    RenderSettings s;
    s.width = 1024, s.height = 768;
    s.shadows.mode = m;
    s.light_azimuth_deg = sc.light_az, s.light_elevation_deg = sc.light_el;
    Camera cam = Camera::framed(r.bounds(), 150.0f, 25.0f, 0.8f);
    std::vector<double> ms;
    for (int k = 0; k < 9; ++k) {
      auto t0 = std::chrono::steady_clock::now();
      r.render(cam, s);
      Image img = r.read_image();
      auto t1 = std::chrono::steady_clock::now();
      if (k >= 2) ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    std::printf("frame 1024x768, shadows %d: median %.1f ms (min %.1f, max %.1f)\n", int(m), ms[ms.size() / 2], ms.front(),
                ms.back());
  }
}
