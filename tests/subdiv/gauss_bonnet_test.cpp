// Generalised Gauss-Bonnet on piecewise-smooth limit surfaces (gauss_bonnet.h):
// int K dA + int kg ds (both sides of creases, boundaries) + corner terms = 2 pi chi(pieces).
// Analytic cases first (each term against its closed-form value), then every shape of
// ../shared/models/opensubdiv with infinitely sharp tags, and the repository's creased cube.
#include "subdiv/integrals/gauss_bonnet.h"

#include "mesh/mesh_io.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/integrals/integrate.h"
#include "test_mesh.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

using subdiv::Integrand;
using subdiv::LimitIntegrals;
using subdiv::Mesh;
using subdiv::Vec3;

namespace {

Mesh unit_cube() {
  return subdiv::test::make_mesh(
      {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}},
      {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
}

// An n x n grid of unit squares in z = 0 (one piece, one boundary loop).
Mesh flat_grid(int n) {
  std::vector<Vec3> pts;
  std::vector<std::vector<int>> faces;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) pts.push_back(Vec3(i, j, 0));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      faces.push_back({a, a + 1, a + n + 2, a + n + 1});
    }
  return subdiv::test::make_mesh(pts, faces);
}

LimitIntegrals integrate(const Mesh& m, double tol = 1e-10) {
  subdiv::IntegrateOptions o;
  o.tol = tol;
  return subdiv::integrate_limit_surface(m, o);
}

double relative_residual(const LimitIntegrals& r) {
  return r.gauss_bonnet_residual / (2 * M_PI * std::max(1, std::abs(r.gauss_bonnet.chi_pieces)));
}

}  // namespace

// Every edge infinitely sharp: the crease curves are the cube's straight edges (B-splines of
// two-point polylines between corners), the six pieces flat unit squares. So int K dA = 0,
// kg = 0, each of the 24 piece corners has interior angle pi/2: corner terms 24 pi/2 = 12 pi =
// 2 pi chi(pieces) with chi(pieces) = 6 = 2 - (8 - 12).
TEST(GaussBonnetTerms, CubeWithEveryEdgeSharpIsSixFlatSquares) {
  Mesh m = unit_cube();
  for (auto e : m.poly.edges()) m.edge_sharpness[e.idx()] = subdiv::kInfiniteSharpness;
  const LimitIntegrals r = integrate(m);
  const subdiv::GaussBonnetTerms& t = r.gauss_bonnet;
  ASSERT_TRUE(t.applicable);
  EXPECT_EQ(t.chi_surface, 2);
  EXPECT_EQ(t.chi_crease_graph, -4);
  EXPECT_EQ(t.chi_pieces, 6);
  EXPECT_EQ(t.crease_edges, 12);
  EXPECT_EQ(t.corner_vertices, 8);
  EXPECT_NEAR(r.integrals[Integrand::Area], 6.0, 1e-10);
  EXPECT_NEAR(r.integrals[Integrand::K], 0.0, 1e-10);
  EXPECT_NEAR(t.kg_creases, 0.0, 1e-10);
  EXPECT_NEAR(t.corner_angles, 12 * M_PI, 1e-10);
  EXPECT_LE(r.gauss_bonnet_residual, 1e-9);
  EXPECT_TRUE(t.converged);
}

// Flat open grids. EdgeAndCorner: the boundary curve is the four straight sides (corners
// interpolated), so kg = 0 and the four corners give 4 pi/2. EdgeOnly: the corners are smooth,
// the boundary is one closed convex plane curve, whose tangent turns once: int kg ds = 2 pi.
TEST(GaussBonnetTerms, FlatGridBoundaryTurnsOnce) {
  Mesh corners = flat_grid(3);
  corners.boundary = subdiv::BoundaryInterpolation::EdgeAndCorner;
  const LimitIntegrals a = integrate(corners);
  EXPECT_EQ(a.gauss_bonnet.chi_pieces, 1);
  EXPECT_EQ(a.gauss_bonnet.boundary_edges, 12);
  EXPECT_NEAR(a.integrals[Integrand::K], 0.0, 1e-12);
  EXPECT_NEAR(a.gauss_bonnet.kg_boundary, 0.0, 1e-10);
  EXPECT_NEAR(a.gauss_bonnet.corner_angles, 2 * M_PI, 1e-10);
  EXPECT_NEAR(a.integrals[Integrand::Area], 9.0, 1e-10);

  Mesh smooth = flat_grid(3);
  smooth.boundary = subdiv::BoundaryInterpolation::EdgeOnly;
  const LimitIntegrals b = integrate(smooth);
  EXPECT_NEAR(b.gauss_bonnet.kg_boundary, 2 * M_PI, 1e-10);
  EXPECT_NEAR(b.gauss_bonnet.corner_angles, 0.0, 1e-12);
  EXPECT_LE(b.gauss_bonnet_residual, 1e-9);
}

