// The evaluator at boundaries, creases, corners, darts, holes and semi-sharp tags, against
// OpenSubdiv: Bfr where it is exact (its regular faces: P, D1 and D2), Bfr's convergence
// with its approximation level elsewhere, and Far's Limit() (positions and tangent-plane
// normals) at vertices and dyadic points where Far is exact (no semi-sharpness left, no
// darts). Plus a stability sweep towards irregular boundary vertices.
#include "bfr_compare.h"
#include "eval_test_meshes.h"
#include "mesh/mesh_io.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

using namespace subdiv;
using namespace subdiv::test;

namespace {

// OpenSubdiv regression shapes with boundaries, creases, corners, darts, holes or
// semi-sharp tags (manifold, no hierarchical edits; the val2 shapes trip Bfr 3.5).
const char* kTaggedShapes[] = {"catmark_edgeonly",
                               "catmark_edgenone",
                               "catmark_tent",
                               "catmark_tent_creases0",
                               "catmark_tent_creases1",
                               "catmark_chaikin0",
                               "catmark_chaikin1",
                               "catmark_chaikin2",
                               "catmark_cube_creases0",
                               "catmark_cube_creases1",
                               "catmark_cube_corner0",
                               "catmark_cube_corner1",
                               "catmark_cube_corner2",
                               "catmark_cube_corner3",
                               "catmark_cube_corner4",
                               "catmark_cubes_infsharp",
                               "catmark_cubes_semisharp",
                               "catmark_dart_edgecorner",
                               "catmark_dart_edgeonly",
                               "catmark_flap",
                               "catmark_flap2",
                               "catmark_hole_test1",
                               "catmark_hole_test2",
                               "catmark_hole_test3",
                               "catmark_hole_test4",
                               "catmark_inf_crease0",
                               "catmark_inf_crease1",
                               "catmark_pyramid_creases0",
                               "catmark_pyramid_creases1",
                               "catmark_pyramid_creases2",
                               "catmark_torus_creases0",
                               "catmark_gregory_test0",
                               "catmark_gregory_test1",
                               "catmark_gregory_test2",
                               "catmark_gregory_test3",
                               "catmark_gregory_test6",
                               "catmark_gregory_test7",
                               "catmark_gregory_test8",
                               "catmark_fvar_bound0",
                               "catmark_fvar_bound1",
                               "catmark_fvar_bound2",
                               "catmark_smoothtris0",
                               "catmark_smoothtris1"};

double max_finite_sharpness(const Mesh& m) {
  double s = 0;
  for (double x : m.edge_sharpness)
    if (x < 10) s = std::max(s, x);
  for (double x : m.vertex_sharpness)
    if (x < 10) s = std::max(s, x);
  return s;
}

// An interior vertex with exactly one sharp edge (Far's Limit() is not exact there).
bool has_dart(const Mesh& m) {
  for (auto v : m.poly.vertices()) {
    if (m.poly.is_boundary(v)) continue;
    int sharp = 0;
    for (auto e : m.poly.ve_range(v))
      sharp += e.idx() < static_cast<int>(m.edge_sharpness.size()) && m.edge_sharpness[e.idx()] > 0;
    if (sharp == 1) return true;
  }
  return false;
}

// The Far level at which Far's Limit() is exact for m (past every finite sharpness, at
// least min_level), or -1 where it is not (darts) or that level would be too large.
int far_exact_level(const Mesh& m, int min_level) {
  if (has_dart(m)) return -1;
  const int level = std::max(min_level, static_cast<int>(std::ceil(max_finite_sharpness(m))));
  return (static_cast<long>(m.n_faces()) << (2 * level)) > 400000 ? -1 : level;
}

double diagonal(const Mesh& m) {
  Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (auto v : m.poly.vertices()) {
    lo.minimize(m.poly.point(v));
    hi.maximize(m.poly.point(v));
  }
  return (hi - lo).norm();
}

}  // namespace

