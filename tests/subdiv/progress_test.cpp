// Progress reports (mesh/progress.h) of refinement, tessellation and integration: they end at
// done == total, never exceed it, come from any thread safely, and an empty callback changes
// nothing in the result.
#include "mesh/progress.h"
#include "mesh/mesh_io.h"
#include "subdiv/integrals/integrate.h"
#include "subdiv/refine/refine.h"
#include "subdiv/tessellate/tessellate.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <mutex>
#include <thread>

using namespace subdiv;

namespace {

struct Recorder {
  std::mutex m;
  std::vector<std::pair<size_t, size_t>> calls;
  ProgressFn fn() {
    return [this](size_t done, size_t total) {
      std::lock_guard<std::mutex> lock(m);
      calls.push_back({done, total});
    };
  }
  void check(const std::string& what, size_t total) {
    ASSERT_FALSE(calls.empty()) << what;
    for (const auto& [d, t] : calls) {
      EXPECT_EQ(t, total) << what;
      EXPECT_LE(d, t) << what;
    }
    EXPECT_EQ(calls.back().first, total) << what;  // the last report is the end
  }
};

TEST(Progress, CounterIsThreadSafeAndEndsAtTotal) {
  Recorder r;
  const ProgressFn fn = r.fn();
  ProgressCounter c(fn, 4000);
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&] {
      for (int k = 0; k < 1000; ++k) c.add();
    });
  for (auto& t : threads) t.join();
  c.finish();
  r.check("counter", 4000);
  // Throttled: far fewer reports than increments.
  EXPECT_LT(r.calls.size(), 100u);
  ProgressCounter none(ProgressFn{}, 10);  // empty: no-op
  none.add(5);
  none.finish();
}

TEST(Progress, RefineTessellateIntegrateReport) {
  const Mesh mesh = read_mesh(test::model("valences.obj"));
  Recorder r1;
  RefineOptions ro;
  ro.progress = r1.fn();
  const Polygons with = refine_uniform(mesh, 3, ro);
  size_t faces = 0;
  for (int k = 1; k <= 3; ++k) faces += size_t(level_counts(level_from_mesh(mesh), k).faces);
  r1.check("refine", faces);
  EXPECT_EQ(with.points, refine_uniform(mesh, 3).points);

  const LimitEvaluator eval(mesh);
  for (TessMode mode : {TessMode::Uniform, TessMode::Adaptive}) {
    Recorder r2;
    TessellateOptions to;
    to.mode = mode;
    to.tolerance = 1e-3;
    to.progress = r2.fn();
    const Tessellation t = tessellate(mesh, eval, to);
    r2.check(mode == TessMode::Uniform ? "uniform" : "adaptive", 1000);
    to.progress = {};
    EXPECT_EQ(t.polygons.points, tessellate(mesh, eval, to).polygons.points);
  }

  Recorder r3;
  IntegrateOptions io;
  io.tol = 1e-6;
  io.progress = r3.fn();
  const Mesh cube = read_mesh(test::model("cube.obj"));
  const LimitIntegrals a = integrate_limit_surface(cube, io);
  r3.check("integrate", 1000);
  io.progress = {};
  EXPECT_EQ(a.integrals.value, integrate_limit_surface(cube, io).integrals.value);
}

}  // namespace
