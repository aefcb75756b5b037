// Limit stencils: applied to the control points they equal LimitEvaluator::evaluate on every
// face method; on a regular patch they are the bicubic B-spline basis functions.
#include "test_mesh.h"
#include "test_paths.h"

#include "mesh/mesh_io.h"
#include "subdiv/eval/internal/bspline_patch.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/eval/limit_stencil.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <random>

namespace subdiv {
namespace {

// A (n+1) x (n+1) vertex grid in the plane, vertex (i, j) = j (n + 1) + i, with a bump.
Mesh grid_mesh(int n) {
  std::vector<Vec3> pts;
  std::vector<std::vector<int>> faces;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) pts.push_back(Vec3(i, j, 0.1 * std::sin(i + 2.0 * j)));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      faces.push_back({j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i});
  return test::make_mesh(pts, faces);
}

TEST(LimitStencil, RegularPatchIsTheBicubicBSplineBasis) {
  const int n = 6;
  const Mesh m = grid_mesh(n);
  const int fi = 2, fj = 3, face = fj * n + fi;
  std::vector<LimitSample> samples;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(0, 1);
  for (int k = 0; k < 20; ++k) samples.push_back({face, U(rng), U(rng), 0});
  samples.push_back({face, 0, 0, 0});
  samples.push_back({face, 1, 0.5, 0});
  const LimitStencilTable T = build_limit_stencils(m, samples);
  ASSERT_EQ(T.support_size(face), 16);
  for (int s = 0; s < T.n_samples(); ++s) {
    const BicubicWeights B = bicubic_bspline_weights(samples[s].u, samples[s].v);
    for (long k = T.begin(s); k < T.end(s); ++k) {
      const int v = T.index(s, k);
      const int ii = v % (n + 1) - (fi - 1), jj = v / (n + 1) - (fj - 1);
      ASSERT_TRUE(ii >= 0 && ii < 4 && jj >= 0 && jj < 4) << v;
      const int r = 4 * jj + ii;
      const StencilWeights& w = T.weight(k);
      EXPECT_NEAR(w[0], B.w[r], 1e-15);
      EXPECT_NEAR(w[1], B.wu[r], 1e-14);
      EXPECT_NEAR(w[2], B.wv[r], 1e-14);
      EXPECT_NEAR(w[3], B.wuu[r], 1e-13);
      EXPECT_NEAR(w[4], B.wuv[r], 1e-13);
      EXPECT_NEAR(w[5], B.wvv[r], 1e-13);
    }
  }
}

// Sample points of every non-hole face: random interior points, edge midpoints, corners.
std::vector<LimitSample> samples_of(const Mesh& m, const LimitEvaluator& eval, int per_face, unsigned seed) {
  std::vector<LimitSample> out;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0, 1);
  for (int f = 0; f < eval.n_faces(); ++f) {
    if (eval.face_method(f) == FaceMethod::Hole) continue;
    const double fixed[][2] = {{0, 0}, {0.5, 0}, {0.25, 0.25}};
    for (const auto& uv : fixed)
      if (eval.face_domain_contains(f, uv[0], uv[1])) out.push_back({f, uv[0], uv[1], 0});
    int added = 0;
    while (added < per_face) {
      const double u = 3 * U(rng), v = 3 * U(rng);
      const double uu = eval.face_size(f) == 4 ? u / 3 : u, vv = eval.face_size(f) == 4 ? v / 3 : v;
      if (!eval.face_domain_contains(f, uu, vv)) continue;
      out.push_back({f, uu, vv, 0});
      ++added;
    }
  }
  (void)m;
  return out;
}

struct Worst {
  double value[kStencilParts] = {0, 0, 0, 0, 0, 0};
  long compared = 0;
};

