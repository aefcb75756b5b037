// Fairing energies and their gradients: the analytic per-point gradients equal Ceres
// automatic differentiation of the textbook formulas, and the energy gradients and
// least-squares Jacobians through the stencils equal central differences.
#include "test_mesh.h"
#include "test_paths.h"

#include "mesh/mesh_io.h"
#include "mesh/primitives.h"
#include "optimize/energy_density.h"
#include "optimize/fairing_energy.h"
#include "subdiv/eval/differential.h"
#include "subdiv/integrals/integrate.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <random>

namespace subdiv::optimize {
namespace {

using Jet = ceres::Jet<double, 18>;

// Textbook densities from the fundamental forms (do Carmo 3.3), templated for Jets.
template <class T>
void textbook(const T* x, T out[4]) {
  const T *P = x, *a = x + 3, *b = x + 6, *uu = x + 9, *uv = x + 12, *vv = x + 15;
  T N[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  auto dot = [](const T* p, const T* q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; };
  using std::sqrt;
  const T J = sqrt(dot(N, N));
  T n[3] = {N[0] / J, N[1] / J, N[2] / J};
  const T E = dot(a, a), F = dot(a, b), G = dot(b, b);
  const T L = dot(uu, n), M = dot(uv, n), NN = dot(vv, n);
  const T H = (E * NN - T(2) * F * M + G * L) / (T(2) * (E * G - F * F));
  const T K = (L * NN - M * M) / (E * G - F * F);
  out[0] = J;
  out[1] = dot(P, N) / T(3);
  out[2] = H * H * J;
  out[3] = (T(4) * H * H - T(2) * K) * J;
}

PointJet random_jet(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> U(-1, 1);
  PointJet d;
  for (auto& v : d) v = Vec3(U(rng), U(rng), U(rng));
  d[1] += Vec3(1.5, 0, 0);  // keep the chart away from folding
  d[2] += Vec3(0, 1.5, 0);
  for (int c = 1; c < kStencilParts; ++c) d[c] *= scale;
  return d;
}

TEST(EnergyDensity, AnalyticGradientsEqualCeresAutodiff) {
  std::mt19937 rng(5);
  double worst = 0;
  for (double scale : {1.0, 1e-6, 1e5}) {
    for (int trial = 0; trial < 50; ++trial) {
      const PointJet d = random_jet(rng, scale);
      Jet x[18], ref[4];
      for (int c = 0; c < 6; ++c)
        for (int i = 0; i < 3; ++i) x[3 * c + i] = Jet(d[c][i], 3 * c + i);
      textbook(x, ref);
      const double wts[4][4] = {{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}};
      for (int k = 0; k < 4; ++k) {
        DensityWeights w{wts[k][0], wts[k][1], wts[k][2], wts[k][3]};
        PointJet g;
        g.fill(Vec3(0, 0, 0));
        const Densities e = densities(d, w, &g);
        const double value[4] = {e.area, e.volume, e.willmore, e.thinplate};
        EXPECT_NEAR(value[k], ref[k].a, 1e-12 * std::abs(ref[k].a) + 1e-300) << k;
        double gmax = 0;
        for (int i = 0; i < 18; ++i) gmax = std::max(gmax, std::abs(ref[k].v[i]));
        for (int c = 0; c < 6; ++c)
          for (int i = 0; i < 3; ++i) {
            const double err = std::abs(g[c][i] - ref[k].v[3 * c + i]) / gmax;
            worst = std::max(worst, err);
            EXPECT_LE(err, 1e-10) << "density " << k << " part " << c << " scale " << scale;
          }
      }
    }
  }
  std::printf("worst relative gradient difference to autodiff: %.2e\n", worst);
}

TEST(EnergyDensity, ResidualsSquareToDensitiesAndJacobiansEqualCentralDifferences) {
  std::mt19937 rng(9);
  const DensityWeights w{0.7, 0, 1.3, 0.4};
  for (int trial = 0; trial < 30; ++trial) {
    const PointJet d = random_jet(rng, trial % 2 ? 1.0 : 1e-3);
    double r[7];
    PointJet jac[7];
    bool degenerate = false;
    const int n = residuals(d, w, r, jac, &degenerate);
    ASSERT_EQ(n, 7);
    ASSERT_FALSE(degenerate);
    const Densities e = densities(d, w, nullptr);
    double sum = 0;
    for (int k = 0; k < n; ++k) sum += r[k] * r[k];
    const double expect = w.area * e.area + w.willmore * e.willmore + w.thinplate * e.thinplate;
    EXPECT_NEAR(sum, expect, 1e-12 * expect);
    for (int c = 1; c < 6; ++c)
      for (int i = 0; i < 3; ++i) {
        const double h = 1e-6 * d[c].norm();
        PointJet dp = d, dm = d;
        dp[c][i] += h, dm[c][i] -= h;
        double rp[7], rm[7];
        residuals(dp, w, rp, nullptr, &degenerate);
        residuals(dm, w, rm, nullptr, &degenerate);
        for (int k = 0; k < n; ++k) {
          const double fd = (rp[k] - rm[k]) / (2 * h);
          double scale = 0;
          for (int cc = 1; cc < 6; ++cc) scale = std::max(scale, jac[k][cc].norm());
          EXPECT_NEAR(jac[k][c][i], fd, 1e-6 * scale) << "residual " << k << " part " << c;
        }
      }
  }
}

// E(X) of a whole cage against central differences over every coordinate.
void check_energy_gradient(const Mesh& m, const EnergyWeights& w, unsigned seed, const char* name) {
  QuadratureOptions qo;
  qo.order = 4;
  // Rings to a tail of 1e-6: deeper ones sit within 2^-20 of irregular boundary vertices (ngons'
  // valence-2 boundary corners need 28 rings at 1e-8), where curvature carries rounding of about
  // 1e-16 (lambda/mu)^n (limit_iterate.h) and the central differences see that noise, not the
  // gradient (their error grew like 1/h there: 6e-5, 4e-4, 4e-3 at h = 1e-4, 1e-5, 1e-6). At
  // 1e-6 the noise is about 3e-11 of the gradient's scale: h = 1e-4 (truncation ~h^2 below it).
  qo.ring_tol = 1e-6;
  const FairingQuadrature Q = build_fairing_quadrature(m, qo);
  std::vector<Vec3> X0;
  for (auto v : m.poly.vertices()) X0.push_back(m.poly.point(v));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-0.05, 0.05);
  std::vector<Vec3> X = X0;
  for (Vec3& x : X) x += Vec3(U(rng), U(rng), U(rng));
  const FairingEnergy E(Q, X0, w);
  std::vector<Vec3> g, gv;
  E.evaluate(X, &g, FairingEnergy::Kept::Volume, &gv);
  double gmax = 0, gvmax = 0;
  for (size_t v = 0; v < g.size(); ++v) gmax = std::max(gmax, g[v].norm()), gvmax = std::max(gvmax, gv[v].norm());
  double worst = 0, worst_v = 0;
  const double h = 1e-4;
  for (size_t v = 0; v < X.size(); ++v)
    for (int i = 0; i < 3; ++i) {
      std::vector<Vec3> Xp = X, Xm = X;
      Xp[v][i] += h, Xm[v][i] -= h;
      const EnergyTerms p = E.evaluate(Xp, nullptr), q = E.evaluate(Xm, nullptr);
      const double fd = (p.total - q.total) / (2 * h), fdv = (p.volume - q.volume) / (2 * h);
      worst = std::max(worst, std::abs(fd - g[v][i]) / gmax);
      worst_v = std::max(worst_v, std::abs(fdv - gv[v][i]) / gvmax);
    }
  std::printf("%s: %d samples, worst |grad - central difference| / max|grad|: energy %.2e, volume %.2e\n", name,
              Q.n_samples(), worst, worst_v);
  EXPECT_LE(worst, 1e-6) << name;
  EXPECT_LE(worst_v, 1e-6) << name;
}

TEST(FairingEnergy, GradientEqualsCentralDifferencesOnRandomCages) {
  EnergyWeights w;
  w.area = 1, w.willmore = 0.3, w.thinplate = 0.2, w.fidelity = 0.5;
  check_energy_gradient(make_box_grid(2), w, 1, "box grid (valence-3 EVs)");
  check_energy_gradient(read_mesh(test::model("ngons.obj")), w, 2, "ngons (boundary, n-gons)");
  // Creases (semi-sharp and infinite, iterated faces) but no cone corners: at a cone point
  // int H^2 dA diverges like log(1 / distance), and the truncated rings are no smooth function.
  Mesh creased = read_mesh(test::model("creased_cube.obj"));
  std::fill(creased.vertex_sharpness.begin(), creased.vertex_sharpness.end(), 0.0);
  if (!test::sanitized_build())  // iterated faces: StabilityTowardsIrregularVertices runs them instrumented
    check_energy_gradient(creased, w, 3, "creased cube without corners (iterated faces)");
  if (!test::sanitized_build()) check_energy_gradient(make_torus(6, 4, 2, 0.7), w, 4, "torus");  // regular: as above
}

// The fixed quadrature agrees with subdiv::integrate (the rings around EVs included).
TEST(FairingQuadrature, EnergiesAgreeWithIntegrate) {
  SUBDIV_SKIP_UNDER_SANITIZERS(
      "a quadrature sweep against integrate; both run instrumented in the other fairing and integral tests");
  for (const Mesh& m : {make_box_grid(3), read_mesh(test::model("genus2.obj")), make_torus(8, 5, 2, 0.6)}) {
    QuadratureOptions qo;
    qo.order = 8;
    qo.ring_tol = 1e-10;
    const FairingQuadrature Q = build_fairing_quadrature(m, qo);
    std::vector<Vec3> X;
    for (auto v : m.poly.vertices()) X.push_back(m.poly.point(v));
    const FairingEnergy E(Q, X, EnergyWeights{1, 1, 1, 0});
    const EnergyTerms t = E.evaluate(X, nullptr);
    IntegrateOptions io;
    io.tol = 1e-11;
    const LimitIntegrals I = integrate_limit_surface(m, io);
    EXPECT_NEAR(t.area, I.integrals[Integrand::Area], 1e-8 * I.integrals[Integrand::Area]);
    EXPECT_NEAR(t.volume, I.integrals[Integrand::Volume], 1e-8 * std::abs(I.integrals[Integrand::Volume]));
    EXPECT_NEAR(t.willmore, I.integrals[Integrand::H2], 1e-6 * I.integrals[Integrand::H2]);
    EXPECT_NEAR(t.thinplate, I.integrals[Integrand::ThinPlate], 1e-6 * I.integrals[Integrand::ThinPlate]);
  }
}

}  // namespace
}  // namespace subdiv::optimize