TEST(LimitEvalSharp, TaggedShapesAgainstBfr) {
  SUBDIV_SKIP_UNDER_SANITIZERS(
      "OpenSubdiv Bfr at levels 2, 6 and 10 on every tagged shape; our evaluator's paths run instrumented in "
      "VertexLimitsAndNormals and DyadicPointsEqualFarLimit");
  SUBDIV_REQUIRE_SHARED();
  std::printf("%-26s %6s %6s %9s %9s %9s | %9s %9s %9s %9s\n", "shape", "faces", "iter", "reg P", "reg D1", "reg D2",
              "irr L2", "irr L6", "irr L10", "resolved");
  double worst_P = 0, worst_D1 = 0, worst_D2 = 0, worst_resolved = 0;
  int n_regular = 0, n_irregular = 0;
  const auto shapes =  // every 3rd shape in the ASan build
      test::sanitizer_subset(std::vector<const char*>(std::begin(kTaggedShapes), std::end(kTaggedShapes)), 3);
  for (const char* name : shapes) {
    SCOPED_TRACE(name);
    const Mesh m = read_mesh(shared_dir() + "/models/opensubdiv/" + name + ".obj");
    LimitEvaluator ours(m);
    for (int f = 0; f < ours.n_faces(); ++f)
      if (ours.face_method(f) != FaceMethod::Hole) {
        ASSERT_TRUE(ours.face_is_exact(f)) << "face " << f;
      }
    const Diff d2 = compare(m, ours, 2, 3), d6 = compare(m, ours, 6, 3), d10 = compare(m, ours, 10, 3);
    std::printf("%-26s %6d %6d %9.2g %9.2g %9.2g | %9.2g %9.2g %9.2g %9.2g\n", name, ours.n_faces(),
                ours.stats().iterated_faces, d10.regular_P, d10.regular_D1, d10.regular_D2, d2.irregular_P,
                d6.irregular_P, d10.irregular_P, d10.resolved_P);
    worst_P = std::max(worst_P, d10.regular_P);
    worst_D1 = std::max(worst_D1, d10.regular_D1);
    worst_D2 = std::max(worst_D2, d10.regular_D2);
    if (std::string(name) != "catmark_chaikin1") worst_resolved = std::max(worst_resolved, d10.resolved_P);
    n_regular += d10.regular;
    n_irregular += d10.irregular;
    EXPECT_LT(d10.regular_P, 1e-12);
    EXPECT_LT(d10.regular_D1, 1e-12);
    EXPECT_LT(d10.regular_D2, 1e-11);
    // Bfr converges to our surface as its level rises. Not on catmark_chaikin1: Bfr 3.5 does
    // not apply Chaikin's rule to sharpness that varies along a crease (its result stays
    // 1e-3 away at every level), while ours equals Far's uniform refinement with Chaikin's
    // rule there (DyadicPointsEqualFarLimit).
    if (std::string(name) == "catmark_chaikin1") continue;
    EXPECT_LE(d10.irregular_P, d2.irregular_P);
    EXPECT_LT(d10.resolved_P, 1e-10);
  }
  std::printf("all tagged shapes: %d Bfr-regular points, P %.2g, D1 %.2g, D2 %.2g; %d other points, resolved %.2g\n",
              n_regular, worst_P, worst_D1, worst_D2, n_irregular, worst_resolved);
}

