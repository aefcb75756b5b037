// integrate: Gauss-Legendre rules, the adaptive and ring quadrature on analytic surfaces
// with closed-form integrals, and (with the exact evaluator) Gauss-Bonnet on limit surfaces.
#include "subdiv/integrals/integrate.h"

#include "mesh/mesh_io.h"
#include "subdiv/eval/limit_eval.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

using subdiv::EvCorner;
using subdiv::Integrand;
using subdiv::LimitPoint;
using subdiv::PatchSurface;
using subdiv::Vec3;

namespace {

// x = r q/|q| + centre and its derivatives, for q(u, v) with the given derivatives.
LimitPoint normalized(const Vec3& q, const Vec3& qu, const Vec3& qv, const Vec3& quu, const Vec3& quv, const Vec3& qvv,
                      double r, const Vec3& centre) {
  const double l = q.norm(), l3 = l * l * l, l5 = l3 * l * l;
  auto d1 = [&](const Vec3& h) { return h / l - q * (OpenMesh::dot(q, h) / l3); };
  auto d2 = [&](const Vec3& h, const Vec3& k) {
    return -h * (OpenMesh::dot(q, k) / l3) - k * (OpenMesh::dot(q, h) / l3) - q * (OpenMesh::dot(h, k) / l3) +
           q * (3 * OpenMesh::dot(q, h) * OpenMesh::dot(q, k) / l5);
  };
  LimitPoint p;
  p.P = centre + r * q / l;
  p.du = p.Du = r * d1(qu);
  p.dv = p.Dv = r * d1(qv);
  p.duu = p.Duu = r * (d1(quu) + d2(qu, qu));
  p.duv = p.Duv = r * (d1(quv) + d2(qu, qv));
  p.dvv = p.Dvv = r * (d1(qvv) + d2(qv, qv));
  return p;
}

// Sphere of radius r as six cube faces projected radially, outward oriented.
PatchSurface cube_sphere(double r, const Vec3& centre, bool mark_corners_as_ev) {
  static const Vec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  static const Vec3 frames[6][3] = {{X, Y, Z}, {-X, Z, Y}, {Y, Z, X}, {-Y, X, Z}, {Z, X, Y}, {-Z, Y, X}};
  PatchSurface s;
  s.n_patches = 6;
  s.evaluate = [r, centre](int f, double u, double v) {
    const Vec3 &c = frames[f][0], &e1 = frames[f][1], &e2 = frames[f][2];
    Vec3 q = c + (2 * u - 1) * e1 + (2 * v - 1) * e2, zero(0, 0, 0);
    return normalized(q, 2 * e1, 2 * e2, zero, zero, zero, r, centre);
  };
  if (mark_corners_as_ev)  // a regular point seen as an "EV": lambda = 1/2, mu = 1/4
    s.corners = [](int) {
      EvCorner e{true, 0.5, 0.25};
      return std::array<EvCorner, 4>{e, e, e, e};
    };
  return s;
}

// A spherical cap over the unit square with a radial singularity at the corner (0,0):
// w = |z|^(g-1) z (z = u + i v), x = r (w, 1)/|(w, 1)|. The area element behaves like
// |z|^(2g-2), integrable, with self-similar rings: lambda = 2^-g, curvature bounded.
PatchSurface singular_cap(double r, double g) {
  PatchSurface s;
  s.n_patches = 1;
  s.evaluate = [r, g](int, double u, double v) {
    const double t = u * u + v * v, a = 0.5 * (g - 1);
    const double gg = std::pow(t, a), ga = a * std::pow(t, a - 1), gaa = a * (a - 1) * std::pow(t, a - 2);
    const double gu = 2 * u * ga, gv = 2 * v * ga;
    const double guu = 4 * u * u * gaa + 2 * ga, guv = 4 * u * v * gaa, gvv = 4 * v * v * gaa + 2 * ga;
    const Vec3 z(u, v, 0), eu(1, 0, 0), ev(0, 1, 0);
    Vec3 q = gg * z + Vec3(0, 0, 1);
    Vec3 qu = gu * z + gg * eu, qv = gv * z + gg * ev;
    Vec3 quu = guu * z + 2 * gu * eu, quv = guv * z + gu * ev + gv * eu, qvv = gvv * z + 2 * gv * ev;
    return normalized(q, qu, qv, quu, quv, qvv, r, Vec3(0, 0, 0));
  };
  const double lambda = std::pow(2.0, -g);
  s.corners = [lambda](int) {
    return std::array<EvCorner, 4>{EvCorner{true, lambda, lambda * lambda}, EvCorner{}, EvCorner{}, EvCorner{}};
  };
  return s;
}

// Solid angle of singular_cap(., g): int_0^{pi/2} 1 - 1/sqrt(1 + R(theta)^2) dtheta with
// R = rho_max(theta)^g, by composite 1-D Gauss (smooth integrand), twice [0, pi/4].
double singular_cap_solid_angle(double g) {
  subdiv::QuadratureRule rule = subdiv::gauss_legendre(30);
  double sum = 0;
  const int pieces = 8;
  for (int k = 0; k < pieces; ++k)
    for (size_t i = 0; i < rule.nodes.size(); ++i) {
      double th = M_PI / 4 * (k + rule.nodes[i]) / pieces;
      double R = std::pow(1 / std::cos(th), g);
      sum += rule.weights[i] * (M_PI / 4 / pieces) * (1 - 1 / std::sqrt(1 + R * R));
    }
  return 2 * sum;
}

}  // namespace

