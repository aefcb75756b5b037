// Integrals on limit surfaces with semi-sharp tags (issue: semi-sharp creases made exact).
//
// Three independent checks on every ../shared shape with semi-sharp creases or corners:
// - the error estimate is a promise: each integral at the default tolerance (and at 1e-6) lies
//   within its estimate of the same integral at a far tighter tolerance (1e-11);
// - Gauss-Bonnet closes to 1e-9 (relative) where it applies, and says converged;
// - area and volume against a sequence of uniform limit-position refinements extrapolated
//   (Richardson in h^2, h^4), which uses no quadrature of ours at all.
// And: gauss_bonnet.converged is false when the residual is above the tolerance.
#include "mesh/mesh_io.h"
#include "subdiv/integrals/integrate.h"
#include "subdiv/refine/refine.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

using subdiv::Integrand;
using subdiv::LimitIntegrals;
using subdiv::Mesh;

namespace {

Mesh read_shape(const std::string& name) {
  subdiv::ReadOptions ro;
  ro.warn = [](const std::string&) {};
  return subdiv::read_mesh(subdiv::test::shared_dir() + "/models/opensubdiv/" + name + ".obj", ro);
}

LimitIntegrals integrate(const Mesh& m, double tol) {
  subdiv::IntegrateOptions o;
  o.tol = tol;
  return subdiv::integrate_limit_surface(m, o);
}

// The semi-sharp shapes (sharpness 0.1 .. 9, Chaikin and uniform decay, creases meeting at
// corners, crease loops, a boundary, triangles); the sanitizer build takes every fourth.
std::vector<std::string> semisharp_shapes() {
  return subdiv::test::sanitizer_subset(std::vector<std::string>{
      "catmark_cube_creases1", "catmark_cubes_semisharp", "catmark_pyramid_creases0", "catmark_pyramid_creases1",
      "catmark_pyramid_creases2", "catmark_torus_creases0", "catmark_chaikin0", "catmark_chaikin1",
      "catmark_gregory_test7", "catmark_tent_creases0"});
}

}  // namespace

TEST(SemiSharpIntegrals, ErrorEstimatesBoundTheErrorAgainstATighterTolerance) {
  SUBDIV_REQUIRE_SHARED();
  for (const std::string& name : semisharp_shapes()) {
    const Mesh m = read_shape(name);
    const LimitIntegrals ref = integrate(m, 1e-11);
    for (double tol : {1e-6, 1e-8}) {
      const LimitIntegrals r = integrate(m, tol);
      for (int i = 0; i < subdiv::kIntegrandCount; ++i) {
        const double v = r.integrals.value[i], e = r.integrals.error[i];
        const double rv = ref.integrals.value[i], re = ref.integrals.error[i];
        if (!std::isfinite(v) || !std::isfinite(e) || !std::isfinite(rv) || !std::isfinite(re)) continue;
        const double actual = std::abs(v - rv);
        EXPECT_LE(actual, e + re + 1e-13 * std::abs(rv))
            << name << " tol " << tol << ": " << subdiv::integrand_name(Integrand(i)) << " = " << v
            << " (estimate " << e << "), reference " << rv << " (estimate " << re << ")";
        // and the estimate is within what was asked for (each integral's tolerance share)
        EXPECT_LE(e, 10 * tol * std::max(1.0, std::abs(rv))) << name << " " << subdiv::integrand_name(Integrand(i));
      }
    }
  }
}

TEST(SemiSharpIntegrals, GaussBonnetClosesAndSaysConverged) {
  SUBDIV_REQUIRE_SHARED();
  for (const std::string& name : semisharp_shapes()) {
    const LimitIntegrals r = integrate(read_shape(name), 1e-10);
    ASSERT_TRUE(r.gauss_bonnet.applicable) << name;
    const double scale = 2 * M_PI * std::max(1, std::abs(r.gauss_bonnet.chi_pieces));
    EXPECT_LE(r.gauss_bonnet_residual / scale, 1e-9) << name << ": residual " << r.gauss_bonnet_residual;
    EXPECT_TRUE(r.gauss_bonnet.converged) << name;
    std::printf("%-26s GB residual %.2e\n", name.c_str(), r.gauss_bonnet_residual);
  }
}

