// Shadow maps against ray tracing: the hard-shadow mask the shadow map gives on the ground
// (no filtering) agrees with an Embree ray-traced mask of the same scene, pixel by pixel.
#include "gl_test_context.h"
#include "render/core/primitive_shapes.h"
#include "render/gl/renderer.h"
#include "render/core/shadow_reference.h"

#include <gtest/gtest.h>

#include <cstdio>

using namespace subdiv;
using namespace subdiv::render;

namespace {

struct Agreement {
  double fraction = 0;  // of ground pixels
  size_t ground = 0, shadowed = 0;
  double iou = 0;  // intersection over union of the two shadow masks (ignores lit pixels)
};

Agreement compare_with_rays(const SurfaceMesh& object, ShadowMode mode, int map_size, float light_az, float light_el) {
  Renderer r;
  r.set_surface(object);
  Camera cam = Camera::framed(r.bounds(), 20.0f, 40.0f, 1.4f);
  RenderSettings s;
  s.width = s.height = 192;
  s.shadows.mode = mode;
  s.shadows.map_size = map_size;
  s.light_azimuth_deg = light_az, s.light_elevation_deg = light_el;
  ShadowProbe probe = r.probe_ground_shadows(cam, s);
  std::vector<glm::vec3> points;
  std::vector<float> vis;
  for (const auto& p : probe.pixels)
    if (p.w >= 0.0f) points.push_back(glm::vec3(p)), vis.push_back(p.w);
  RayShadowReference rays(object);
  auto occ = rays.occluded(points, s.to_light(), 1e-4f);
  Agreement a;
  a.ground = points.size();
  size_t agree = 0, both = 0, either = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    bool gl_lit = vis[i] > 0.5f;
    agree += gl_lit == !occ[i];
    a.shadowed += occ[i];
    both += !gl_lit && occ[i];
    either += !gl_lit || occ[i];
  }
  a.iou = either ? double(both) / double(either) : 1.0;
  a.fraction = a.ground ? double(agree) / double(a.ground) : 0.0;
  std::printf("shadow map %d, mode %d: %.3f%% of %zu ground pixels agree (%zu shadowed by rays), IoU %.4f\n", map_size,
              int(mode), 100.0 * a.fraction, a.ground, a.shadowed, a.iou);
  return a;
}

}  // namespace

TEST(ShadowMap, HardShadowOfSphereMatchesRayTracing) {
  SUBDIV_REQUIRE_GL();
  SurfaceMesh sphere = triangulate(uv_sphere(Vec3(0, 1.2, 0), 0.7, 32, 64));
  // The ground sits at the sphere's lowest point, so the shadow touches the contact point.
  Agreement a = compare_with_rays(sphere, ShadowMode::Hard, 2048, -35.0f, 55.0f);
  ASSERT_GT(a.ground, 10000u);
  ASSERT_GT(a.shadowed, 500u);  // the shadow is in view, not a trivial all-lit agreement
  EXPECT_GE(a.fraction, 0.99) << a.ground << " ground pixels, " << a.shadowed << " shadowed by rays";
  EXPECT_GE(a.iou, 0.98);  // also on the shadow itself, not only thanks to the lit majority
}

TEST(ShadowMap, HardShadowOfCubeMatchesRayTracing) {
  SUBDIV_REQUIRE_GL();
  Polygons cube = box(Vec3(-0.5, 0, -0.5), Vec3(0.5, 1, 0.5));
  SurfaceMesh m = triangulate(cube);
  Agreement a = compare_with_rays(m, ShadowMode::Hard, 2048, 60.0f, 35.0f);
  ASSERT_GT(a.shadowed, 500u);
  EXPECT_GE(a.fraction, 0.99) << a.ground << " ground pixels, " << a.shadowed << " shadowed by rays";
  EXPECT_GE(a.iou, 0.98);
}

TEST(ShadowMap, SmallMapAgreesLessThanLargeMap) {
  SUBDIV_REQUIRE_GL();
  SurfaceMesh sphere = triangulate(uv_sphere(Vec3(0, 1.2, 0), 0.7, 32, 64));
  Agreement small = compare_with_rays(sphere, ShadowMode::Hard, 64, -35.0f, 55.0f);
  Agreement large = compare_with_rays(sphere, ShadowMode::Hard, 2048, -35.0f, 55.0f);
  EXPECT_LT(small.fraction, large.fraction);
  EXPECT_LT(small.iou, large.iou);
}

TEST(ShadowMap, FilteredShadowsStayCloseToTheHardMask) {
  SUBDIV_REQUIRE_GL();
  SurfaceMesh sphere = triangulate(uv_sphere(Vec3(0, 1.2, 0), 0.7, 32, 64));
  // PCF and PCSS soften only the boundary: thresholded at 0.5 they still agree with rays on
  // nearly all ground pixels.
  EXPECT_GE(compare_with_rays(sphere, ShadowMode::Pcf, 2048, -35.0f, 55.0f).fraction, 0.98);
  EXPECT_GE(compare_with_rays(sphere, ShadowMode::Pcss, 2048, -35.0f, 55.0f).fraction, 0.95);
}