// Limit position and normal at every base vertex, against Far's Limit() where it is exact:
// positions everywhere except at interior valence-2 vertices (Far applies the smooth mask
// there), normals at smooth interior vertices and at boundary vertices with one or two
// faces (Far's crease tangent masks, Biermann et al. 2000, are eigenvectors of the
// standard rules only there: at a boundary vertex with three faces they differ from the
// limit of the normals around the vertex by a few degrees). At every irregular vertex with
// one tangent plane (one sector) our normal (eigenvectors) is also checked against the
// normal of an independent evaluation 2^-40 inside each of its faces (regular B-spline
// tiles after 40 local refinements), which converges to it geometrically.
TEST(LimitEvalSharp, VertexLimitsAndNormals) {
  SUBDIV_REQUIRE_SHARED();
  int shapes = 0, far_normals = 0, near_normals = 0;
  double worst_P = 0, worst_far = 0, worst_near = 0;
  for (const char* name : kTaggedShapes) {
    SCOPED_TRACE(name);
    const Mesh m = read_mesh(shared_dir() + "/models/opensubdiv/" + name + ".obj");
    const int level = far_exact_level(m, 1);
    if (level < 0) continue;
    LimitEvaluator ours(m);
    const FarLimit far = far_limit(m, level);
    const double diag = diagonal(m);
    const PolyMesh& pm = m.poly;
    for (auto vh : pm.vertices()) {
      const int v = vh.idx();
      int faces = 0, holes = 0, sharp = 0, valence = 0;
      for (auto f : pm.vf_range(vh)) ++(ours.face_method(f.idx()) == FaceMethod::Hole ? holes : faces);
      for (auto e : pm.ve_range(vh)) {
        ++valence;
        sharp +=
            !pm.is_boundary(e) && e.idx() < static_cast<int>(m.edge_sharpness.size()) && m.edge_sharpness[e.idx()] > 0;
      }
      if (faces == 0) continue;
      const bool boundary = pm.is_boundary(vh);
      const LimitPoint p = evaluate_at_vertex(ours, m, v);
      if (boundary || valence != 2) {
        worst_P = std::max(worst_P, (p.P - far.P[v]).norm() / diag);
        EXPECT_LT((p.P - far.P[v]).norm() / diag, 1e-12) << "vertex " << v;
      }
      const bool vsharp = v < static_cast<int>(m.vertex_sharpness.size()) && m.vertex_sharpness[v] > 0;
      const bool corner = vsharp || (boundary && faces == 1 && m.boundary == BoundaryInterpolation::EdgeAndCorner);
      if (sharp > 0 || corner || holes > 0 || valence == 2) continue;  // no single tangent plane
      const Vec3 n = p.at_ev ? p.normal_at_ev : OpenMesh::cross(p.Du, p.Dv).normalized();
      if (!boundary || faces <= 2) {
        const Vec3 nf = OpenMesh::cross(far.T1[v], far.T2[v]).normalized();
        worst_far = std::max(worst_far, (n - nf).norm());
        EXPECT_LT((n - nf).norm(), 1e-10) << "vertex " << v << (p.at_ev ? " (irregular)" : "");
        ++far_normals;
      }
      if (!p.at_ev) continue;
      for (auto f : pm.vf_range(vh)) {  // 2^-40 inside each face, along its diagonal
        if (ours.face_size(f.idx()) != 4) continue;
        int k = 0;
        for (auto w : pm.fv_ccw_range(f)) {
          if (w == vh) break;
          ++k;
        }
        const double t = std::ldexp(1.0, -40);
        const double u = (k == 1 || k == 2) ? 1 - t : t, w = k >= 2 ? 1 - t : t;
        const LimitPoint q = ours.evaluate(f.idx(), u, w);
        const Vec3 nq = OpenMesh::cross(q.du, q.dv).normalized();
        worst_near = std::max(worst_near, (n - nq).norm());
        EXPECT_LT((n - nq).norm(), 1e-8) << "vertex " << v << " face " << f.idx();
        ++near_normals;
      }
    }
    ++shapes;
  }
  std::printf(
      "vertex limits vs Far: %d shapes, max |dP| / diag %.2g; %d normals vs Far, max |dn| %.2g; %d irregular-vertex "
      "normals vs 2^-40 inside, max |dn| %.2g\n",
      shapes, worst_P, far_normals, worst_far, near_normals, worst_near);
  EXPECT_GT(shapes, 20);
  EXPECT_GT(near_normals, 20);
}

// Dyadic points (i / 2^K, j / 2^K) of every quad face are vertices of Far's level K; where
// Far's Limit() is exact (K past every finite sharpness, no darts) ours must equal it.
TEST(LimitEvalSharp, DyadicPointsEqualFarLimit) {
  SUBDIV_REQUIRE_SHARED();
  double worst = 0;
  int shapes = 0;
  long points = 0;
  for (const char* name : kTaggedShapes) {
    SCOPED_TRACE(name);
    const Mesh m = read_mesh(shared_dir() + "/models/opensubdiv/" + name + ".obj");
    const int K = far_exact_level(m, 3);
    if (K < 0) continue;
    FarLimit far = far_limit(m, K);
    std::sort(far.P.begin(), far.P.end(), [](const Vec3& a, const Vec3& b) { return a[0] < b[0]; });
    LimitEvaluator ours(m);
    const double diag = diagonal(m);
    // Nearest Far vertex, searched among those within 1e-6 diag in x (else: far away).
    auto nearest = [&](const Vec3& x) {
      auto it = std::lower_bound(far.P.begin(), far.P.end(), x[0] - 1e-6 * diag,
                                 [](const Vec3& a, double t) { return a[0] < t; });
      double best = 1e300;
      for (; it != far.P.end() && (*it)[0] <= x[0] + 1e-6 * diag; ++it) best = std::min(best, (*it - x).norm());
      return best;
    };
    double shape_worst = 0;
    const int n = 1 << K;
    for (int f = 0; f < ours.n_faces(); ++f) {
      if (ours.face_method(f) == FaceMethod::Hole || ours.face_size(f) != 4) continue;
      for (int i : {0, 1, n / 2, n - 1})
        for (int j : {1, n / 2 + 1, n - 1}) {
          const LimitPoint p = ours.evaluate(f, double(i) / n, double(j) / n);
          shape_worst = std::max(shape_worst, nearest(p.P) / diag);
          ++points;
        }
    }
    EXPECT_LT(shape_worst, 1e-12);
    worst = std::max(worst, shape_worst);
    ++shapes;
  }
  std::printf("dyadic points vs Far's level-K limit: %d shapes, %ld points, max |dP| / diag %.2g\n", shapes, points,
              worst);
  EXPECT_GT(shapes, 20);
}

