// Shadow-map accuracy and cost against shadow-map size: for a sphere over the ground, the
// fraction of ground pixels whose hard shadow-map visibility (no filtering) agrees with an
// Embree ray-traced mask (and the intersection over union of the two shadow masks, which
// ignores the many trivially lit pixels), and the time to redraw the shadow map, for sizes 256 .. 4096.
// Writes CSV to stdout (or the file named by argv[1]); bench/plot_shadow_agreement.py
// turns it into docs/images/shadow_agreement.png.
#include "render/gl/gl_context.h"
#include "render/core/primitive_shapes.h"
#include "render/gl/renderer.h"
#include "render/core/shadow_reference.h"

#include <epoxy/gl.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

using namespace subdiv;
using namespace subdiv::render;

int main(int argc, char** argv) {
  HeadlessContext ctx;
  SurfaceMesh sphere = triangulate(uv_sphere(Vec3(0, 1.2, 0), 0.7, 64, 128));
  Renderer r;
  r.set_surface(sphere);
  Camera cam = Camera::framed(r.bounds(), 20.0f, 40.0f, 1.4f);
  RenderSettings s;
  s.width = s.height = 512;
  s.shadows.mode = ShadowMode::Hard;
  RayShadowReference rays(sphere);
  std::ostringstream csv;
  csv << "map_size,agreement,shadow_iou,ground_pixels,shadow_map_ms,frame_ms\n";
  for (int size : {256, 512, 1024, 2048, 4096}) {
    s.shadows.map_size = size;
    ShadowProbe probe = r.probe_ground_shadows(cam, s);
    std::vector<glm::vec3> pts;
    std::vector<float> vis;
    for (const auto& p : probe.pixels)
      if (p.w >= 0.0f) pts.push_back(glm::vec3(p)), vis.push_back(p.w);
    auto occ = rays.occluded(pts, s.to_light(), 1e-4f);
    size_t agree = 0, both = 0, either = 0;
    for (size_t i = 0; i < pts.size(); ++i) {
      bool gl_shadow = vis[i] <= 0.5f;
      agree += gl_shadow == bool(occ[i]);
      both += gl_shadow && occ[i];
      either += gl_shadow || occ[i];
    }
    double iou = either ? double(both) / double(either) : 1.0;
    // Redraw cost: nudge the light so the map is redrawn, render a 512^2 frame, median of 9.
    std::vector<double> with_redraw, without;
    for (int k = 0; k < 9; ++k) {
      s.light_azimuth_deg += 0.01f;
      glFinish();
      auto t0 = std::chrono::steady_clock::now();
      r.render(cam, s);
      glFinish();
      auto t1 = std::chrono::steady_clock::now();
      r.render(cam, s);  // same light: no redraw
      glFinish();
      auto t2 = std::chrono::steady_clock::now();
      with_redraw.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      without.push_back(std::chrono::duration<double, std::milli>(t2 - t1).count());
    }
    std::sort(with_redraw.begin(), with_redraw.end());
    std::sort(without.begin(), without.end());
    double frame = without[4], map = std::max(0.0, with_redraw[4] - frame);
    csv << size << "," << double(agree) / double(pts.size()) << "," << iou << "," << pts.size() << "," << map << ","
        << frame << "\n";
    std::fprintf(stderr,
                 "map %4d: agreement %.4f%% of %zu ground pixels, shadow IoU %.4f, shadow map %.1f ms, frame %.1f ms\n",
                 size, 100.0 * double(agree) / double(pts.size()), pts.size(), iou, map, frame);
  }
  if (argc > 1) {
    std::ofstream(argv[1]) << csv.str();
  } else {
    std::cout << csv.str();
  }
  return 0;
}
