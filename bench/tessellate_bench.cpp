// Limit-surface tessellation (subdiv/tessellate.h).
//
//   tessellate_bench --sweep=OUT.csv   "no more than the scene needs": triangles against the
//       measured maximum deviation for uniform grids and adaptive tolerances 1e-2 .. 1e-5
//       on cube, Spot and catmark_righthanded, with build time (bench/plot_tessellation.py
//       draws it).
//   tessellate_bench [benchmark flags]  Google Benchmark: all fields of Spot at 1e-4 and of
//       a 24,576-face quad sphere at an 8 x 8 grid per face (level-3 equivalent), TBB on
//       all cores; vertices/s as a counter.
#include "mesh/mesh_io.h"
#include "mesh/primitives.h"
#include "subdiv/limit_eval.h"
#include "subdiv/tessellate.h"

#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

using namespace subdiv;

namespace {

std::string shared(const std::string& rel) { return std::string(SUBDIV_SHARED_DIR) + "/models/" + rel; }

int sweep(const std::string& csv) {
  struct Input {
    std::string name, path;
    std::vector<int> grids;
    double finest;  // adaptive tolerances down to this (per-face levels: EV-dominated meshes explode below)
  };
  const Input inputs[] = {
      {"cube", std::string(SUBDIV_SOURCE_DIR) + "/models/cube.obj", {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192}, 1e-5},
      {"spot", shared("meshes/spot_control_mesh.obj"), {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96}, 1e-4},
      {"catmark_righthanded", shared("opensubdiv/catmark_righthanded.obj"), {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64}, 1e-4}};
  const double tolerances[] = {1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5};
  std::ofstream out(csv);
  out << "mesh,mode,parameter,triangles,vertices,max_deviation_rel,seconds\n";
  for (const Input& in : inputs) {
    if (!std::filesystem::exists(in.path)) {
      std::fprintf(stderr, "skip %s: %s not found\n", in.name.c_str(), in.path.c_str());
      continue;
    }
    const Mesh mesh = read_mesh(in.path);
    const LimitEvaluator eval(mesh);
    auto one = [&](const TessellateOptions& o, const char* mode, double param) {
      const auto t0 = std::chrono::steady_clock::now();
      const Tessellation t = tessellate(mesh, eval, o);  // includes the dense measurement
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rel = t.max_deviation.distance / t.diagonal;
      out << in.name << ',' << mode << ',' << param << ',' << t.n_triangles() << ',' << t.n_vertices() << ',' << rel
          << ',' << s << '\n';
      out.flush();
      std::fprintf(stderr, "%s %s %g: %zu triangles, deviation %.3g, %.2f s\n", in.name.c_str(), mode, param,
                   t.n_triangles(), rel, s);
      return rel;
    };
    TessellateOptions o;
    o.measure_samples = 3;
    o.fields = false;
    o.mode = TessMode::Uniform;
    for (int n : in.grids) {
      o.grid = n;
      if (one(o, "uniform", n) < 0.5e-5) break;  // finer than the finest tolerance
    }
    o.mode = TessMode::Adaptive;
    for (double tol : tolerances) {
      if (tol < in.finest * 0.99) break;
      o.tolerance = tol;
      one(o, "adaptive", tol);
    }
  }
  return 0;
}

void BM_TessellateSpot(benchmark::State& state) {
  const std::string path = shared("meshes/spot_control_mesh.obj");
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("../shared is absent");
    return;
  }
  const Mesh mesh = read_mesh(path);
  const LimitEvaluator eval(mesh);
  TessellateOptions o;
  o.tolerance = 1e-4;
  size_t verts = 0;
  for (auto _ : state) {
    Tessellation t = tessellate(mesh, eval, o);
    verts = t.n_vertices();
    benchmark::DoNotOptimize(t.polygons.points.data());
  }
  state.counters["vertices"] = double(verts);
  state.counters["vertices/s"] = benchmark::Counter(double(verts), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TessellateSpot)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TessellateSphereGrid8(benchmark::State& state) {
  static const Mesh mesh = make_quad_sphere(64);
  static const LimitEvaluator eval(mesh);
  TessellateOptions o;
  o.mode = TessMode::Uniform;
  o.grid = 8;
  o.measure_samples = state.range(0) ? 3 : 0;  // 0: no dense check (timed separately)
  size_t verts = 0;
  for (auto _ : state) {
    Tessellation t = tessellate(mesh, eval, o);
    verts = t.n_vertices();
    benchmark::DoNotOptimize(t.polygons.points.data());
  }
  state.counters["vertices"] = double(verts);
  state.counters["vertices/s"] = benchmark::Counter(double(verts), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_TessellateSphereGrid8)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--sweep=", 8) == 0) return sweep(argv[i] + 8);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