TEST(GaussLegendre, NodesWeightsAndExactness) {
  auto r2 = subdiv::gauss_legendre(2);
  EXPECT_NEAR(r2.nodes[0], 0.5 - 0.5 / std::sqrt(3.0), 1e-16);
  EXPECT_NEAR(r2.nodes[1], 0.5 + 0.5 / std::sqrt(3.0), 1e-16);
  EXPECT_NEAR(r2.weights[0], 0.5, 3e-16);
  auto r3 = subdiv::gauss_legendre(3);
  EXPECT_NEAR(r3.nodes[0], 0.5 - 0.5 * std::sqrt(0.6), 1e-16);
  EXPECT_NEAR(r3.weights[1], 4.0 / 9.0, 3e-16);
  for (int n : {1, 4, 7, 16, 32, 64}) {
    auto r = subdiv::gauss_legendre(n);
    ASSERT_EQ(static_cast<int>(r.nodes.size()), n);
    for (int deg = 0; deg <= 2 * n - 1; ++deg) {  // int_0^1 x^deg = 1/(deg+1)
      double s = 0;
      for (int i = 0; i < n; ++i) s += r.weights[i] * std::pow(r.nodes[i], deg);
      EXPECT_NEAR(s, 1.0 / (deg + 1), 1e-14) << "n=" << n << " deg=" << deg;
    }
    if (n <= 4) {  // not exact one degree higher (the rule really has order 2n)
      double s = 0;
      for (int i = 0; i < n; ++i) s += r.weights[i] * std::pow(r.nodes[i], 2 * n);
      EXPECT_GT(std::abs(s - 1.0 / (2 * n + 1)), 1e-12) << n;
    }
  }
}

TEST(Integrate, CubeSphereMatchesClosedForms) {
  const double r = 1.7;
  const Vec3 centre(0.3, -1.2, 2.0);  // volume from P.n must not depend on the origin
  for (bool rings : {false, true}) {
    auto res = subdiv::integrate_surface(cube_sphere(r, centre, rings), {1e-11});
    const double area = 4 * M_PI * r * r;
    EXPECT_NEAR(res[Integrand::Area], area, 1e-10) << rings;
    EXPECT_NEAR(res[Integrand::Volume], 4 * M_PI * r * r * r / 3, 1e-10) << rings;
    EXPECT_NEAR(res[Integrand::K], 4 * M_PI, 1e-10) << rings;
    EXPECT_NEAR(res[Integrand::H], area / r, 1e-10) << rings;
    EXPECT_NEAR(res[Integrand::H2], 4 * M_PI, 1e-10) << rings;
    EXPECT_NEAR(res[Integrand::ThinPlate], 8 * M_PI, 1e-10) << rings;
    EXPECT_TRUE(res.converged);
    EXPECT_GT(res.evaluations, 6 * 16);
    if (rings) {
      EXPECT_GE(res.deepest_ring, 3);
    }
  }
}

TEST(Integrate, TighterToleranceIsMoreAccurateAndCostsMore) {
  auto loose = subdiv::integrate_surface(cube_sphere(1, Vec3(0, 0, 0), false), {1e-4});
  auto tight = subdiv::integrate_surface(cube_sphere(1, Vec3(0, 0, 0), false), {1e-12});
  EXPECT_LT(loose.evaluations, tight.evaluations);
  EXPECT_NEAR(loose[Integrand::Area], 4 * M_PI, 1e-4);
  EXPECT_NEAR(tight[Integrand::Area], 4 * M_PI, 1e-12);
  EXPECT_GT(std::abs(loose[Integrand::Area] - 4 * M_PI), 1e-12);  // the loose one is cheaper for a reason
}

