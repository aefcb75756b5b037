// Exact limit evaluation (subdiv/eval/limit_eval.h) against OpenSubdiv Bfr in the same process:
// 1,000,000 random (face, u, v) samples sorted by face, position + first + second
// derivatives, on a 384- and a 24,576-face quad sphere (cube faces split 8x8 / 64x64 and
// projected to the sphere: valence-3 EVs at the 8 corners) and on Spot. Also the setup
// time of both and a multi-threaded (TBB) figure for ours. Both write each face's results
// into a reused buffer (the consumer, e.g. a tessellator, takes them face by face), so
// neither run is bound by streaming 1M results to memory.
//
//   build/bench/limit_eval_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// `limit_eval_bench --cold[=N]` instead times one construction of each, as the first thing
// the process does after building the mesh and Bfr's refiner (fresh memory: what a
// command-line run pays), for the three meshes in turn or mesh N only: our LimitEvaluator,
// then Bfr's surfaces for all faces, then a second LimitEvaluator.
#include "mesh/mesh_io.h"
#include "mesh/primitives.h"
#include "subdiv/eval/limit_eval.h"
#include "far_refiner.h"  // the oracle builder tests use (tests/support)

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <benchmark/benchmark.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <random>

using namespace subdiv;
namespace osd = OpenSubdiv;
namespace Bfr = OpenSubdiv::Bfr;

namespace {

struct Case {
  Mesh mesh;
  std::unique_ptr<LimitEvaluator> eval;
  std::vector<int> face_begin;  // samples of face f: [face_begin[f], face_begin[f+1])
  std::vector<double> uv;       // 2 per sample
  std::unique_ptr<osd::Far::TopologyRefiner> refiner;
  std::vector<double> points;
  int n_samples() const { return static_cast<int>(uv.size() / 2); }
  int max_per_face() const {
    int m = 0;
    for (size_t f = 0; f + 1 < face_begin.size(); ++f) m = std::max(m, face_begin[f + 1] - face_begin[f]);
    return m;
  }
};

Case& get_case(int which) {
  static std::map<int, std::unique_ptr<Case>> cases;
  auto& c = cases[which];
  if (c) return *c;
  c = std::make_unique<Case>();
  c->mesh = which == 0   ? make_quad_sphere(8)
            : which == 1 ? make_quad_sphere(64)
                         : read_mesh(std::string(SUBDIV_SHARED_DIR) + "/models/meshes/spot_control_mesh.obj");
  c->eval = std::make_unique<LimitEvaluator>(c->mesh);
  c->refiner = subdiv::test::far_base_refiner(c->mesh);  // the tests' oracle builder
  for (auto v : c->mesh.poly.vertices())
    for (int k = 0; k < 3; ++k) c->points.push_back(c->mesh.poly.point(v)[k]);
  // 1M random samples, uniform over faces and over each face's domain, sorted by face.
  const int F = c->eval->n_faces(), S = 1000000;
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> face(0, F - 1);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<int> fs(S);
  for (int& f : fs) f = face(rng);
  std::sort(fs.begin(), fs.end());
  c->face_begin.assign(F + 1, 0);
  for (int f : fs) ++c->face_begin[f + 1];
  for (int f = 0; f < F; ++f) c->face_begin[f + 1] += c->face_begin[f];
  for (int f : fs) {
    const int n = c->eval->face_size(f);
    if (n == 4) {
      c->uv.push_back(U(rng));
      c->uv.push_back(U(rng));
    } else {
      const int udim = n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1)));
      const int k = std::uniform_int_distribution<int>(0, n - 1)(rng);
      c->uv.push_back(k % udim + 0.5 * U(rng));
      c->uv.push_back(k / udim + 0.5 * U(rng));
    }
  }
  return *c;
}

const char* kNames[3] = {"sphere384", "sphere24576", "spot"};

