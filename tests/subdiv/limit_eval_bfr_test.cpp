// The evaluator against OpenSubdiv: Bfr surfaces (exact on regular faces, converging with
// its approximation level near EVs) and Far's limit positions and normals at vertices.
#include "bfr_compare.h"
#include "eval_test_meshes.h"
#include "mesh/mesh_io.h"
#include "subdiv/eval/limit_eval.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <random>

using namespace subdiv;
using namespace subdiv::test;

TEST(LimitEvalBfr, QuadSphere) { check_against_bfr(quad_sphere(4, 0.02), "quad sphere 96"); }

TEST(LimitEvalBfr, PrismsWithNGonCaps) {
  for (int N : {3, 5, 7}) check_against_bfr(prism(N), ("prism " + std::to_string(N)).c_str());
}

TEST(LimitEvalBfr, Spot) {
  SUBDIV_REQUIRE_SHARED();
  const Mesh m = read_mesh(shared_dir() + "/models/meshes/spot_control_mesh.obj");
  check_against_bfr(m, "spot");
  check_vertex_limits(m, 1, "spot");  // n-gons: Far's Limit() is exact after one level
}

TEST(LimitEvalBfr, VertexLimitsEqualFar) {
  check_vertex_limits(quad_sphere(3, 0.03), 0, "quad sphere");
  check_vertex_limits(prism(6), 1, "prism 6");
}

// Deep dyadic points next to the valence-3 corners of a jittered cube and the valence-5
// and -7 face points of prism caps: our value equals a Far level-K limit point (K = 7).
TEST(LimitEvalBfr, DyadicPointsEqualFarLimitAtLevel7) {
  for (int which = 0; which < 2; ++which) {
    const Mesh m = which == 0 ? quad_sphere(1, 0.1) : prism(5);
    SCOPED_TRACE(which == 0 ? "cube" : "prism 5");
    LimitEvaluator ours(m);
    const int K = 7;
    const FarLimit far = far_limit(m, K);
    double worst = 0;
    for (int f = 0; f < ours.n_faces(); ++f) {
      const int size = ours.face_size(f);
      for (int i : {1, 2, 5}) {
        for (int j : {0, 1, 3}) {
          double u = std::ldexp(double(i), -K), v = std::ldexp(double(j), -K);
          if (size != 4) {  // next to the cap's centre: corner (1,1) of sub-face 0
            u = 0.5 - 0.5 * u * 2;
            v = 0.5 - 0.5 * v * 2;
          }
          const LimitPoint p = ours.evaluate(f, u, v);
          double best = 1e300;
          for (const Vec3& q : far.P) best = std::min(best, (q - p.P).norm());
          worst = std::max(worst, best);
        }
      }
    }
    EXPECT_LT(worst, 1e-12);
  }
}
