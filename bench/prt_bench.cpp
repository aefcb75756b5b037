// PRT benchmarks (docs/PRT.md, docs/BENCHMARKS.md), all rivals in this one process:
//   prt_bench rays [MODEL]      precompute occlusion rays/s (shadowed SH) against raw Embree
//                               rtcOccluded1 on the same scene and the same rays, both on all cores
//   prt_bench relight           relighting time a frame: 100k vertices x 25 SH terms x RGB, Haar
//                               with 200 terms, 20 lights (medians of many frames)
//   prt_bench accuracy OUT.csv  relative L2 error of per-vertex radiance against a brute-force
//                               reference (every texel of the map box-filtered to 256 x 128, shadows)
//                               against the number of terms, SH (orders 2..8) and Haar (32x32
//                               cube, 4..6144 terms), on Spot under two shared maps, with the
//                               relighting time of each
// MODEL defaults to ../shared's Spot; without ../shared, models/genus2.obj.
#include "mesh/mesh_io.h"
#include "render/core/env_map.h"
#include "render/core/ray_scene.h"
#include "render/core/scene_geometry.h"
#include "render/prt/sparse_transfer.h"
#include "render/prt/prt_directions.h"
#include "render/prt/internal/cpu_features.h"
#include "render/prt/relight.h"
#include "render/prt/transfer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

using namespace subdiv;
using namespace subdiv::render;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

