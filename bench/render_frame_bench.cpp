// Frame time of the renderer at 1024 x 1024 with PCF shadows and environment lighting, for
// spheres of about 10k, 100k and 1M triangles: median of 30 frames, camera orbiting (so
// every frame is really drawn) and the light fixed (so the shadow map, like the cube map
// and its prefiltering, is not redone per frame). Also the median with the light moving
// every frame (shadow map redrawn), and without MSAA. Prints a Markdown table.
#include "render/env_map.h"
#include "render/gl_context.h"
#include "render/primitive_shapes.h"
#include "render/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using namespace subdiv;
using namespace subdiv::render;

static double median_frame_ms(Renderer& r, Camera cam, RenderSettings s, bool move_light, int frames) {
  std::vector<double> t;
  r.render(cam, s);  // warm-up: shader compile, first shadow map
  for (int i = 0; i < frames; ++i) {
    cam.orbit(1.0f, 0.0f);
    if (move_light) s.light_azimuth_deg += 1.0f;
    glFinish();
    auto t0 = std::chrono::steady_clock::now();
    r.render(cam, s);
    glFinish();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

int main(int argc, char** argv) {
  HeadlessContext ctx;
  std::printf("renderer: %s\n\n", gl_description().c_str());
  // Usage: render_frame_bench [env.hdr] [--frames N] [--tris 10000,100000,1000000]
  std::string env_path = std::string(SUBDIV_SHARED_DIR) + "/envmaps/lebombo_1k.hdr";
  int frames = 30;
  std::vector<int> targets = {10000, 100000, 1000000};
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--frames" && i + 1 < argc) {
      frames = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--tris" && i + 1 < argc) {
      targets.clear();
      std::string list = argv[++i];
      for (size_t p = 0; p < list.size();) {
        size_t q = list.find(',', p);
        if (q == std::string::npos) q = list.size();
        targets.push_back(std::atoi(list.substr(p, q - p).c_str()));
        p = q + 1;
      }
    } else {
      env_path = a;
    }
  }
  Renderer r;
  bool env = std::filesystem::exists(env_path);
  if (env) r.set_environment(load_env_map(env_path));
  RenderSettings s;
  s.width = s.height = 1024;
  s.shading = env ? Shading::Env : Shading::Phong;
  s.shadows.mode = ShadowMode::Pcf;
  s.shadows.map_size = 2048;
  std::printf("| triangles | 4x MSAA: frame (ms) | fps | light moving (ms) | no MSAA: frame (ms) | fps |\n"
              "|---:|---:|---:|---:|---:|---:|\n");
  for (int target : targets) {
    // uv_sphere(rings, 2 rings) has about 4 rings^2 triangles.
    int rings = int(std::lround(std::sqrt(target / 4.0)));
    r.set_surface(triangulate(uv_sphere(Vec3(0, 1, 0), 1.0, rings, 2 * rings)));
    Camera cam = Camera::framed(r.bounds());
    s.samples = 4;
    double fixed = median_frame_ms(r, cam, s, false, frames);
    double moving = median_frame_ms(r, cam, s, true, frames);
    s.samples = 1;
    double single = median_frame_ms(r, cam, s, false, frames);
    std::printf("| %zu | %.1f | %.1f | %.1f | %.1f | %.1f |\n", r.n_triangles(), fixed, 1000.0 / fixed, moving, single,
                1000.0 / single);
    std::fflush(stdout);
  }
  std::printf("\n%s shading, PCF shadows (2048^2 map), filmic tone map; median of %d frames.\n",
              env ? "environment (SH diffuse + prefiltered glossy)" : "Blinn-Phong (no env map found)", frames);
  return 0;
}