// A dart: one infinitely sharp edge ending at two smooth interior vertices. The crease curve
// is a slit in one piece: chi(pieces) = 2 - (2 - 1) = 1, and each dart tip has one piece
// corner of interior angle 2 pi (term -pi), so int K + kg (both sides) = 2 pi + 2 pi.
TEST(GaussBonnetTerms, DartsAreSlitEnds) {
  Mesh m = unit_cube();
  for (auto e : m.poly.edges()) {
    auto h = m.poly.halfedge_handle(e, 0);
    if (m.poly.from_vertex_handle(h).idx() + m.poly.to_vertex_handle(h).idx() == 1)  // edge 0-1
      m.edge_sharpness[e.idx()] = subdiv::kInfiniteSharpness;
  }
  const LimitIntegrals r = integrate(m);
  EXPECT_EQ(r.gauss_bonnet.dart_vertices, 2);
  EXPECT_EQ(r.gauss_bonnet.chi_pieces, 1);
  EXPECT_NEAR(r.gauss_bonnet.corner_angles, -2 * M_PI, 1e-15);
  EXPECT_LE(r.gauss_bonnet_residual, 1e-9) << r.gauss_bonnet_total;
}

namespace {

LimitIntegrals shape(const std::string& path) {
  subdiv::ReadOptions ro;
  ro.warn = [](const std::string&) {};
  const Mesh mesh = subdiv::read_mesh(path, ro);
  EXPECT_TRUE(subdiv::has_infinitely_sharp_features(mesh)) << path;
  return integrate(mesh);
}

void print_terms(const std::string& path, const LimitIntegrals& r) {
  const subdiv::GaussBonnetTerms& t = r.gauss_bonnet;
  std::printf("%-28s chi %2d G %3d pieces %2d  K %.10f  kg crease %.10f  kg bdry %.10f  corners %.10f  residual %.2e\n",
              std::filesystem::path(path).filename().c_str(), t.chi_surface, t.chi_crease_graph, t.chi_pieces,
              r.integrals[Integrand::K], t.kg_creases, t.kg_boundary, t.corner_angles, r.gauss_bonnet_residual);
}

// The identity on shapes of ../shared/models/opensubdiv with infinitely sharp tags (sharpness
// >= 10, Sdc's SHARPNESS_INFINITE; INDEX.md): closes to 1e-9 of 2 pi max(1, |chi(pieces)|), every
// term converged. `sector_wedges`: the piece corners whose angle the sector eigen-analysis gave.
void expect_closes(const std::string& name, int chi_pieces, bool sector_corners) {
  const LimitIntegrals r = shape(subdiv::test::shared_dir() + "/models/opensubdiv/" + name);
  const subdiv::GaussBonnetTerms& t = r.gauss_bonnet;
  print_terms(name, r);
  ASSERT_TRUE(t.applicable) << name;
  EXPECT_EQ(t.chi_pieces, chi_pieces) << name;
  EXPECT_TRUE(t.converged) << name << ": " << (t.unconverged.empty() ? "" : t.unconverged[0]);
  EXPECT_LE(relative_residual(r), 1e-9) << name << ": total " << r.gauss_bonnet_total;
  EXPECT_LE(r.integrals.error[static_cast<int>(Integrand::K)], 1e-9) << name;
  if (sector_corners) {
    EXPECT_GT(t.sector_wedges, 0) << name;
  }
}

}  // namespace

