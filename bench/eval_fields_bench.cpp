// The C++ reference for the Python module's Evaluator.evaluate (bench/python_eval_bench.py,
// docs/BENCHMARKS.md): 10^6 points on spot's control mesh, each evaluated (LimitEvaluator::evaluate)
// and turned into normal and curvatures (differential) with eval's flags, in parallel with TBB
// over blocks of 256 points, written into preallocated arrays: the work evaluate() does from
// Python, without Python. BM_OursEvalTBB/2 of limit_eval_bench.cpp is the same evaluation
// without the differential geometry.
//   build/bench/eval_fields_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "mesh/mesh_io.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"

#include <benchmark/benchmark.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace subdiv;

namespace {

void BM_EvalFieldsTBB(benchmark::State& state) {
  static const Mesh mesh = read_mesh(std::string(SUBDIV_SHARED_DIR) + "/models/meshes/spot_control_mesh.obj");
  static const LimitEvaluator eval(mesh);
  const int S = 1000000, F = eval.n_faces();
  std::mt19937 rng(42);
  std::uniform_int_distribution<int> face(0, F - 1);
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<int> fs(S);
  for (int& f : fs) f = face(rng);
  std::sort(fs.begin(), fs.end());
  std::vector<double> u(S), v(S);
  for (int i = 0; i < S; ++i) {
    const int n = eval.face_size(fs[i]);
    u[i] = U(rng), v[i] = U(rng);
    if (n != 4) {
      const int udim = n < 10 ? 2 + (n > 4) : 1 + static_cast<int>(std::sqrt(float(n - 1)));
      const int k = std::uniform_int_distribution<int>(0, n - 1)(rng);
      u[i] = k % udim + 0.5 * u[i], v[i] = k / udim + 0.5 * v[i];
    }
  }
  std::vector<double> out3(size_t(S) * 21), out1(size_t(S) * 4);
  std::vector<int> flags(S);
  for (auto _ : state) {
    tbb::parallel_for(tbb::blocked_range<int>(0, S, 256), [&](const tbb::blocked_range<int>& b) {
      for (int i = b.begin(); i < b.end(); ++i) {
        const LimitPoint p = eval.evaluate(fs[i], u[i], v[i]);
        const Differential d = differential(p);
        flags[i] = (p.at_ev || d.undefined_at_ev ? 1 : 0) | (d.degenerate ? 2 : 0) | (d.overflow ? 4 : 0) |
                   (p.exact ? 0 : 8);
        const Vec3* w[7] = {&p.P, &p.Du, &p.Dv, &p.Duu, &p.Duv, &p.Dvv, &d.normal};
        for (int k = 0; k < 7; ++k)
          for (int c = 0; c < 3; ++c) out3[size_t(i) * 21 + size_t(3 * k + c)] = (*w[k])[c];
        out1[size_t(i) * 4] = d.K, out1[size_t(i) * 4 + 1] = d.H, out1[size_t(i) * 4 + 2] = d.k1;
        out1[size_t(i) * 4 + 3] = d.k2;
      }
    });
    benchmark::DoNotOptimize(out3.data());
  }
  state.SetItemsProcessed(state.iterations() * S);
}

}  // namespace

BENCHMARK(BM_EvalFieldsTBB)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_MAIN();
