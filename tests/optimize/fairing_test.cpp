// Fairing against analytic optima: the plane, the catenoid (and its non-existence beyond the
// critical height), the round sphere (Willmore 4 pi) and the Clifford torus (2 pi^2, R/r =
// sqrt 2; Marques and Neves 2014). Fixed vertices are bit-identical; tags survive.
#include "test_mesh.h"
#include "test_paths.h"

#include "mesh/mesh_io.h"
#include "mesh/primitives.h"
#include "optimize/fairing.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/refine/topology.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

namespace subdiv::optimize {
namespace {

// Limit-surface points: every face at an n x n grid of (u, v).
std::vector<Vec3> limit_points(const Mesh& m, int n) {
  const LimitEvaluator eval(m);
  std::vector<Vec3> out;
  for (int f = 0; f < eval.n_faces(); ++f)
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n; ++j) out.push_back(eval.evaluate(f, double(i) / n, double(j) / n).P);
  return out;
}

FairingOptions options(double area, double willmore, Solver s = Solver::LBFGS) {
  FairingOptions o;
  o.weights.area = area;
  o.weights.willmore = willmore;
  o.solver = s;
  o.max_iterations = 3000;
  o.tol = 1e-9;
  return o;
}

// 6 x 6 quads in z = 0; the boundary and its neighbouring ring fixed, the inner 3 x 3 vertices
// lifted by a bump: its area minimum is the plane, a quadratic minimum.
Mesh lifted_plane(std::vector<char>& fixed) {
  const int n = 6;
  std::vector<Vec3> pts;
  std::vector<std::vector<int>> faces;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) pts.push_back(Vec3(i, j, 0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      faces.push_back({j * (n + 1) + i, j * (n + 1) + i + 1, (j + 1) * (n + 1) + i + 1, (j + 1) * (n + 1) + i});
  Mesh m = test::make_mesh(pts, faces);
  fixed.assign(m.n_vertices(), 1);
  for (int j = 2; j <= n - 2; ++j)
    for (int i = 2; i <= n - 2; ++i) {
      fixed[j * (n + 1) + i] = 0;
      m.poly.point(m.poly.vertex_handle(j * (n + 1) + i))[2] = 0.4 * std::sin(i) * std::cos(0.7 * j) + 0.3;
    }
  return m;
}

// The largest |z| of the limit surface after minimising the lifted plane's area with `o`.
double flattened(const FairingOptions& o, const char* label) {
  std::vector<char> fixed;
  const Mesh m = lifted_plane(fixed);
  const FairingResult R = fair(m, fixed, o);
  EXPECT_EQ(R.status, FairingStatus::Converged) << label << ": " << R.message;
  EXPECT_LE(R.iterations, o.max_iterations) << label;
  double zmax = 0;
  for (const Vec3& p : limit_points(R.mesh, 6)) zmax = std::max(zmax, std::abs(p[2]));
  std::printf("%s: max |z| %.2e after %d iterations (%s)\n", label, zmax, R.iterations, R.message.c_str());
  return zmax;
}

TEST(Fairing, AreaMinimisationFlattensALiftedPlane) {
  FairingOptions o = options(1, 0, Solver::LevenbergMarquardt);
  o.tol = 1e-30;  // area changes like z^2: a relative change of 1e-16 is |z| ~ 1e-8
  EXPECT_LE(flattened(o, "plane"), 1e-8);
}

// The same lifted plane with the defaults (L-BFGS, tol 1e-9 as the CLI, gtol): the gradient
// criterion, not the energy change (which stalls at |z| ~ sqrt(tol) ~ 3e-5: area changes like z^2),
// decides, so the quadratic minimum is reached to 1e-8.
TEST(Fairing, DefaultsReachAQuadraticMinimumByTheGradient) {
  FairingOptions o;
  o.weights.area = 1;
  o.tol = 1e-9;
  o.max_iterations = 500;
  EXPECT_LE(flattened(o, "plane (defaults)"), 1e-8);
}

// --max-iter counts every iteration: the augmented-Lagrangian rounds of a kept volume share it
// (they ran 1,008 iterations with a limit of 500 before).
TEST(Fairing, TheIterationLimitCountsEveryRound) {
  const Mesh m = make_box_grid(3);
  FairingOptions o = options(1, 0);
  o.keep = Keep::Volume;
  o.weights.fidelity = 0.01;  // not scale invariant: the augmented-Lagrangian path
  for (int limit : {5, 40}) {
    o.max_iterations = limit;
    const FairingResult R = fair(m, std::vector<char>(m.n_vertices(), 0), o);
    EXPECT_EQ(R.constraint_method, "augmented-lagrangian");
    EXPECT_LE(R.iterations, limit) << R.message;
    int last = 0;
    for (const IterationInfo& it : R.history) last = std::max(last, it.iteration);
    EXPECT_LE(last, limit) << R.message;
    if (R.status == FairingStatus::MaxIterations) {
      EXPECT_NE(R.message.find("iteration limit"), std::string::npos) << R.message;
    }
  }
}

// An energy that reaches zero (Willmore of a flat grid, its boundary fixed) is no quadrature
// mismatch and no failure: both sides are compared against a floor tied to the surface's size.
TEST(Fairing, AVanishingEnergyIsNoMismatch) {
  const Mesh plane = read_mesh(test::model("plane_grid.obj"));
  FairingOptions o = options(0, 1);
  o.max_iterations = 50;
  const FairingResult R = fair(plane, parse_vertex_selection(plane, "boundary"), o);
  EXPECT_EQ(R.status, FairingStatus::Converged) << R.message;
  EXPECT_LE(R.quadrature_mismatch, o.quadrature_check) << R.message;
  EXPECT_LE(R.after.integrals[Integrand::H2], 1e-12);
}

// --displacement D: the fidelity weight balances the other terms at an RMS displacement of D
// times the diagonal; the optimum moves less than that, and a larger D moves it further.
TEST(Fairing, FidelityDisplacementSetsTheWeightFromTheInput) {
  const Mesh m = make_box_grid(2);
  const std::vector<char> none(m.n_vertices(), 0);
  const std::vector<Vec3> X0 = mesh_points(m);
  const double d = bbox_diagonal(X0);
  double previous = 0;
  for (double D : {0.001, 0.01, 0.1}) {
    FairingOptions o;
    o.weights.thinplate = 1;
    o.fidelity_displacement = D;
    o.max_iterations = 300;
    const FairingResult R = fair(m, none, o);
    ASSERT_NE(R.status, FairingStatus::Failed) << R.message;
    const double expect_w = R.before.integrals[Integrand::ThinPlate] / (double(m.n_vertices()) * D * D);
    EXPECT_NEAR(R.fidelity_weight, expect_w, 1e-12 * expect_w);
    double s2 = 0;
    const std::vector<Vec3> X = mesh_points(R.mesh);
    for (size_t v = 0; v < X.size(); ++v) s2 += (X[v] - X0[v]).sqrnorm();
    const double rms = std::sqrt(s2 / double(X.size())) / d;
    std::printf("displacement %.3g: weight %.4g, RMS moved %.3g of the diagonal\n", D, R.fidelity_weight, rms);
    EXPECT_LT(rms, D);
    EXPECT_GT(rms, previous);
    previous = rms;
  }
  FairingOptions both;
  both.weights.thinplate = 1;
  both.weights.fidelity = 1;
  both.fidelity_displacement = 0.01;
  EXPECT_THROW(fair(m, none, both), std::invalid_argument);
}

// The catenoid r = a cosh(z / a) through circles of radius rb at z = +-h: the larger root a.
double catenoid_a(double rb, double h) {
  // a cosh(h/a) = rb has roots for h/rb below 0.6627; the stable one is the larger.
  double lo = h / 1.1997, hi = rb;  // 1.1997 = argmin of cosh(t)/t: below it the small root
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid * std::cosh(h / mid) > rb ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Fairing, CatenoidBetweenTwoFixedRings) {
  const int around = 24, along = 8;
  const double h = 0.5;
  const Mesh m = make_tube(around, along, 1.0, h);
  std::vector<char> fixed(m.n_vertices(), 0);
  for (int i = 0; i < around; ++i) fixed[i] = fixed[along * around + i] = 1;
  const FairingResult R = fair(m, fixed, options(1, 0));
  ASSERT_EQ(R.status, FairingStatus::Converged) << R.message;
  // The limit boundary curves: their mean radius (planar at z = +-h).
  const LimitEvaluator eval(R.mesh);
  double rb = 0, neck = INFINITY;
  int nb = 0;
  for (int i = 0; i < around; ++i)
    for (int k = 0; k < 8; ++k) {
      const Vec3 p = eval.evaluate(i, k / 8.0, 0).P;  // bottom ring faces 0..around-1, v = 0
      EXPECT_NEAR(p[2], -h, 1e-12);
      rb += std::hypot(p[0], p[1]);
      ++nb;
    }
  rb /= nb;
  for (const Vec3& p : limit_points(R.mesh, 16)) neck = std::min(neck, std::hypot(p[0], p[1]));
  const double a = catenoid_a(rb, h);
  const double area = M_PI * a * (2 * h + a * std::sinh(2 * h / a));
  const double got = R.after.integrals[Integrand::Area];
  std::printf("catenoid: boundary radius %.6f, area %.6f vs %.6f (%.3f%%), neck %.6f vs %.6f (%.3f%%), %d iterations\n",
              rb, got, area, 100 * (got - area) / area, neck, a, 100 * (neck - a) / a, R.iterations);
  EXPECT_NEAR(got, area, 0.002 * area);
  EXPECT_NEAR(neck, a, 0.005 * a);
  EXPECT_GE(got, area * (1 - 1e-6));  // the catenoid is the minimum
}

TEST(Fairing, CatenoidBeyondTheCriticalHeightReportsThePinchingNeck) {
  SUBDIV_SKIP_UNDER_SANITIZERS("a long solve to a fold; CatenoidBetweenTwoFixedRings runs the same code instrumented");
  const int around = 16, along = 8;
  const Mesh m = make_tube(around, along, 1.0, 0.85);  // h / r = 0.85 > 0.6627
  std::vector<char> fixed(m.n_vertices(), 0);
  for (int i = 0; i < around; ++i) fixed[i] = fixed[along * around + i] = 1;
  FairingOptions o = options(1, 0);
  o.max_iterations = 500;
  const FairingResult R = fair(m, fixed, o);
  std::printf("beyond critical: %s: %s\n", status_name(R.status), R.message.c_str());
  EXPECT_EQ(R.status, FairingStatus::Degenerate) << R.message;
  EXPECT_NE(R.message.find("folded"), std::string::npos);
}

TEST(Fairing, WillmoreSphereFromACubeCage) {
  SUBDIV_SKIP_UNDER_SANITIZERS(
      "a long Willmore solve; the energy and solver run instrumented in AreaMinimisationFlattensALiftedPlane and the "
      "gradient tests");
  const Mesh m = make_box_grid(4);  // 96 faces, 8 EVs of valence 3
  FairingOptions o = options(0, 1);
  o.keep = Keep::Volume;
  const FairingResult R = fair(m, std::vector<char>(m.n_vertices(), 0), o);
  ASSERT_EQ(R.status, FairingStatus::Converged) << R.message;
  const double W = R.after.integrals[Integrand::H2];
  const std::vector<Vec3> P = limit_points(R.mesh, 8);
  Vec3 c(0, 0, 0);
  for (const Vec3& p : P) c += p;
  c /= double(P.size());
  double rmin = INFINITY, rmax = 0;
  for (const Vec3& p : P) rmin = std::min(rmin, (p - c).norm()), rmax = std::max(rmax, (p - c).norm());
  std::printf("sphere: W %.8f vs 4 pi %.8f (%.4f%%), radius spread %.4f%%, volume %.12f vs %.12f, %d iterations, %s\n",
              W, 4 * M_PI, 100 * (W - 4 * M_PI) / (4 * M_PI), 100 * (rmax - rmin) / rmax, R.kept_after, R.kept_before,
              R.iterations, R.constraint_method.c_str());
  EXPECT_NEAR(W, 4 * M_PI, 0.005 * 4 * M_PI);
  EXPECT_GE(W, 4 * M_PI - 1e-6);
  EXPECT_LE((rmax - rmin) / rmax, 0.01);
  EXPECT_NEAR(R.kept_after, R.kept_before, 1e-9 * R.kept_before);
}

// Area with the volume kept is not scale invariant: the augmented-Lagrangian path. The
// isoperimetric optimum is the round sphere; the cage's limit surface gets close to it.
TEST(Fairing, AreaWithVolumeKeptByAugmentedLagrangian) {
  const Mesh m = make_box_grid(3);
  FairingOptions o = options(1, 0);
  o.keep = Keep::Volume;
  const FairingResult R = fair(m, std::vector<char>(m.n_vertices(), 0), o);
  ASSERT_EQ(R.status, FairingStatus::Converged) << R.message;
  EXPECT_EQ(R.constraint_method, "augmented-lagrangian");
  const double V = R.kept_after, A = R.after.integrals[Integrand::Area];
  const double sphere_area = std::cbrt(36 * M_PI * V * V);  // the area of the sphere of volume V
  std::printf("area with volume kept: volume %.12f vs %.12f (%.1e), area %.6f vs sphere %.6f (%+.4f%%), %d rounds\n", V,
              R.kept_before, (V - R.kept_before) / R.kept_before, A, sphere_area, 100 * (A - sphere_area) / sphere_area,
              R.outer_rounds);
  EXPECT_NEAR(V, R.kept_before, 1e-9 * R.kept_before);
  EXPECT_GE(A, sphere_area * (1 - 1e-9));  // the isoperimetric inequality
  EXPECT_LE(A, sphere_area * 1.01);
}

TEST(Fairing, WillmoreTorusBecomesTheCliffordTorus) {
  SUBDIV_SKIP_UNDER_SANITIZERS("a long Willmore solve on a torus (as WillmoreSphereFromACubeCage)");
  const Mesh m = make_torus(24, 12, 3, 1);  // R / r = 3
  const FairingResult R = fair(m, std::vector<char>(m.n_vertices(), 0), options(0, 1));
  ASSERT_EQ(R.status, FairingStatus::Converged) << R.message;
  const double W = R.after.integrals[Integrand::H2];
  const std::vector<Vec3> P = limit_points(R.mesh, 8);
  Vec3 c(0, 0, 0);
  for (const Vec3& p : P) c += p;
  c /= double(P.size());
  double rho_min = INFINITY, rho_max = 0;
  for (const Vec3& p : P) {
    const double rho = std::hypot(p[0] - c[0], p[1] - c[1]);
    rho_min = std::min(rho_min, rho), rho_max = std::max(rho_max, rho);
  }
  const double ratio = (rho_max + rho_min) / (rho_max - rho_min);
  std::printf("torus: W %.6f vs 2 pi^2 %.6f (%.3f%%), R/r %.5f vs %.5f (%.3f%%), %d iterations\n", W, 2 * M_PI * M_PI,
              100 * (W - 2 * M_PI * M_PI) / (2 * M_PI * M_PI), ratio, std::sqrt(2.0),
              100 * (ratio - std::sqrt(2.0)) / std::sqrt(2.0), R.iterations);
  EXPECT_NEAR(W, 2 * M_PI * M_PI, 0.005 * 2 * M_PI * M_PI);
  EXPECT_NEAR(ratio, std::sqrt(2.0), 0.01 * std::sqrt(2.0));
}

// Within the CLI's default limit (500) the torus either converges or the message says why it
// stopped and how close it is (the Moebius group's flat directions slow the last digits).
TEST(Fairing, WillmoreTorusWithinTheDefaultLimit) {
  SUBDIV_SKIP_UNDER_SANITIZERS("a long Willmore solve on a torus (as WillmoreSphereFromACubeCage)");
  const Mesh m = make_torus(24, 12, 3, 1);
  FairingOptions o;
  o.weights.willmore = 1;
  o.tol = 1e-9;
  o.max_iterations = 500;
  const FairingResult R = fair(m, std::vector<char>(m.n_vertices(), 0), o);
  const double W = R.after.integrals[Integrand::H2];
  std::printf("torus (limit 500): %s after %d iterations: %s; W %.6f vs 2 pi^2 %.6f\n", status_name(R.status),
              R.iterations, R.message.c_str(), W, 2 * M_PI * M_PI);
  EXPECT_LE(R.iterations, 500);
  ASSERT_TRUE(R.status == FairingStatus::Converged || R.status == FairingStatus::MaxIterations) << R.message;
  if (R.status == FairingStatus::MaxIterations) {
    EXPECT_NE(R.message.find("relative energy change"), std::string::npos) << R.message;
    EXPECT_NE(R.message.find("gradient norm"), std::string::npos) << R.message;
  }
  EXPECT_NEAR(W, 2 * M_PI * M_PI, 0.01 * 2 * M_PI * M_PI);
  if (R.status != FairingStatus::MaxIterations) return;
  // "How close" is an estimate: against the same solve run to convergence, within a factor of 10.
  o.max_iterations = 3000;
  const FairingResult L = fair(m, std::vector<char>(m.n_vertices(), 0), o);
  ASSERT_EQ(L.status, FairingStatus::Converged) << L.message;
  const double gap = (R.quadrature_after.total - L.quadrature_after.total) / L.quadrature_after.total;
  std::printf("torus: estimated remaining %.2e, actual %.2e (relative)\n", R.estimated_remaining, gap);
  ASSERT_TRUE(std::isfinite(R.estimated_remaining)) << R.message;
  EXPECT_NE(R.message.find("above its limit"), std::string::npos) << R.message;
  EXPECT_LT(R.estimated_remaining, 10 * gap);
  EXPECT_GT(R.estimated_remaining, 0.1 * gap);
}

TEST(Fairing, FixedVerticesAreBitIdenticalAndTagsSurvive) {
  SUBDIV_SKIP_UNDER_SANITIZERS("a long solve; fixed vertices are also checked by CatenoidBetweenTwoFixedRings");
  // Creases (semi-sharp and infinite) and a semi-sharp corner; no infinitely sharp cone
  // corner, where int k^2 dA diverges.
  Mesh m = read_mesh(test::model("creased_cube.obj"));
  m.vertex_sharpness[0] = 0;
  std::vector<char> fixed(m.n_vertices(), 0);
  fixed[0] = fixed[3] = fixed[6] = 1;
  FairingOptions o;
  o.weights.thinplate = 1;
  o.weights.fidelity = 0.1;
  o.max_iterations = 30;
  for (Solver s : {Solver::LevenbergMarquardt, Solver::Dogleg, Solver::LBFGS, Solver::NonlinearCG}) {
    o.solver = s;
    const FairingResult R = fair(m, fixed, o);
    EXPECT_TRUE(R.status == FairingStatus::Converged || R.status == FairingStatus::MaxIterations)
        << solver_name(s) << ": " << R.message;
    EXPECT_LT(R.after.integrals[Integrand::ThinPlate], R.before.integrals[Integrand::ThinPlate]) << solver_name(s);
    bool moved = false;
    for (auto v : m.poly.vertices()) {
      const Vec3 a = m.poly.point(v), b = R.mesh.poly.point(v);
      if (fixed[v.idx()])
        for (int i = 0; i < 3; ++i) EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(double)), 0);
      else
        moved = moved || (a - b).norm() > 1e-6;
    }
    EXPECT_TRUE(moved) << solver_name(s);
    const std::string path = std::filesystem::temp_directory_path() / "subdiv_fairing_tags.obj";
    write_mesh(R.mesh, path);
    const Mesh back = read_mesh(path);
    std::filesystem::remove(path);
    EXPECT_EQ(back.edge_sharpness, m.edge_sharpness);
    EXPECT_EQ(back.vertex_sharpness, m.vertex_sharpness);
    EXPECT_EQ(back.boundary, m.boundary);
  }
}