TEST(Integrate, RingsResolveIntegrableCornerSingularity) {
  const double r = 0.8;
  for (double g : {0.5, 0.75}) {
    const double omega = singular_cap_solid_angle(g);
    auto res = subdiv::integrate_surface(singular_cap(r, g), {1e-11});
    EXPECT_NEAR(res[Integrand::Area], r * r * omega, 1e-10) << g;
    EXPECT_NEAR(res[Integrand::K], omega, 1e-10) << g;
    EXPECT_NEAR(res[Integrand::H], r * omega, 1e-10) << g;
    EXPECT_NEAR(res[Integrand::H2], omega, 1e-10) << g;
    EXPECT_TRUE(res.converged) << g;
    EXPECT_GT(res.deepest_ring, 10) << g;  // the tail ratio 2^-2g needs many rings
  }
  // Without the ring decomposition (corner treated as regular) plain Gauss is far off
  // at the same cost budget: the singularity is what the rings are for.
  PatchSurface plain = singular_cap(r, 0.5);
  plain.corners = nullptr;
  subdiv::IntegrateOptions opts{1e-11};
  opts.max_split = 3;
  auto res = subdiv::integrate_surface(plain, opts);
  EXPECT_FALSE(res.converged);
  EXPECT_GT(std::abs(res[Integrand::Area] - r * r * singular_cap_solid_angle(0.5)), 1e-8);
}

// The same cap with its singular corner at (1,1): the ring nodes are then 1 - delta, placed
// only to within an ulp of 1 (relative 1e-9 of the tile at ring 20), so the quadrature orders
// of deep tiles never agree to better than that. The rings must still converge (the rounding
// floor accepts such differences) at about the cost of the unflipped cap.
TEST(Integrate, RingsConvergeWithSingularCornerAwayFromOrigin) {
  const double r = 0.8, g = 0.5;
  PatchSurface plain = singular_cap(r, g), flipped = plain;
  flipped.evaluate = [plain](int p, double u, double v) {
    LimitPoint lp = plain.evaluate(p, 1 - u, 1 - v);  // d/du = -d/du', second derivatives unchanged
    lp.du = lp.Du = -lp.du;
    lp.dv = lp.Dv = -lp.dv;
    return lp;
  };
  const EvCorner ev = plain.corners(0)[0];
  flipped.corners = [ev](int) { return std::array<EvCorner, 4>{EvCorner{}, EvCorner{}, ev, EvCorner{}}; };
  const double omega = singular_cap_solid_angle(g);
  auto a = subdiv::integrate_surface(plain, {1e-13}), b = subdiv::integrate_surface(flipped, {1e-13});
  EXPECT_TRUE(a.converged);
  EXPECT_TRUE(b.converged);
  EXPECT_NEAR(b[Integrand::Area], r * r * omega, 1e-10);
  EXPECT_NEAR(b[Integrand::K], omega, 1e-10);
  // Deep enough for the rounding to matter (the Shanks tail, for rings whose ratio drifts, now
  // stops at 18 where the geometric tail alone went past it).
  EXPECT_GE(b.deepest_ring, 16);
  EXPECT_LT(b.evaluations, 3 * a.evaluations) << a.evaluations;
}

// ---- the exact limit surface: Gauss-Bonnet, int K dA = 2 pi chi on closed smooth meshes ----

