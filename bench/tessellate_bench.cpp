// Limit-surface tessellation (subdiv/tessellate/tessellate.h).
//
//   tessellate_bench --sweep=OUT.csv   "no more than the scene needs": triangles against the
//       measured maximum deviation for uniform grids and adaptive tolerances 1e-2 .. 1e-5
//       on cube, Spot and catmark_righthanded, with build time; per decade tolerance also the
//       smallest uniform N meeting it (rows "uniform_best"), the fair reference
//       (bench/plot_tessellation.py draws the chart and prints the table).
//   tessellate_bench [benchmark flags]  Google Benchmark: all fields of Spot at 1e-4 and of
//       a 24,576-face quad sphere at an 8 x 8 grid per face (level-3 equivalent), TBB on
//       all cores; vertices/s as a counter.
#include "mesh/mesh_io.h"
#include "mesh/primitives.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/tessellate/tessellate.h"

#include <benchmark/benchmark.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

using namespace subdiv;

namespace {

std::string shared(const std::string& rel) { return std::string(SUBDIV_SHARED_DIR) + "/models/" + rel; }

int sweep(const std::string& csv) {
  struct Input {
    std::string name, path;
  };
  const Input inputs[] = {{"cube", std::string(SUBDIV_SOURCE_DIR) + "/models/cube.obj"},
                          {"spot", shared("meshes/spot_control_mesh.obj")},
                          {"catmark_righthanded", shared("opensubdiv/catmark_righthanded.obj")}};
  const int grids[] = {1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384, 512};
  const double tolerances[] = {1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5};
  const size_t max_uniform_triangles = 6000000;  // memory and time bound of one uniform run
  std::ofstream out(csv);
  out << "mesh,mode,parameter,grid,triangles,vertices,max_deviation_rel,seconds\n";
  for (const Input& in : inputs) {
    if (!std::filesystem::exists(in.path)) {
      std::fprintf(stderr, "skip %s: %s not found\n", in.name.c_str(), in.path.c_str());
      continue;
    }
    const Mesh mesh = read_mesh(in.path);
    const LimitEvaluator eval(mesh);
    struct Run {
      size_t triangles;
      double rel;
    };
    auto one = [&](const TessellateOptions& o, const char* mode, double param) {
      const auto t0 = std::chrono::steady_clock::now();
      const Tessellation t = tessellate(mesh, eval, o);  // includes the dense measurement
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double rel = t.max_deviation.distance / t.diagonal;
      // Uniform: N; adaptive: the quadtrees' root grid R, 0 for chord strips.
      const int grid = o.mode == TessMode::Uniform ? o.grid : t.layout == TessLayout::Strips ? 0 : t.root_grid;
      out << in.name << ',' << mode << ',' << param << ',' << grid << ',' << t.n_triangles() << ',' << t.n_vertices()
          << ',' << rel << ',' << s << '\n';
      out.flush();
      std::fprintf(stderr, "%s %s %g (grid %d): %zu triangles, deviation %.3g, %.2f s\n", in.name.c_str(), mode, param,
                   grid, t.n_triangles(), rel, s);
      return Run{t.n_triangles(), rel};
    };
    // Same measurement for both modes: order-3 lattice of every output triangle; positions only.
    TessellateOptions o;
    o.measure_samples = 3;
    o.fields = false;
    o.mode = TessMode::Uniform;
    std::map<int, Run> uni;  // N -> run
    // Uniform triangles grow as N^2: predict them from N = 1 and skip grids over the bound.
    o.grid = 1;
    uni[1] = one(o, "uniform", 1);
    const size_t per_cell = uni[1].triangles;
    auto uniform_at = [&](int n, const char* mode, double param) {
      o.grid = n;
      const Run r = one(o, mode, param);
      uni[n] = r;
      return r;
    };
    for (int n : grids) {
      if (n == 1) continue;
      if (per_cell * size_t(n) * n > max_uniform_triangles) break;
      if (uniform_at(n, "uniform", n).rel < 0.5e-5) break;  // finer than the finest tolerance
    }
    // Fair reference: per decade tolerance the smallest N that meets it (bisection between
    // the swept grids, deviation taken as decreasing in N), or none within the bound.
    for (double tol : {1e-2, 1e-3, 1e-4, 1e-5}) {
      int lo = 0, hi = 0;  // lo fails (0: none), hi meets
      for (auto& [n, r] : uni) {
        if (r.rel <= tol) {
          hi = n;
          break;
        }
        lo = n;
      }
      if (hi == 0) {
        out << in.name << ",uniform_best," << tol << ",0,0,0,0,0\n";  // not reached within the bound
        continue;
      }
      while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        const Run r = uni.count(mid) ? uni[mid] : uniform_at(mid, "uniform", mid);
        (r.rel <= tol ? hi : lo) = mid;
      }
      const Run r = uni[hi];
      out << in.name << ",uniform_best," << tol << ',' << hi << ',' << r.triangles << ",0," << r.rel << ",0\n";
    }
    o.mode = TessMode::Adaptive;
    for (double tol : tolerances) {
      o.tolerance = tol;
      one(o, "adaptive", tol);
    }
  }
  return 0;
}

// The timed loop of both benchmarks, with the vertex count and rate as counters.
void time_tessellate(benchmark::State& state, const Mesh& mesh, const LimitEvaluator& eval,
                     const TessellateOptions& o) {
  size_t verts = 0;
  for (auto _ : state) {
    Tessellation t = tessellate(mesh, eval, o);
    verts = t.n_vertices();
    benchmark::DoNotOptimize(t.polygons.points.data());
  }
  state.counters["vertices"] = double(verts);
  state.counters["vertices/s"] = benchmark::Counter(double(verts), benchmark::Counter::kIsIterationInvariantRate);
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
  time_tessellate(state, mesh, eval, o);
}
BENCHMARK(BM_TessellateSpot)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_TessellateSphereGrid8(benchmark::State& state) {
  static const Mesh mesh = make_quad_sphere(64);
  static const LimitEvaluator eval(mesh);
  TessellateOptions o;
  o.mode = TessMode::Uniform;
  o.grid = 8;
  o.measure_samples = state.range(0) ? 3 : 0;  // 0: no dense check (timed separately)
  time_tessellate(state, mesh, eval, o);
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