TEST(Fairing, RefusesProblemsWithoutMeaning) {
  const Mesh cube = read_mesh(test::model("cube.obj"));
  const std::vector<char> none(cube.n_vertices(), 0);
  EXPECT_THROW(fair(cube, none, options(1, 0)), std::invalid_argument);  // collapses
  EXPECT_THROW(fair(cube, std::vector<char>(cube.n_vertices(), 1), options(0, 1)), std::invalid_argument);
  FairingOptions keep = options(0, 1);
  keep.keep = Keep::Volume;
  const Mesh plane = read_mesh(test::model("plane_grid.obj"));
  EXPECT_THROW(fair(plane, std::vector<char>(plane.n_vertices(), 0), keep), std::invalid_argument);
  EXPECT_THROW(parse_energy_spec("area=1,bending=2"), std::invalid_argument);
  EXPECT_THROW(parse_energy_spec("area=-1"), std::invalid_argument);
  EXPECT_THROW(parse_energy_spec("area=x"), std::invalid_argument);
  EXPECT_THROW(parse_energy_spec("willmore=1,willmore=2"), std::invalid_argument);  // given twice
  EXPECT_THROW(parse_energy_spec("thinplate=1,thin-plate=2"), std::invalid_argument);
  EXPECT_THROW(parse_vertex_selection(cube, "boundary"), std::invalid_argument);  // closed: no boundary
  EXPECT_THROW(parse_vertex_selection(cube, "0,9"), std::invalid_argument);
  EXPECT_THROW(parse_vertex_selection(cube, "5-2"), std::invalid_argument);
  const std::vector<char> sel = parse_vertex_selection(cube, "0,2-4");
  EXPECT_EQ(sel, (std::vector<char>{1, 0, 1, 1, 1, 0, 0, 0}));
  const EnergyWeights w = parse_energy_spec("area=1,willmore=0.1,thinplate=0,fidelity=0.01");
  EXPECT_EQ(w.area, 1);
  EXPECT_EQ(w.willmore, 0.1);
  EXPECT_EQ(w.fidelity, 0.01);
}

}  // namespace
}  // namespace subdiv::optimize