TEST(SemiSharpIntegrals, GaussBonnetNotConvergedWhenTheResidualIsAboveTolerance) {
  SUBDIV_REQUIRE_SHARED();
  // Rings cut after 2 of the 8 a sharpness-5 cube corner needs: the curvature that arrives at
  // ring 5 is missed, the residual is about 1, and the verdict must say so.
  subdiv::IntegrateOptions o;
  o.tol = 1e-8;
  o.max_ring_depth = 2;
  const LimitIntegrals r = subdiv::integrate_limit_surface(read_shape("catmark_cube_creases1"), o);
  EXPECT_GT(r.gauss_bonnet_residual, 1e-3);
  EXPECT_FALSE(r.gauss_bonnet.converged);
  ASSERT_FALSE(r.gauss_bonnet.unconverged.empty());
  EXPECT_NE(r.gauss_bonnet.unconverged.back().find("residual"), std::string::npos);
}

namespace {

// Area and enclosed volume of the level-L uniform refinement with its vertices at their exact
// limit positions, each quad as two triangles (the polyhedron converges like h^2).
std::array<double, 2> limit_polyhedron(const Mesh& m, int levels) {
  subdiv::RefineOptions ro;
  ro.limit = true;
  const subdiv::Polygons p = subdiv::refine_uniform(m, levels, ro);
  double area = 0, volume = 0;
  auto tri = [&](int a, int b, int c) {
    const auto &A = p.points[a], &B = p.points[b], &C = p.points[c];
    const double u[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, w[3] = {C[0] - A[0], C[1] - A[1], C[2] - A[2]};
    const double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
    area += 0.5 * std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    volume += (A[0] * (B[1] * C[2] - B[2] * C[1]) - A[1] * (B[0] * C[2] - B[2] * C[0]) +
               A[2] * (B[0] * C[1] - B[1] * C[0])) / 6;
  };
  for (size_t f = 0; f < p.n_faces(); ++f) {
    const int* v = &p.face_vertices[p.face_offsets[f]];
    for (int k = 1; k + 1 < p.face_size(f); ++k) tri(v[0], v[k], v[k + 1]);
  }
  return {area, volume};
}

}  // namespace

// Richardson over levels L, L+1, L+2 (errors c2 h^2 + c4 h^4 + ...): the extrapolated value and,
// as its uncertainty, its change from the two-level extrapolation.
TEST(SemiSharpIntegrals, AreaAndVolumeAgainstExtrapolatedLimitRefinement) {
  SUBDIV_REQUIRE_SHARED();
  SUBDIV_SKIP_UNDER_SANITIZERS("uniform refinements to 400k faces; refinement runs instrumented elsewhere");
  struct Case {
    const char* name;
    int level;  // first level: past the tags' sharp levels, so that h^2 leads
  };
  for (const Case c : {Case{"catmark_cube_creases1", 6}, Case{"catmark_torus_creases0", 4},
                       Case{"catmark_pyramid_creases0", 5}}) {
    const Mesh m = read_shape(c.name);
    const LimitIntegrals r = integrate(m, 1e-10);
    std::array<std::array<double, 2>, 3> s;
    for (int k = 0; k < 3; ++k) s[k] = limit_polyhedron(m, c.level + k);
    for (int q = 0; q < 2; ++q) {
      const double r1a = (4 * s[1][q] - s[0][q]) / 3, r1b = (4 * s[2][q] - s[1][q]) / 3;
      const double r2 = (16 * r1b - r1a) / 15;
      const double uncertainty = std::abs(r2 - r1b);
      const double ours = r.integrals.value[q == 0 ? int(Integrand::Area) : int(Integrand::Volume)];
      EXPECT_LE(std::abs(ours - r2), 2 * uncertainty + 1e-9 * std::abs(r2))
          << c.name << (q == 0 ? " area " : " volume ") << ours << " vs extrapolated " << r2 << " +- "
          << uncertainty;
      std::printf("%-26s %s: integral %.12f, extrapolated refinement %.12f (+- %.1e)\n", c.name,
                  q == 0 ? "area  " : "volume", ours, r2, uncertainty);
    }
  }
}
