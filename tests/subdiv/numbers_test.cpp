// Numbers a user can trust: the limit surface of a mesh scaled by 1e-8 and 1e+8 scales as it
// should (positions and derivatives by s, normals unchanged, K by 1/s^2, H and k1, k2 by 1/s),
// compared point by point with the unscaled mesh; and on catmark_pole360 (valences 3 to 360)
// every evaluated position and normal is finite, normals are unit, and curvature is finite
// wherever it is defined (Differential::undefined_at_ev says where it is not).
#include "mesh/mesh_io.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace subdiv;

namespace {

Mesh scaled(Mesh m, double s) {
  for (auto v : m.poly.vertices()) m.poly.set_point(v, m.poly.point(v) * s);
  return m;
}

// Samples of every face: an (n+1) x (n+1) grid (in the first sub-face of n-gons), corners included.
template <class F>
void for_samples(const LimitEvaluator& e, F f, int n = 4, int face_stride = 1) {
  for (int face = 0; face < e.n_faces(); face += face_stride) {
    if (e.face_method(face) == FaceMethod::Hole) continue;
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double u = e.face_size(face) == 4 ? double(i) / n : 0.1 + 0.3 * i / n,
                     v = e.face_size(face) == 4 ? double(j) / n : 0.1 + 0.3 * j / n;
        if (e.face_domain_contains(face, u, v)) f(face, u, v);
      }
  }
}

}  // namespace

TEST(Numbers, ScaledMeshesGiveScaledGeometry) {
  for (const char* name : {"cube.obj", "creased_cube.obj", "genus2.obj", "torus_grid.obj", "valences.obj"}) {
    const Mesh base = read_mesh(test::model(name));
    const LimitEvaluator e0(base);
    for (double s : {1e-8, 1e8}) {
      const Mesh m = scaled(base, s);
      const LimitEvaluator e1(m);
      int points = 0, curved = 0;
      for_samples(e0, [&](int f, double u, double v) {
        const LimitPoint p0 = e0.evaluate(f, u, v), p1 = e1.evaluate(f, u, v);
        const Differential d0 = differential(p0), d1 = differential(p1);
        ++points;
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(p1.P[c], s * p0.P[c], 1e-12 * s * (1 + std::abs(p0.P[c]))) << name << " s=" << s;
          EXPECT_NEAR(d1.normal[c], d0.normal[c], 1e-9) << name << " s=" << s << " face " << f << " " << u << "," << v;
        }
        ASSERT_EQ(d1.undefined_at_ev, d0.undefined_at_ev);
        if (d0.undefined_at_ev || d0.degenerate) return;
        EXPECT_FALSE(d1.overflow);
        const double k = std::abs(d0.k1) + std::abs(d0.k2);
        if (k < 1e-9) return;  // flat: curvature is rounding there, nothing to scale
        ++curved;
        EXPECT_NEAR(d1.H * s, d0.H, 1e-7 * k) << name << " s=" << s;
        EXPECT_NEAR(d1.k1 * s, d0.k1, 1e-7 * k) << name << " s=" << s;
        EXPECT_NEAR(d1.k2 * s, d0.k2, 1e-7 * k) << name << " s=" << s;
        EXPECT_NEAR(d1.K * s * s, d0.K, 1e-7 * k * k) << name << " s=" << s;
      });
      EXPECT_GT(points, 100) << name;
      EXPECT_GT(curved, 20) << name;
    }
  }
}

TEST(Numbers, Pole360StaysFinite) {
  SUBDIV_REQUIRE_SHARED();
  const Mesh m = read_mesh(test::shared_dir() + "/models/opensubdiv/catmark_pole360.obj");
  int max_valence = 0;
  for (auto v : m.poly.vertices()) max_valence = std::max(max_valence, static_cast<int>(m.poly.valence(v)));
  ASSERT_EQ(max_valence, 360);
  const LimitEvaluator e(m);
  // Every 12th face in the ASan build (each face at the pole projects onto the 728-vector
  // eigenbasis: minutes instrumented); faces 0, 12, ... include pole faces, and StamEigen covers
  // the valence-360 eigenstructure itself there.
  const int stride = test::sanitized_build() ? 12 : 1;
  int points = 0;
  for_samples(
      e,
      [&](int f, double u, double v) {
        const LimitPoint p = e.evaluate(f, u, v);
        const Differential d = differential(p);
        ++points;
        for (int c = 0; c < 3; ++c)
          ASSERT_TRUE(std::isfinite(p.P[c]) && std::isfinite(d.normal[c])) << f << " " << u << "," << v;
        EXPECT_NEAR(d.normal.norm(), 1.0, 1e-9) << f << " " << u << "," << v;
        if (d.undefined_at_ev) {
          EXPECT_TRUE(p.at_ev);
          return;
        }
        for (double x : {d.K, d.H, d.k1, d.k2})
          EXPECT_TRUE(std::isfinite(x) || d.overflow) << f << " " << u << "," << v;
      },
      2, stride);
  EXPECT_GT(points, 1000 / stride);
  // Every face's first corner, (0, 0) in Bfr's parameterization: the valence-360 pole among them.
  for (int f = 0; f < e.n_faces(); f += stride) {
    const LimitPoint p = e.evaluate(f, 0, 0);
    const Differential d = differential(p);
    EXPECT_NEAR(d.normal.norm(), 1.0, 1e-9) << "corner of face " << f;
    for (int c = 0; c < 3; ++c) EXPECT_TRUE(std::isfinite(p.P[c])) << "corner of face " << f;
    if (!d.undefined_at_ev) {
      for (double x : {d.K, d.H}) EXPECT_TRUE(std::isfinite(x) || d.overflow) << "corner of face " << f;
    }
  }
}
