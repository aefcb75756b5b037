// Automatic exposure (Renderer::exposure_factor): real HDR maps of very different brightness
// give images that are neither washed out nor black; scaling all the light leaves the image
// unchanged; without it (auto_exposure off) the same scaling washes the image out, so the
// measure can fail; the default scene keeps exposure 1; --exposure multiplies.
#include "gl_test_context.h"
#include "mesh/mesh_io.h"
#include "render/core/env_map.h"
#include "render/core/primitive_shapes.h"
#include "render/core/scene_geometry.h"
#include "render/gl/renderer.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

using namespace subdiv;
using namespace subdiv::render;

namespace {

struct Exposure {
  double mean = 0, white = 0, black = 0;  // mean luminance 0..255; fractions of clipped pixels
};

// Over the pixels of the object and the ground: those equal in `img` and `without_background`
// (the same view without the map's background), or all pixels when that is null.
Exposure measure(const Image& img, const Image* without_background = nullptr) {
  Exposure e;
  const size_t n = size_t(img.width) * img.height;
  size_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = &img.rgba[4 * i];
    if (without_background && std::memcmp(p, &without_background->rgba[4 * i], 3) != 0) continue;
    const double y = 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    e.mean += y, ++count;
    e.white += p[0] >= 250 && p[1] >= 250 && p[2] >= 250;
    e.black += y < 5;
  }
  if (count) e.mean /= double(count), e.white /= double(count), e.black /= double(count);
  return e;
}

class ExposureScene {
 public:
  ExposureScene() {
    Polygons p = box(Vec3(-0.5, -0.5, -0.5), Vec3(0.5, 0.5, 0.5));
    const SceneGeometry g = build_scene(build_mesh(p, "box"), SceneOptions{3});
    r_.set_surface(g.surface);
  }
  Image render(const EnvMap* env, RenderSettings s) {
    if (env) {
      EnvLightingOptions eo;
      eo.base_size = 32, eo.levels = 3, eo.supersample = 1;
      r_.set_environment(*env, eo);
    }
    s.width = s.height = 96;
    s.shading = env ? Shading::Env : Shading::Phong;
    s.shadows.mode = ShadowMode::Pcf;
    r_.render(Camera::framed(r_.bounds(), 30.0f, 20.0f, 1.0f), s);
    return r_.read_image();
  }
  Renderer& renderer() { return r_; }

 private:
  Renderer r_;
};

EnvMap scaled(EnvMap m, float k) {
  for (float& x : m.rgb) x *= k;
  return m;
}

}  // namespace

TEST(Exposure, RealMapsAreNeitherWashedOutNorBlack) {
  SUBDIV_REQUIRE_GL();
  SUBDIV_REQUIRE_SHARED();
  ExposureScene scene;
  for (const char* name : {"studio_small_03_1k.hdr", "venice_sunset_1k.hdr", "lebombo_1k.hdr"}) {
    const EnvMap env = load_env_map(test::shared_dir() + "/envmaps/" + name);
    for (float k : {1.0f, 30.0f, 1.0f / 30.0f}) {  // and far brighter and dimmer versions of it
      const EnvMap m = scaled(env, k);
      RenderSettings s;
      const Image img = scene.render(&m, s);
      s.show_background_env = false;
      const Image other = scene.render(&m, s);  // the pixels that change are the map's background
      const Exposure e = measure(img, &other);
      std::printf("%s x %g: exposure %.3g, object and ground: mean %.1f, white %.3f, black %.3f\n", name, k,
                  scene.renderer().exposure_factor(s), e.mean, e.white, e.black);
      EXPECT_GT(e.mean, 50) << name << " x " << k;
      EXPECT_LT(e.mean, 210) << name << " x " << k;
      EXPECT_LT(e.white, 0.05) << name << " x " << k;
      EXPECT_LT(e.black, 0.05) << name << " x " << k;
    }
  }
}

TEST(Exposure, ScalingAllLightChangesNothingAndFixedExposureDoesNotHold) {
  SUBDIV_REQUIRE_GL();
  EnvMap sky;
  sky.width = 64, sky.height = 32;
  sky.rgb.resize(size_t(sky.width) * sky.height * 3);
  for (int j = 0; j < sky.height; ++j)
    for (int i = 0; i < sky.width; ++i)
      sky.set_texel(i, j, Eigen::Vector3f(0.3f + float(i) / sky.width, 1.2f - float(j) / sky.height, 0.6f));
  ExposureScene scene;
  RenderSettings s;
  const Image base = scene.render(&sky, s);
  const float factor = scene.renderer().exposure_factor(s);
  const EnvMap bright = scaled(sky, 8.0f);
  RenderSettings s8 = s;
  s8.light_intensity *= 8.0f;
  const Image same = scene.render(&bright, s8);
  double diff = 0;
  for (size_t i = 0; i < base.rgba.size(); ++i) diff += std::abs(int(base.rgba[i]) - int(same.rgba[i]));
  diff /= double(base.rgba.size());
  EXPECT_LT(diff, 0.5) << "mean channel difference";
  EXPECT_NEAR(scene.renderer().exposure_factor(s8), factor / 8.0f, 1e-5f * factor);
  s8.auto_exposure = false;
  const Exposure fixed = measure(scene.render(&bright, s8)), automatic = measure(base);
  std::printf("mean difference %.3f; fixed exposure x8: mean %.1f white %.3f (auto: %.1f, white %.3f)\n", diff,
              fixed.mean, fixed.white, automatic.mean, automatic.white);
  EXPECT_GT(fixed.white, 0.5);  // the measure sees a washed-out image
  EXPECT_LT(automatic.white, 0.05);
  // --exposure multiplies the automatic factor; the default scene (no map) keeps exposure 1.
  ExposureScene plain;
  RenderSettings d;
  plain.render(nullptr, d);
  EXPECT_FLOAT_EQ(plain.renderer().exposure_factor(d), 1.0f);
  d.tone_map.exposure = 2.0f;
  const Exposure brighter = measure(plain.render(nullptr, d));
  d.tone_map.exposure = 1.0f;
  EXPECT_GT(brighter.mean, measure(plain.render(nullptr, d)).mean + 10);
}
