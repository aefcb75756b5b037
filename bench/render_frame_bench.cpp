// Frame time of the renderer at 1024 x 1024 with PCF shadows and environment lighting, for
// spheres of about 10k, 100k and 1M triangles: median of 30 frames, camera orbiting (so
// every frame is really drawn) and the light fixed (so the shadow map, like the cube map
// and its prefiltering, is not redone per frame). Also the median with the light moving
// every frame (shadow map redrawn), and without MSAA. Prints a Markdown table, then the
// CPU time a frame summed over all threads (the shared VM's other load inflates wall time).
//
// Switches for finding where the time goes (each turns one feature off or changes it):
//   --frames N  --tris 10000,100000,1000000  --size PX  --shadows none|hard|pcf|pcss
//   --shading env|phong  --no-ground  --no-background  --forward (no deferred shading)
//   --no-bake (ground shadows filtered per pixel)  --stat min (fastest frame, not the median)
#include "render/core/env_map.h"
#include "render/gl/gl_context.h"
#include "render/core/primitive_shapes.h"
#include "render/gl/renderer.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

using namespace subdiv;
using namespace subdiv::render;

static bool g_use_min = false;  // --stat min: fastest frame (less sensitive to other load)

// CPU time of the process (all threads: the application's and llvmpipe's rasterisers).
static double cpu_ms() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct FrameTime {
  double wall = 0, cpu = 0;  // median (or fastest) wall-clock and CPU ms a frame
};

static FrameTime median_frame_ms(Renderer& r, Camera cam, RenderSettings s, bool move_light, int frames) {
  std::vector<double> t, c;
  r.render(cam, s);  // warm-up: shader compile, first shadow map
  for (int i = 0; i < frames; ++i) {
    cam.orbit(1.0f, 0.0f);
    if (move_light) s.light_azimuth_deg += 1.0f;
    glFinish();
    auto t0 = std::chrono::steady_clock::now();
    double c0 = cpu_ms();
    r.render(cam, s);
    glFinish();
    t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    c.push_back(cpu_ms() - c0);
  }
  std::sort(t.begin(), t.end());
  std::sort(c.begin(), c.end());
  return g_use_min ? FrameTime{t.front(), c.front()} : FrameTime{t[t.size() / 2], c[c.size() / 2]};
}

static std::vector<int> parse_list(const std::string& list) {
  std::vector<int> out;
  for (size_t p = 0; p < list.size();) {
    size_t q = list.find(',', p);
    if (q == std::string::npos) q = list.size();
    out.push_back(std::atoi(list.substr(p, q - p).c_str()));
    p = q + 1;
  }
  return out;
}

int main(int argc, char** argv) {
  HeadlessContext ctx;
  std::printf("renderer: %s\n\n", gl_description().c_str());
  std::string env_path = std::string(SUBDIV_SHARED_DIR) + "/envmaps/lebombo_1k.hdr";
  int frames = 30, size = 1024;
  std::vector<int> targets = {10000, 100000, 1000000};
  RenderSettings s;
  s.shadows.mode = ShadowMode::Pcf;
  s.shadows.map_size = 2048;
  bool phong = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    bool more = i + 1 < argc;
    if (a == "--frames" && more) {
      frames = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--tris" && more) {
      targets = parse_list(argv[++i]);
    } else if (a == "--size" && more) {
      size = std::max(16, std::atoi(argv[++i]));
    } else if (a == "--shadows" && more) {
      std::string m = argv[++i];
      s.shadows.mode = m == "none"   ? ShadowMode::None
                       : m == "hard" ? ShadowMode::Hard
                       : m == "pcss" ? ShadowMode::Pcss
                                     : ShadowMode::Pcf;
    } else if (a == "--shading" && more) {
      phong = std::string(argv[++i]) == "phong";
    } else if (a == "--no-ground") {
      s.show_ground = false;
    } else if (a == "--no-background") {
      s.show_background_env = false;
    } else if (a == "--forward") {
      s.deferred_shading = false;
    } else if (a == "--no-bake") {
      s.ground_bake_size = 0;
    } else if (a == "--stat" && more) {
      g_use_min = std::string(argv[++i]) == "min";
    } else {
      env_path = a;
    }
  }
  Renderer r;
  bool env = std::filesystem::exists(env_path);
  if (env) r.set_environment(load_env_map(env_path));
  s.width = s.height = size;
  s.shading = env && !phong ? Shading::Env : Shading::Phong;
  std::printf(
      "| triangles | 4x MSAA: frame (ms) | fps | light moving (ms) | no MSAA: frame (ms) | fps |\n"
      "|---:|---:|---:|---:|---:|---:|\n");
  std::vector<std::array<double, 4>> cpu_rows;
  for (int target : targets) {
    // uv_sphere(rings, 2 rings) has about 4 rings^2 triangles.
    int rings = int(std::lround(std::sqrt(target / 4.0)));
    r.set_surface(triangulate(uv_sphere(Vec3(0, 1, 0), 1.0, rings, 2 * rings)));
    Camera cam = Camera::framed(r.bounds());
    s.samples = 4;
    FrameTime fixed = median_frame_ms(r, cam, s, false, frames);
    FrameTime moving = median_frame_ms(r, cam, s, true, frames);
    s.samples = 1;
    FrameTime single = median_frame_ms(r, cam, s, false, frames);
    std::printf("| %zu | %.1f | %.1f | %.1f | %.1f | %.1f |\n", r.n_triangles(), fixed.wall, 1000.0 / fixed.wall,
                moving.wall, single.wall, 1000.0 / single.wall);
    cpu_rows.push_back({double(r.n_triangles()), fixed.cpu, moving.cpu, single.cpu});
    std::fflush(stdout);
  }
  // CPU time a frame summed over all threads: less sensitive to other processes than wall
  // time; on an idle machine the frame takes at least CPU time / number of cores.
  std::printf("\nCPU time a frame (all threads, ms): 4x MSAA / light moving / no MSAA\n");
  for (size_t i = 0; i < cpu_rows.size(); ++i)
    std::printf("| %.0f | %.1f | %.1f | %.1f |\n", cpu_rows[i][0], cpu_rows[i][1], cpu_rows[i][2], cpu_rows[i][3]);
  std::printf("\n%s shading, %s shadows (2048^2 map), filmic tone map, %dx%d; %s of %d frames.\n",
              s.shading == Shading::Env ? "environment (SH diffuse + prefiltered glossy)" : "Blinn-Phong",
              s.shadows.mode == ShadowMode::None   ? "no"
              : s.shadows.mode == ShadowMode::Hard ? "hard"
              : s.shadows.mode == ShadowMode::Pcss ? "PCSS"
                                                   : "PCF",
              size, size, g_use_min ? "fastest" : "median", frames);
  return 0;
}