template <class F>
double median_ms(int reps, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < reps; ++i) {
    const double t0 = now();
    f();
    t.push_back(1e3 * (now() - t0));
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

std::string shared(const std::string& rel) {
  const std::string p = std::string(SUBDIV_SHARED_DIR) + "/" + rel;
  return std::filesystem::exists(p) ? p : "";
}

SurfaceMesh model_surface(const std::string& path, int level) {
  SceneOptions so;
  so.level = level;
  so.exact_limit = true;
  return build_scene(read_mesh(path), so).surface;
}

std::string default_model() {
  const std::string spot = shared("models/meshes/spot_control_mesh.obj");
  return spot.empty() ? std::string(SUBDIV_SOURCE_DIR) + "/models/genus2.obj" : spot;
}

int bench_rays(const std::string& model) {
  const SurfaceMesh m = model_surface(model, 2);
  PrtSettings s;
  s.sh_order = 5;
  s.samples = 1024;
  s.transport = PrtTransport::Shadowed;
  compute_transfer(m, s);  // warm up (pages, BVH code paths)
  // The same rays without the transfer work, the same blocks of vertices on all cores: one
  // rtcOccluded1 call a ray (raw) and through the stream API (rtcOccluded1M, coherent hint).
  const DirectionSet dirs = spherical_fibonacci(s.samples, s.seed);
  RayScene scene(m);
  float lo = 1e30f, hi = -1e30f;
  for (const auto& p : m.positions) lo = std::min({lo, p.x, p.y, p.z}), hi = std::max({hi, p.x, p.y, p.z});
  const float offset = 1e-5f * std::sqrt(3.0f) * (hi - lo);
  auto rate = [&](bool stream) {
    std::atomic<std::uint64_t> rays{0};
    const double t0 = now();
    tbb::parallel_for(tbb::blocked_range<size_t>(0, m.positions.size(), 32), [&](const tbb::blocked_range<size_t>& r) {
      std::vector<Ray> batch;
      std::vector<unsigned char> hit;
      for (size_t v = r.begin(); v != r.end(); ++v) {
        const glm::vec3 n = glm::normalize(m.normals[v]), p = m.positions[v] + offset * n;
        batch.clear();
        for (const glm::vec3& d : dirs.directions)
          if (glm::dot(n, d) > 0.0f) batch.push_back(Ray{p, d, 0.0f, 1e30f});
        hit.resize(batch.size());
        if (stream)
          scene.occluded(batch.data(), batch.size(), hit.data(), true, RayScene::Batch::Stream);
        else
          scene.occluded_single(batch.data(), batch.size(), hit.data());
        rays += batch.size();
      }
    });
    return rays.load() / (now() - t0);
  };
  // Interleaved repetitions (precompute, raw, stream, ...), so that the machine's drift falls on
  // all three alike; ratios per repetition, medians quoted.
  const int reps = 7;
  std::vector<double> prt_rate, pass_rate, raw_rate, stream_rate, ratio, pass_ratio, stream_ratio;
  for (int rep = 0; rep < reps; ++rep) {
    const PrtStats st = compute_transfer(m, s).stats;
    prt_rate.push_back(st.rays_per_second);
    pass_rate.push_back(st.rays / st.direct_seconds);
    raw_rate.push_back(rate(false));
    stream_rate.push_back(rate(true));
    ratio.push_back(prt_rate.back() / raw_rate.back());
    pass_ratio.push_back(pass_rate.back() / raw_rate.back());
    stream_ratio.push_back(stream_rate.back() / raw_rate.back());
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  std::printf("model %s: %zu vertices, %zu triangles, %d directions\n", model.c_str(), m.positions.size(),
              m.n_triangles(), s.samples);
  std::printf("prt precompute (shadowed sh:5, whole call: BVH, tables, rays + SH sums, all cores): %.3g rays/s\n",
              median(prt_rate));
  std::printf("prt precompute, its direct pass alone (rays + SH sums):                         %.3g rays/s\n",
              median(pass_rate));
  std::printf("raw rtcOccluded1, same rays, no transfer work:                                    %.3g rays/s\n",
              median(raw_rate));
  std::printf("stream API rtcOccluded1M, same rays, no transfer work:                            %.3g rays/s\n",
              median(stream_rate));
  std::printf("ratio prt / raw (median of %d interleaved repetitions): whole call %.3f, direct pass %.3f (stream / "
              "raw %.3f)\n",
              reps, median(ratio), median(pass_ratio), median(stream_ratio));
  return 0;
}

int bench_relight() {
  const size_t nv = 100000;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> U(-1.0f, 1.0f);
  // Dense bases: synthetic transfer (the layout and sizes are what matter for the time).
  for (const auto& [basis, K] : {std::pair{PrtBasis::SphericalHarmonics, 25}, {PrtBasis::Lights, 20}}) {
    PrtTransfer t;
    t.settings.basis = basis;
    t.settings.sh_order = 5;
    t.settings.n_lights = K;
    t.n_vertices = nv;
    t.n_coefficients = K;
    t.dense.resize(nv * K);
    for (float& x : t.dense) x = U(rng);
    PrtRelighter r(t);
    std::vector<glm::vec3> E;
    if (basis == PrtBasis::Lights) {
      r.set_light_intensities(std::vector<glm::vec3>(K, glm::vec3(1.0f)));
    } else {
      EnvMap env;
      env.width = 64, env.height = 32;
      env.rgb.assign(64 * 32 * 3, 1.0f);
      r.set_environment(env);
    }
    r.relight(E);
    const double ms = median_ms(200, [&] { r.relight(E); });
    internal::set_portable_kernels(true);
    const double portable = median_ms(200, [&] { r.relight(E); });
    internal::set_portable_kernels(false);
    std::printf("relight %s: %zu vertices x %d terms x RGB: %.3f ms a frame (median of 200; portable loop %.3f ms)\n",
                basis == PrtBasis::Lights ? "lights" : "sh", nv, K, ms, portable);
  }
  // Haar: a real transfer (Spot or genus2, shadowed, 32x32 cube) tiled to 100k vertices.
  const SurfaceMesh m = model_surface(default_model(), 1);
  PrtSettings s;
  s.basis = PrtBasis::Haar;
  s.haar_size = 32;
  s.samples = 6 * 32 * 32;
  s.haar_threshold = 0.0;  // the full float transfer: the storage options below cut it
  s.haar_bits = 32;
  const PrtTransfer small = compute_transfer(m, s);
  const std::string envp = shared("envmaps/studio_small_03_1k.hdr");
  EnvMap env;
  if (!envp.empty()) {
    env = load_env_map(envp);
  } else {
    env.width = 64, env.height = 32;
    env.rgb.assign(64 * 32 * 3, 1.0f);
  }
  // Storage options: the truncation threshold (relative to each vertex's largest term) and the
  // quantisation set how many entries the 200 rows hold, so the time; their error is measured
  // against the untruncated float transfer of the same vertices.
  for (const auto& [threshold, quant] :
       std::vector<std::pair<double, TransferQuantisation>>{{1e-3, TransferQuantisation::Int16},
                                                            {1e-3, TransferQuantisation::Int8},
                                                            {1e-2, TransferQuantisation::Int16},
                                                            {1e-2, TransferQuantisation::Int8},
                                                            {3e-2, TransferQuantisation::Int8}}) {
    TransferOptions o;
    o.relative_threshold = threshold;
    o.quantisation = quant;
    SparseTransferBuilder builder(32, static_cast<int>(nv), o);
    tbb::parallel_for(size_t(0), nv, [&](size_t v) {
      std::vector<double> row = small.haar.vertex_transfer(static_cast<int>(v % small.n_vertices));
      std::vector<float> f(row.begin(), row.end());
      builder.add(static_cast<int>(v), f.data());
    });
    PrtTransfer t;
    t.settings = s;
    t.n_vertices = nv;
    t.n_coefficients = s.n_coefficients();
    t.haar = builder.build();
    PrtRelighter r(t);
    r.set_environment(env);
    r.set_terms(200);
    std::vector<glm::vec3> E;
    r.relight(E);
    const double ms = median_ms(100, [&] { r.relight(E); });
    std::vector<LightingTerm> kept(r.kept_terms().size());
    for (std::size_t i = 0; i < kept.size(); ++i) kept[i].index = r.kept_terms()[i];
    const SparseTransfer::RelightWork work = t.haar.relight_work(kept);
    std::printf(
        "relight haar: %zu vertices, 200 terms of a 32x32 cube, threshold %.0e, %s: %.1f entries a vertex, "
        "%.0f MB, transfer error %.2e: %.3f ms a frame (median of 100); a frame reads %.1f MB (%.0f%% of the "
        "values in dense rows): %.1f GB/s\n",
        nv, threshold, quant == TransferQuantisation::Int8 ? "8-bit" : "16-bit", double(t.haar.stats().entries) / nv,
        t.haar.stats().bytes / 1e6, t.haar.stats().total_error, ms, work.bytes / 1e6,
        100.0 * work.dense_values / std::max<double>(1.0, work.dense_values + work.sparse_entries), work.bytes / ms / 1e6);
    if (threshold == 1e-3 && quant == TransferQuantisation::Int16) {
      internal::set_portable_kernels(true);
      const double portable = median_ms(100, [&] { r.relight(E); });
      internal::set_portable_kernels(false);
      std::printf("relight haar, the same with the portable (SSE2) loop: %.3f ms a frame (median of 100)\n", portable);
      const double rot = median_ms(10, [&] {
        r.set_rotation(glm::mat3(std::cos(0.3f), 0, -std::sin(0.3f), 0, 1, 0, std::sin(0.3f), 0, std::cos(0.3f)));
        r.relight(E);
      });
      std::printf("relight haar after a rotation (re-projection of the map + selection + relight): %.3f ms\n", rot);
    }
  }
  return 0;
}

// Brute force: E(v) = sum over the texels of the map, box-filtered to 256 x 128 (the filter keeps
// the integral: a sun keeps its energy), of L V max(n.w, 0) dw, with visibility and cosine at the
// texel centres (32768 directions, half of them traced a vertex).
std::vector<glm::vec3> reference_irradiance(const SurfaceMesh& m, const EnvMap& full) {
  const int factor = std::max(1, full.width / 256);
  const EnvMap env = full.width % factor == 0 && full.height % factor == 0 ? downsample(full, factor) : full;
  std::vector<glm::vec3> dirs;
  std::vector<double> omega;
  std::vector<Eigen::Vector3d> L;
  for (int j = 0; j < env.height; ++j)
    for (int i = 0; i < env.width; ++i) {
      const Eigen::Vector3d d = equirect_texel_direction(env.width, env.height, i, j);
      dirs.emplace_back(d.x(), d.y(), d.z());
      omega.push_back(equirect_texel_solid_angle(env.width, env.height, j));
      L.push_back(env.texel(i, j).cast<double>());
    }
  RayScene scene(m);
  std::vector<glm::vec3> E(m.positions.size());
  float diag = 0;
  for (const auto& p : m.positions) diag = std::max(diag, glm::length(p));
  tbb::parallel_for(size_t(0), m.positions.size(), [&](size_t v) {
    const glm::vec3 n = glm::normalize(m.normals[v]), p = m.positions[v] + 2e-5f * diag * n;
    std::vector<Ray> rays;
    std::vector<int> idx;
    for (size_t i = 0; i < dirs.size(); ++i)
      if (glm::dot(n, dirs[i]) > 0) rays.push_back(Ray{p, dirs[i], 0, 1e30f}), idx.push_back(int(i));
    std::vector<unsigned char> hit(rays.size());
    scene.occluded(rays.data(), rays.size(), hit.data());
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    for (size_t r = 0; r < rays.size(); ++r)
      if (!hit[r]) e += double(glm::dot(n, rays[r].direction)) * omega[idx[r]] * L[idx[r]];
    E[v] = glm::vec3(e.x(), e.y(), e.z());
  });
  return E;
}

double relative_l2(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& ref) {
  double err = 0, norm = 0;
  for (size_t v = 0; v < a.size(); ++v) err += glm::dot(a[v] - ref[v], a[v] - ref[v]), norm += glm::dot(ref[v], ref[v]);
  return std::sqrt(err / norm);
}

int bench_accuracy(const std::string& out_path) {
  const std::string model = default_model();
  const SurfaceMesh m = model_surface(model, 2);
  std::ofstream csv(out_path);
  csv << "map,basis,terms,rel_l2,relight_ms,lighting_error\n";
  std::printf("model %s: %zu vertices\n", model.c_str(), m.positions.size());
  for (const std::string name : {"venice_sunset_1k.hdr", "studio_small_03_1k.hdr"}) {
    const std::string path = shared("envmaps/" + name);
    if (path.empty()) {
      std::printf("../shared/envmaps/%s is absent: skipped\n", name.c_str());
      continue;
    }
    const EnvMap env = load_env_map(path);
    const std::vector<glm::vec3> ref = reference_irradiance(m, env);
    for (int order = 2; order <= 8; ++order) {
      PrtSettings s;
      s.sh_order = order;
      s.samples = 4096;
      const PrtTransfer t = compute_transfer(m, s);
      PrtRelighter r(t);
      r.set_environment(env);
      std::vector<glm::vec3> E;
      r.relight(E);
      const double ms = median_ms(21, [&] { r.relight(E); });
      const double e = relative_l2(E, ref);
      csv << name << ",sh," << order * order << "," << e << "," << ms << ",0\n";
      std::printf("%s sh:%d (%d terms): rel L2 %.4f, relight %.3f ms\n", name.c_str(), order, order * order, e, ms);
    }
    PrtSettings s;
    s.basis = PrtBasis::Haar;
    s.haar_size = 32;
    s.samples = 6 * 32 * 32 * 4;
    s.haar_threshold = 1e-4;
    const PrtTransfer t = compute_transfer(m, s);
    PrtRelighter r(t);
    r.set_environment(env);
    for (int k : {4, 9, 16, 25, 36, 49, 64, 100, 200, 400, 800, 1600, 3200, 6144}) {
      r.set_terms(k);
      std::vector<glm::vec3> E;
      r.relight(E);
      const double ms = median_ms(21, [&] { r.relight(E); });
      const double e = relative_l2(E, ref);
      csv << name << ",haar," << k << "," << e << "," << ms << "," << r.lighting_truncation_error() << "\n";
      std::printf("%s haar:%d: rel L2 %.4f, relight %.3f ms (lighting kept to %.3g)\n", name.c_str(), k, e, ms,
                  r.lighting_truncation_error());
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "rays") return bench_rays(argc > 2 ? argv[2] : default_model());
    if (mode == "relight") return bench_relight();
    if (mode == "accuracy") return bench_accuracy(argc > 2 ? argv[2] : "prt_accuracy.csv");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prt_bench: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: prt_bench rays [MODEL] | relight | accuracy OUT.csv\n");
  return 2;
}