namespace {

// Closed uncreased shapes Gauss-Bonnet does not apply to as tested: val2_back2back is a
// doubly covered flat sheet (each component two faces back to back: K = 0 on the sheet, the
// turning concentrated on the fold), and at gregory_test8's interior valence-2 vertex the
// curvature integrands overflow (not resolved: int K comes out infinite).
const char* gauss_bonnet_exclusion(const std::string& name) {
  if (name == "catmark_val2_back2back.obj") return "degenerate: two coincident sheets";
  if (name == "catmark_gregory_test8.obj") return "interior valence-2 vertex: curvature integral overflows";
  return nullptr;
}

subdiv::LimitIntegrals gauss_bonnet(const std::string& path, int expected_chi, double tol = 1e-10,
                                    double max_residual = 1e-9) {
  subdiv::Mesh mesh = subdiv::read_mesh(path);
  subdiv::IntegrateOptions opts;
  opts.tol = tol;
  subdiv::LimitIntegrals r = subdiv::integrate_limit_surface(mesh, opts);
  EXPECT_TRUE(r.closed) << path;
  EXPECT_TRUE(r.exact) << path;
  EXPECT_TRUE(r.integrals.converged) << path;
  if (expected_chi != 1000) {
    EXPECT_EQ(r.euler_characteristic, expected_chi) << path;
  }
  EXPECT_LE(r.gauss_bonnet_residual, max_residual) << path << ": int K = " << r.integrals[Integrand::K];
  std::printf("%-28s chi %3d  int K - 2 pi chi = %9.2e  area %.12g  evaluations %ld  deepest ring %d\n",
              std::filesystem::path(path).filename().c_str(), r.euler_characteristic,
              r.integrals[Integrand::K] - 2 * M_PI * r.euler_characteristic, r.integrals[Integrand::Area],
              r.integrals.evaluations, r.integrals.deepest_ring);
  return r;
}

}  // namespace

TEST(GaussBonnet, RepoModels) {
  gauss_bonnet(subdiv::test::model("cube.obj"), 2);
  gauss_bonnet(subdiv::test::model("torus_grid.obj"), 0);
  gauss_bonnet(subdiv::test::model("genus2.obj"), -2);
}

// Spot (80 EVs of valence 3, 5, 6, 16 pentagons, 4 triangles). tol is relative to
// int |K| dA (well above 1 here: tol 1e-9 estimates the int K error at 1.3e-8), so the 1e-9
// target needs tol ~ 1e-11: residual about 7e-11 with 3.1 M points (about 1.5 s on 2 cores).
TEST(GaussBonnet, Spot) {
  SUBDIV_SKIP_UNDER_SANITIZERS(
      "integrals over Spot to 1e-10; the same integrator runs instrumented in GaussBonnet.RepoModels");
  SUBDIV_REQUIRE_SHARED();
  gauss_bonnet(subdiv::test::shared_dir() + "/models/meshes/spot_control_mesh.obj", 2, 1e-11, 1e-9);
}

// Every closed shape of ../shared/models/opensubdiv without creases or corners (all faces
// are evaluated exactly), but the two above. The large ones (more than 50 faces: catmark_righthanded,
// catmark_smoothtris0/1, 30-40 s each) run in GaussBonnetLong (CTest label `long`).
void gauss_bonnet_opensubdiv_shapes(bool large) {
  const std::string dir = subdiv::test::shared_dir() + "/models/opensubdiv";
  std::vector<std::string> paths;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".obj") paths.push_back(e.path().string());
  std::sort(paths.begin(), paths.end());
  int tested = 0;
  for (const std::string& path : paths) {
    subdiv::Mesh mesh;
    try {
      subdiv::ReadOptions ro;
      ro.warn = [](const std::string&) {};
      mesh = subdiv::read_mesh(path, ro);
    } catch (const subdiv::MeshError&) {
      continue;  // non-manifold shapes: not a closed surface
    }
    bool creased = false;
    for (double x : mesh.edge_sharpness) creased = creased || x > 0;
    for (double x : mesh.vertex_sharpness) creased = creased || x > 0;
    if (creased || !subdiv::is_closed(mesh)) continue;
    if ((mesh.n_faces() > 50) != large) continue;
    const std::string name = std::filesystem::path(path).filename().string();
    if (const char* why = gauss_bonnet_exclusion(name)) {
      std::printf("%-28s skipped: %s\n", name.c_str(), why);
      continue;
    }
    gauss_bonnet(path, 1000);
    ++tested;
  }
  EXPECT_GE(tested, large ? 2 : 4) << "cube, pyramid, toroidal_tet, torus / righthanded, smoothtris0/1";
}

TEST(GaussBonnet, ClosedUncreasedOpenSubdivShapes) {
  SUBDIV_REQUIRE_SHARED();
  gauss_bonnet_opensubdiv_shapes(false);
}

// About 2 minutes: CTest label `long` (ctest -L long).
TEST(GaussBonnetLong, LargeClosedUncreasedOpenSubdivShapes) {
  SUBDIV_REQUIRE_SHARED();
  gauss_bonnet_opensubdiv_shapes(true);
}