// |stencil - evaluate| relative to sum_i |w_i| |x_i| (the rounding scale of the sum), per part.
void compare(const Mesh& m, const std::string& name, Worst& worst, double bound = 1e-13) {
  const LimitEvaluator eval(m);
  const std::vector<LimitSample> samples = samples_of(m, eval, 4, 7);
  const LimitStencilTable T = build_limit_stencils(m, samples);
  if (T.build_stats().seconds > 0.5)
    std::printf("%s: %d colours, %d probes, %.2f s\n", name.c_str(), T.build_stats().colours, T.build_stats().probes,
                T.build_stats().seconds);
  std::vector<Vec3> pts;
  for (auto v : m.poly.vertices()) pts.push_back(m.poly.point(v));
  Vec3 lo = pts[0], hi = pts[0];
  for (const Vec3& x : pts) lo.minimize(x), hi.maximize(x);
  const double diag = (hi - lo).norm();
  for (int s = 0; s < T.n_samples(); ++s) {
    const LimitSample& q = samples[s];
    const LimitPoint p = eval.evaluate(q.face, q.u, q.v);
    const StencilValues st = T.apply(s, pts.data());
    const Vec3 ref[kStencilParts] = {p.P, p.Du, p.Dv, p.Duu, p.Duv, p.Dvv};
    const int parts = p.at_ev || p.overflow ? 1 : kStencilParts;
    // Rounding scale of part c: sum_k |w_k| |x_k|; for derivatives that of the first
    // derivatives is added (a second derivative that vanishes is still rounded at that scale).
    double mag[kStencilParts] = {0, 0, 0, 0, 0, 0};
    for (long k = T.begin(s); k < T.end(s); ++k)
      for (int c = 0; c < kStencilParts; ++c) mag[c] += std::abs(T.weight(k)[c]) * pts[T.index(s, k)].norm();
    for (int c = 0; c < parts; ++c) {
      const double scale = mag[c] + (c > 0 ? mag[1] + mag[2] : 1e-3 * diag);
      const double err = (st[c] - ref[c]).norm() / std::max(scale, 1e-300);
      worst.value[c] = std::max(worst.value[c], err);
      EXPECT_LE(err, bound) << name << " face " << q.face << " (" << q.u << ", " << q.v << ") part " << c << " method "
                            << static_cast<int>(eval.face_method(q.face));
    }
    ++worst.compared;
  }
}

TEST(LimitStencil, EqualsEvaluatorOnOwnModels) {
  Worst worst;
  for (const char* name : {"cube.obj", "creased_cube.obj", "genus2.obj", "ngons.obj", "valences.obj", "torus_grid.obj",
                           "plane_grid.obj", "pyramid.obj", "tetrahedron.obj"})
    compare(read_mesh(test::model(name)), name, worst);
  EXPECT_GT(worst.compared, 300);
}

// Every OpenSubdiv shape the reader takes (9 non-manifold ones it refuses) and Spot, against
// the evaluator: all of them (`pole360`: only the valence-360 poles, which need 122 probes of a
// 2.8 s evaluator build, about 7 minutes, and agree to 5e-13, the evaluator's own conditioning at
// valence 360 with its 728 x 728 eigenbasis) or all but those.
void compare_shared_shapes(bool pole360_only) {
  Worst worst;
  int shapes = 0, unreadable = 0;
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(test::shared_dir() + "/models/opensubdiv"))
    if (e.path().extension() == ".obj") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  files.push_back(test::shared_dir() + "/models/meshes/spot_control_mesh.obj");
  files = test::sanitizer_subset(files, 8);  // every 8th shape in the ASan build
  for (const std::string& f : files) {
    const bool pole360 = f.find("pole360") != std::string::npos;
    if (pole360 != pole360_only) continue;
    Mesh m;
    try {
      m = read_mesh(f);
    } catch (const MeshError&) {
      ++unreadable;  // non-manifold shapes the reader refuses
      continue;
    }
    compare(m, f, worst, pole360 ? 1e-12 : 1e-13);
    ++shapes;
  }
  std::printf(
      "shapes %d (unreadable %d), points %ld, worst relative P %.2e Du %.2e Dv %.2e Duu %.2e Duv %.2e Dvv %.2e\n",
      shapes, unreadable, worst.compared, worst.value[0], worst.value[1], worst.value[2], worst.value[3],
      worst.value[4], worst.value[5]);
  EXPECT_GE(shapes, pole360_only ? 1 : test::sanitized_build() ? 7 : 60);
}

// The valence-360 poles run in LimitStencilLong (CTest label `long`: ctest -L long).
TEST(LimitStencil, EqualsEvaluatorOnAllOpenSubdivShapesAndSpot) {
  SUBDIV_REQUIRE_SHARED();
  compare_shared_shapes(false);
}

TEST(LimitStencilLong, EqualsEvaluatorOnValence360Poles) {
  SUBDIV_REQUIRE_SHARED();
  compare_shared_shapes(true);
}

TEST(LimitStencil, ChartExponentScalesDerivativesByPowersOfTwo) {
  const Mesh m = read_mesh(test::model("cube.obj"));
  const std::vector<LimitSample> samples = {{0, 0.3, 0.2, 0}, {0, 0.3, 0.2, 5}};
  const LimitStencilTable T = build_limit_stencils(m, samples);
  for (long k = 0; k < T.end(0); ++k) {
    const StencilWeights &a = T.weight(T.begin(0) + k), &b = T.weight(T.begin(1) + k);
    EXPECT_EQ(a[0], b[0]);
    for (int c = 1; c < 3; ++c) EXPECT_EQ(std::ldexp(a[c], -5), b[c]);
    for (int c = 3; c < 6; ++c) EXPECT_EQ(std::ldexp(a[c], -10), b[c]);
  }
}

}  // namespace
}  // namespace subdiv