// fvar_project0: a closed crease loop (one-face piece inside, its corners interior angle pi);
// edgeonly: infinitely sharp boundary corners and semi-sharp ones; edgenone: interpolateboundary
// none (the boundary faces are holes) with a crease path and a corner; cube_corner4 and
// cubes_infsharp: an infinitely sharp corner with no sharp edge (a cusp: its faces' angles go to
// 0, the cone term is 2 pi; int K dA converges there once H^2, which diverges like log 1/r, no
// longer holds the rings back). 1.5 s together.
TEST(GaussBonnetTerms, SharpOpenSubdivShapesClose) {
  SUBDIV_REQUIRE_SHARED();
  expect_closes("catmark_fvar_project0.obj", 1, false);
  expect_closes("catmark_edgeonly.obj", 4, false);
  expect_closes("catmark_edgenone.obj", 4, false);
  expect_closes("catmark_cube_corner4.obj", 2, true);
  expect_closes("catmark_cubes_infsharp.obj", 10, true);
}

// Corner vertices with several faces between crease edges. catmark_inf_crease1 vertex 26: a
// three-face sector (leading interior eigenvalue 0.5797 > 1/2: every smooth edge ends along one
// direction, the face angles converged like 0.86^m) and a two-face one (eigenvalue 1/2, a Jordan
// block with the crease modes: the angles converged like 1/m and the rings of int K dA decay like
// m^-3); a dart whose geodesic curvature grows like x^-0.29. catmark_inf_crease0 vertex 6: a
// two-face sector in a curved surface. Before the sector eigen-analysis, the power-law ring tails
// and the dyadic edge pieces: residuals 3.6e-6 and 0.10. 6 s together (skipped under the
// sanitizers: the other tests here run the same code instrumented).
TEST(GaussBonnetTerms, CornerSectorShapesClose) {
  SUBDIV_REQUIRE_SHARED();
  SUBDIV_SKIP_UNDER_SANITIZERS("6 s of integration; GaussBonnetTerms' other tests run the same code instrumented");
  expect_closes("catmark_inf_crease1.obj", 8, true);
  expect_closes("catmark_inf_crease0.obj", 5, true);
}

// What does not close says so rather than print a number as if it were right (docs/ROBUSTNESS.md):
// creased_cube's corner (a three-face sector around one crease whose middle face folds: its ring
// tiles' K is a spike of width 0.86^n that Gauss orders do not resolve) and catmark_val2_interior
// (interior valence-2 vertices, where the limit is not a regular surface and int K dA diverges:
// the identity does not apply, and the terms say so by vertex): the terms' own verdict or the
// surface integrals' is "not converged", with where. 20 s: CTest label `long`.
TEST(GaussBonnetTermsLong, UnresolvedSharpShapesSayWhy) {
  std::vector<std::string> paths = {subdiv::test::model("creased_cube.obj")};
  if (!subdiv::test::shared_dir().empty())
    paths.push_back(subdiv::test::shared_dir() + "/models/opensubdiv/catmark_val2_interior.obj");
  for (const std::string& path : paths) {
    const LimitIntegrals r = shape(path);
    print_terms(path, r);
    if (relative_residual(r) <= 1e-9) continue;  // closes after all: fine
    const bool gb_said = !r.gauss_bonnet.converged && !r.gauss_bonnet.unconverged.empty();
    bool surface_said = false;
    for (unsigned char issue : r.integrals.patch_issue) surface_said = surface_said || issue;
    const double k_error = r.integrals.error[static_cast<int>(Integrand::K)];
    EXPECT_TRUE(gb_said || surface_said || !(k_error < 1e-9))
        << path << ": residual " << r.gauss_bonnet_residual << " with nothing reported";
    if (gb_said) {
      const std::string& w = r.gauss_bonnet.unconverged[0];
      EXPECT_TRUE(w.find("vertex ") == 0 || w.find("face ") == 0) << w;  // says where
    }
    if (path.find("val2_interior") != std::string::npos) {  // outside the identity's reach, and said
      bool said = false;
      for (const std::string& w : r.gauss_bonnet.unconverged)
        said = said || w.find("interior valence 2") != std::string::npos;
      EXPECT_TRUE(said) << path;
    }
  }
}
