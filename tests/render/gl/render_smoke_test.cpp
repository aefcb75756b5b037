// Smoke tests of the renderer under Mesa llvmpipe (EGL): every shading mode gives a
// non-blank image with the object where the camera puts it (checked against the sphere's
// analytic projection), and the shadow map is not redrawn for frames that do not need it.
#include "gl_test_context.h"
#include "render/core/primitive_shapes.h"
#include "render/gl/renderer.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace subdiv;
using namespace subdiv::render;

namespace {

SurfaceMesh test_sphere() {
  SurfaceMesh m = triangulate(uv_sphere(Vec3(0.3, 1.0, -0.2), 0.8, 24, 48));
  m.field.resize(m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) m.field[i] = m.positions[i].y - 1.0f;  // a signed field
  return m;
}

// Pixel (x, y) is the object: probe pass says so.
std::vector<char> object_mask(Renderer& r, const Camera& cam, RenderSettings s) {
  s.shadows.mode = ShadowMode::None;
  ShadowProbe p = r.probe_ground_shadows(cam, s);
  std::vector<char> m(p.pixels.size());
  for (size_t i = 0; i < m.size(); ++i) m[i] = p.pixels[i].w == ShadowProbe::kObject;
  return m;
}

}  // namespace

TEST(RenderSmoke, SphereProjectionMatchesCamera) {
  SUBDIV_REQUIRE_GL();
  Renderer r;
  r.set_surface(test_sphere());
  Camera cam = Camera::framed(r.bounds(), 30.0f, 15.0f, 1.0f);
  RenderSettings s;
  s.width = s.height = 160;
  auto mask = object_mask(r, cam, s);
  double area = 0, cx = 0, cy = 0;
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x)
      if (mask[size_t(y) * s.width + x]) area += 1, cx += x + 0.5, cy += y + 0.5;
  ASSERT_GT(area, 0);
  cx /= area, cy /= area;
  // The camera looks at the bounding-box centre = sphere centre: the silhouette is a circle
  // (slightly elliptical off-axis; here on-axis) of angular radius asin(r / d).
  double d = cam.absolute_distance();
  double r_img = std::tan(std::asin(0.8 / d)) / std::tan(glm::radians(cam.fov_y_deg) / 2) * s.height / 2;
  EXPECT_NEAR(cx, s.width / 2.0, 0.5);
  EXPECT_NEAR(cy, s.height / 2.0, 0.5);
  // Polygonal sphere: inscribed polygon area loss ~ (pi/48)^2 / 2 ~ 0.2%.
  EXPECT_NEAR(area / (M_PI * r_img * r_img), 1.0, 0.03);
}

TEST(RenderSmoke, EveryShadingModeDrawsTheObject) {
  SUBDIV_REQUIRE_GL();
  Renderer r;
  r.set_surface(test_sphere());
  Camera cam = Camera::framed(r.bounds(), -20.0f, 25.0f, 1.2f);
  RenderSettings s;
  s.width = s.height = 128;
  auto mask = object_mask(r, cam, s);
  for (Shading mode : {Shading::Phong, Shading::Curvature, Shading::Env, Shading::Mirror}) {
    s.shading = mode;
    r.render(cam, s);
    Image img = r.read_image();
    ASSERT_EQ(img.width, 128);
    // Non-blank: the object's pixels vary and differ from the background's mean.
    double obj_sum = 0, obj_sq = 0, bg_sum = 0, n_obj = 0, n_bg = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const auto* p = img.at(x, y);
        double l = (p[0] + p[1] + p[2]) / 3.0;
        if (mask[size_t(y) * img.width + x])
          obj_sum += l, obj_sq += l * l, n_obj += 1;
        else if (y < 10)
          bg_sum += l, n_bg += 1;  // top rows: background
      }
    double mean = obj_sum / n_obj, sd = std::sqrt(std::max(0.0, obj_sq / n_obj - mean * mean));
    EXPECT_GT(sd, 8.0) << "shading mode " << int(mode);
    EXPECT_GT(std::abs(mean - bg_sum / n_bg), 5.0) << "shading mode " << int(mode);
  }
}

TEST(RenderSmoke, ShadowMapRedrawnOnlyWhenLightOrGeometryChange) {
  SUBDIV_REQUIRE_GL();
  Renderer r;
  r.set_surface(test_sphere());
  Camera cam = Camera::framed(r.bounds());
  RenderSettings s;
  s.width = s.height = 64;
  s.shadows.map_size = 512;
  r.render(cam, s);
  EXPECT_EQ(r.shadow_map_redraws(), 1);
  cam.orbit(30.0f, 5.0f);  // camera only
  r.render(cam, s);
  EXPECT_EQ(r.shadow_map_redraws(), 1);
  s.light_azimuth_deg += 10.0f;  // light moved
  r.render(cam, s);
  EXPECT_EQ(r.shadow_map_redraws(), 2);
  r.set_surface(test_sphere());  // geometry changed
  r.render(cam, s);
  EXPECT_EQ(r.shadow_map_redraws(), 3);
}