void BM_OursEval(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  std::vector<LimitPoint> out(c.max_per_face());
  for (auto _ : state) {
    for (int f = 0; f + 1 < static_cast<int>(c.face_begin.size()); ++f) {
      const int b = c.face_begin[f], n = c.face_begin[f + 1] - b;
      if (n) c.eval->evaluate(f, &c.uv[2 * b], n, out.data());
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * c.n_samples());
  state.SetLabel(kNames[state.range(0)]);
}

void BM_OursEvalTBB(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  const int F = static_cast<int>(c.face_begin.size()) - 1;
  tbb::enumerable_thread_specific<std::vector<LimitPoint>> buffers(std::vector<LimitPoint>(c.max_per_face()));
  for (auto _ : state) {
    tbb::parallel_for(0, F, [&](int f) {
      const int b = c.face_begin[f], n = c.face_begin[f + 1] - b;
      auto& out = buffers.local();
      if (n) c.eval->evaluate(f, &c.uv[2 * b], n, out.data());
      benchmark::DoNotOptimize(out.data());
    });
  }
  state.SetItemsProcessed(state.iterations() * c.n_samples());
  state.SetLabel(kNames[state.range(0)]);
}

// Bfr as its tutorials use it: per face, build the Surface and its patch points, then
// evaluate that face's samples (caching off; default approximation levels).
void BM_BfrEval(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  Bfr::SurfaceFactory::Options o;
  o.EnableCaching(false);
  Bfr::RefinerSurfaceFactory<> factory(*c.refiner, o);
  std::vector<double> out(c.max_per_face() * 18);
  Bfr::Surface<double> s;
  std::vector<double> pp;
  for (auto _ : state) {
    for (int f = 0; f + 1 < static_cast<int>(c.face_begin.size()); ++f) {
      const int b = c.face_begin[f], n = c.face_begin[f + 1] - b;
      if (!n) continue;
      factory.InitVertexSurface(f, &s);
      pp.resize(3 * s.GetNumPatchPoints());
      s.PreparePatchPoints(c.points.data(), 3, pp.data(), 3);
      for (int i = b; i < b + n; ++i) {
        double* o18 = &out[18 * (i - b)];
        s.Evaluate(&c.uv[2 * i], pp.data(), 3, o18, o18 + 3, o18 + 6, o18 + 9, o18 + 12, o18 + 15);
      }
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * c.n_samples());
  state.SetLabel(kNames[state.range(0)]);
}

// Bfr with every face's Surface and patch points prepared beforehand (evaluation only).
void BM_BfrEvalPrebuilt(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  Bfr::SurfaceFactory::Options o;
  o.EnableCaching(false);
  Bfr::RefinerSurfaceFactory<> factory(*c.refiner, o);
  const int F = static_cast<int>(c.face_begin.size()) - 1;
  std::vector<Bfr::Surface<double>> surf(F);
  std::vector<std::vector<double>> pp(F);
  for (int f = 0; f < F; ++f) {
    factory.InitVertexSurface(f, &surf[f]);
    pp[f].resize(3 * surf[f].GetNumPatchPoints());
    surf[f].PreparePatchPoints(c.points.data(), 3, pp[f].data(), 3);
  }
  std::vector<double> out(c.max_per_face() * 18);
  for (auto _ : state) {
    for (int f = 0; f < F; ++f) {
      for (int i = c.face_begin[f]; i < c.face_begin[f + 1]; ++i) {
        double* o18 = &out[18 * (i - c.face_begin[f])];
        surf[f].Evaluate(&c.uv[2 * i], pp[f].data(), 3, o18, o18 + 3, o18 + 6, o18 + 9, o18 + 12, o18 + 15);
      }
      benchmark::DoNotOptimize(out.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * c.n_samples());
  state.SetLabel(kNames[state.range(0)]);
}

void BM_OursSetup(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    LimitEvaluator e(c.mesh);
    benchmark::DoNotOptimize(&e);
  }
  state.SetLabel(kNames[state.range(0)]);
}

void BM_BfrSetupAllFaces(benchmark::State& state) {
  Case& c = get_case(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    Bfr::SurfaceFactory::Options o;
    o.EnableCaching(false);
    Bfr::RefinerSurfaceFactory<> factory(*c.refiner, o);
    Bfr::Surface<double> s;
    std::vector<double> pp;
    for (int f = 0; f < c.eval->n_faces(); ++f) {
      factory.InitVertexSurface(f, &s);
      pp.resize(3 * s.GetNumPatchPoints());
      s.PreparePatchPoints(c.points.data(), 3, pp.data(), 3);
      benchmark::DoNotOptimize(pp.data());
    }
  }
  state.SetLabel(kNames[state.range(0)]);
}

}  // namespace

BENCHMARK(BM_OursEval)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BfrEval)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BfrEvalPrebuilt)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OursEvalTBB)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_OursSetup)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BfrSetupAllFaces)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);
namespace {

// One construction each, timed with a steady clock (see the header comment).
int run_cold(int only) {
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
  };
  for (int which = 0; which < 3; ++which) {
    if (only >= 0 && which != only) continue;
    const Mesh mesh = which == 0   ? make_quad_sphere(8)
                      : which == 1 ? make_quad_sphere(64)
                                   : read_mesh(std::string(SUBDIV_SHARED_DIR) + "/models/meshes/spot_control_mesh.obj");
    auto refiner = subdiv::test::far_base_refiner(mesh);
    std::vector<double> points;
    for (auto v : mesh.poly.vertices())
      for (int k = 0; k < 3; ++k) points.push_back(mesh.poly.point(v)[k]);
    const auto t0 = Clock::now();
    auto ours = std::make_unique<LimitEvaluator>(mesh);
    const auto t1 = Clock::now();
    {
      Bfr::SurfaceFactory::Options o;
      o.EnableCaching(false);
      Bfr::RefinerSurfaceFactory<> factory(*refiner, o);
      Bfr::Surface<double> s;
      std::vector<double> pp;
      for (int f = 0; f < ours->n_faces(); ++f) {
        factory.InitVertexSurface(f, &s);
        pp.resize(3 * s.GetNumPatchPoints());
        s.PreparePatchPoints(points.data(), 3, pp.data(), 3);
        benchmark::DoNotOptimize(pp.data());
      }
    }
    const auto t2 = Clock::now();
    auto again = std::make_unique<LimitEvaluator>(mesh);
    const auto t3 = Clock::now();
    benchmark::DoNotOptimize(again.get());
    std::printf("cold %-12s ours %8.3f ms  bfr_all_faces %8.3f ms  ours_again %8.3f ms\n", kNames[which], ms(t0, t1),
                ms(t1, t2), ms(t2, t3));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--cold", 6) == 0) return run_cold(argv[i][6] == '=' ? std::atoi(argv[i] + 7) : -1);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