// Towards every irregular boundary, crease, corner and dart vertex of some tagged shapes,
// along the diagonal of each face at it, u = v = t for t = 1e-1 ... 1e-300: every output
// is finite (or saturated and flagged), never NaN; the position converges to the vertex's
// limit, and the normal approaches the vertex normal (geometrically in most sectors; only
// like 1 / log(1/t) at the three-crease corners of catmark_inf_crease1, a Jordan block of
// the sector matrix: still 0.03 away at t = 1e-12).
TEST(LimitEvalSharp, StabilityTowardsIrregularVertices) {
  SUBDIV_REQUIRE_SHARED();
  int corners = 0, points = 0, degenerate = 0;
  double worst_normal = 0;
  for (const char* name : {"catmark_edgeonly", "catmark_tent", "catmark_dart_edgeonly", "catmark_gregory_test1",
                           "catmark_cube_creases1", "catmark_hole_test3", "catmark_inf_crease1"}) {
    SCOPED_TRACE(name);
    const Mesh m = read_mesh(shared_dir() + "/models/opensubdiv/" + name + ".obj");
    LimitEvaluator ours(m);
    for (int f = 0; f < ours.n_faces(); ++f) {
      if (ours.face_method(f) != FaceMethod::Iterated || ours.face_size(f) != 4) continue;
      for (int c = 0; c < 4; ++c) {
        const double cu = (c == 1 || c == 2), cv = c >= 2;
        const LimitPoint at = ours.evaluate(f, cu, cv);
        if (!at.at_ev) continue;
        ++corners;
        for (int e = 1; e <= 300; e += 7) {
          const double t = std::pow(10.0, -e);
          const LimitPoint p = ours.evaluate(f, cu == 1 ? 1 - t : t, cv == 1 ? 1 - t : t);
          if (cu == 1 && 1 - t == 1) break;  // 1 - t rounds to 1: the corner itself
          const Differential d = differential(p);
          for (int k = 0; k < 3; ++k) {
            ASSERT_TRUE(std::isfinite(p.P[k]) && std::isfinite(d.normal[k])) << "t = 1e-" << e;
            ASSERT_FALSE(std::isnan(p.Du[k]) || std::isnan(p.Dv[k]) || std::isnan(p.Duu[k]) || std::isnan(p.Dvv[k]));
            if (!p.overflow) {
              ASSERT_TRUE(std::isfinite(p.Du[k]) && std::isfinite(p.Duu[k])) << "t = 1e-" << e;
            }
          }
          ASSERT_FALSE(std::isnan(d.K) || std::isnan(d.H)) << "t = 1e-" << e;
          degenerate += d.degenerate;
          ++points;
          if (e >= 20) {
            EXPECT_LT((p.P - at.P).norm(), 1e-12);
          }
        }
        auto normal_error = [&](double t) {
          const Differential d = differential(ours.evaluate(f, cu == 1 ? 1 - t : t, cv == 1 ? 1 - t : t));
          return (d.normal - at.normal_at_ev).norm();
        };
        const double e4 = normal_error(1e-4), e12 = normal_error(1e-12);
        worst_normal = std::max(worst_normal, e12);
        EXPECT_LT(e12, 0.05);
        EXPECT_LE(e12, std::max(e4, 1e-5));  // 1e-5: rounding where the chart folds
      }
    }
  }
  std::printf(
      "irregular sharp vertices swept to 1e-300: %d corners, %d points (%d with a folded chart), normal "
      "at 1e-12 within %.2g of the vertex normal\n",
      corners, points, degenerate, worst_normal);
  EXPECT_GT(corners, 20);
}
