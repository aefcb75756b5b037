// Mirror reflection: the pixel at a mirror sphere's centre reflects the ray straight back to
// the eye, so its radiance must equal the environment's cube-map texel (bilinear, level 0)
// in the direction of the eye, for several view directions and environment rotations.
#include "gl_test_context.h"
#include "render/core/env_map.h"
#include "render/core/primitive_shapes.h"
#include "render/gl/renderer.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace subdiv;
using namespace subdiv::render;

namespace {

// GL 4.5 table 8.19 face selection, then bilinear filtering of level 0 (directions used
// here stay away from face edges, where GL's seamless filtering would differ).
Eigen::Vector3f cube_lookup(const CubeMap& c, const glm::vec3& d) {
  glm::vec3 a = glm::abs(d);
  int face;
  float sc, tc, ma;
  if (a.x >= a.y && a.x >= a.z)
    face = d.x > 0 ? 0 : 1, ma = a.x, sc = d.x > 0 ? -d.z : d.z, tc = -d.y;
  else if (a.y >= a.z)
    face = d.y > 0 ? 2 : 3, ma = a.y, sc = d.x, tc = d.y > 0 ? d.z : -d.z;
  else
    face = d.z > 0 ? 4 : 5, ma = a.z, sc = d.z > 0 ? d.x : -d.x, tc = -d.y;
  float s = 0.5f * (sc / ma + 1.0f), t = 0.5f * (tc / ma + 1.0f);
  float x = s * float(c.size) - 0.5f, y = t * float(c.size) - 0.5f;
  int i0 = int(std::floor(x)), j0 = int(std::floor(y));
  float fx = x - float(i0), fy = y - float(j0);
  auto tex = [&](int i, int j) { return c.texel(face, std::clamp(i, 0, c.size - 1), std::clamp(j, 0, c.size - 1)); };
  return (1 - fy) * ((1 - fx) * tex(i0, j0) + fx * tex(i0 + 1, j0)) +
         fy * ((1 - fx) * tex(i0, j0 + 1) + fx * tex(i0 + 1, j0 + 1));
}

EnvMap synthetic_env() {
  EnvMap m;
  m.width = 256, m.height = 128;
  m.rgb.resize(size_t(m.width) * m.height * 3);
  for (int j = 0; j < m.height; ++j)
    for (int i = 0; i < m.width; ++i) {
      double theta = M_PI * (j + 0.5) / m.height, phi = 2 * M_PI * ((i + 0.5) / m.width - 0.5);
      m.set_texel(i, j,
                  Eigen::Vector3f(float(1.0 + 0.6 * std::sin(2 * phi) * std::sin(theta)),
                                  float(0.8 + 0.5 * std::cos(theta)), float(0.5 + 0.4 * std::cos(phi))));
    }
  return m;
}

void check_centre_pixels(const EnvMap& env, float tolerance) {
  Renderer r;
  // Poles on +-z, so the view along z looks straight at a pole vertex.
  Polygons p = uv_sphere(Vec3(0, 0, 0), 1.0, 64, 128);
  for (auto& q : p.points) q = {q[0], q[2], -q[1]};
  r.set_surface(triangulate(p));
  EnvLightingOptions eo;
  eo.base_size = 64, eo.levels = 3, eo.supersample = 1;
  r.set_environment(env, eo);
  const CubeMap& level0 = r.environment().prefiltered().levels[0];
  RenderSettings s;
  s.width = s.height = 129;  // odd: the centre pixel's centre is on the view axis
  s.samples = 1;
  s.shading = Shading::Mirror;
  s.show_ground = false;
  s.shadows.mode = ShadowMode::None;
  float max_rel = 0.0f;
  struct View {
    float az, el, rot;
  };
  for (View v : {View{0, 0, 0}, View{70, 20, 0}, View{200, -15, 0}, View{0, 0, 90}, View{130, 30, -45}}) {
    Camera cam = Camera::framed(r.bounds(), v.az, v.el, 1.0f);
    s.env_rotation_deg = v.rot;
    r.render(cam, s);
    FloatImage hdr = r.read_hdr();
    const float* px = hdr.at(64, 64);
    glm::vec3 to_eye = glm::normalize(cam.eye() - cam.target);
    // Radiance from d after rotating by a came from R_y(-a) d before (env_map.h).
    float a = -glm::radians(v.rot);
    glm::vec3 d(std::cos(a) * to_eye.x + std::sin(a) * to_eye.z, to_eye.y,
                -std::sin(a) * to_eye.x + std::cos(a) * to_eye.z);
    Eigen::Vector3f ref = cube_lookup(level0, d);
    for (int c = 0; c < 3; ++c)
      max_rel = std::max(max_rel, std::abs(px[c] - ref[c]) / std::max(1.0f, std::abs(ref[c])));
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(px[c], ref[c], tolerance * std::max(1.0f, std::abs(ref[c])))
          << "view az " << v.az << " el " << v.el << " rotation " << v.rot << " channel " << c;
  }
  std::printf("mirror centre pixels: max relative error %.4f%%\n", 100.0 * max_rel);
}

}  // namespace

TEST(Mirror, CentrePixelEqualsSyntheticEnvTexel) {
  SUBDIV_REQUIRE_GL();
  check_centre_pixels(synthetic_env(), 0.01f);
}

TEST(Mirror, CentrePixelEqualsSharedEnvTexel) {
  SUBDIV_REQUIRE_GL();
  SUBDIV_REQUIRE_SHARED();
  // A real photograph has texel-scale detail: a little more tolerance for the sphere's
  // normal varying across the centre pixel.
  check_centre_pixels(load_env_map(subdiv::test::shared_dir() + "/envmaps/lebombo_1k.hdr"), 0.03f);
}
