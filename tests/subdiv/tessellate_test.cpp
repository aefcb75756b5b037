// Limit-surface tessellation (subdiv/tessellate/tessellate.h): vertices exactly on the limit surface,
// shared vertices consistent from both faces, watertight results with the input's Euler
// characteristic, adaptive tolerance met by an independent dense sampling of the surface.
#include "mesh/mesh_io.h"
#include "subdiv/eval/differential.h"
#include "subdiv/eval/limit_eval.h"
#include "subdiv/tessellate/tessellate.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

namespace subdiv {
namespace {

Mesh load(const std::string& path) { return read_mesh(path); }

Vec3 point(const Tessellation& t, int i) {
  const auto& p = t.polygons.points[i];
  return Vec3(p[0], p[1], p[2]);
}

int euler(const Mesh& m) {
  int f = 0;
  for (auto fh : m.poly.faces()) f += !(fh.idx() < int(m.face_hole.size()) && m.face_hole[fh.idx()]);
  return int(m.n_vertices()) - int(m.n_edges()) + f;
}

// Every directed edge once and every undirected edge twice (closed inputs), or, with
// open_ok, once on the border of a base face's domain (the rim of a hole); returns V - E + F.
int check_watertight(const Tessellation& t, const std::string& what, bool open_ok = false) {
  const Polygons& P = t.polygons;
  std::set<std::pair<int, int>> directed;
  std::map<std::pair<int, int>, int> undirected;
  std::set<int> used;
  for (size_t f = 0; f < P.n_faces(); ++f) {
    const int o = P.face_offsets[f], n = P.face_size(f);
    for (int k = 0; k < n; ++k) {
      const int a = P.face_vertices[o + k], b = P.face_vertices[o + (k + 1) % n];
      EXPECT_NE(a, b) << what;
      EXPECT_TRUE(directed.insert({a, b}).second) << what << ": directed edge twice " << a << "-" << b;
      ++undirected[{std::min(a, b), std::max(a, b)}];
      used.insert(a);
    }
  }
  int bad = 0;
  auto on_rim = [&](int i) {
    const double u = t.u[i], v = t.v[i];
    return u == std::floor(u) || v == std::floor(v) || u == std::floor(u) + 0.5 || v == std::floor(v) + 0.5;
  };
  for (auto& [e, c] : undirected) bad += c != 2 && !(open_ok && c == 1 && on_rim(e.first) && on_rim(e.second));
  EXPECT_EQ(bad, 0) << what << ": edges without exactly two faces (cracks or T-junctions)";
  EXPECT_EQ(used.size(), P.points.size()) << what << ": unused vertices";
  return int(P.points.size()) - int(undirected.size()) + int(P.n_faces());
}

// Every vertex equals an independent evaluation at its (face, u, v); every polygon corner,
// evaluated from the polygon's own face at its corner (u, v), is the same point (up to the
// rounding of two evaluations), so edge vertices shared between faces are consistent.
void check_on_surface(const Mesh& mesh, const LimitEvaluator& eval, const Tessellation& t, const std::string& what) {
  const double diag = control_bbox_diagonal(mesh);
  double worst = 0, worst_corner = 0, worst_normal = 0;
  for (size_t i = 0; i < t.n_vertices(); ++i) {
    const LimitPoint p = eval.evaluate(t.face[i], t.u[i], t.v[i]);
    worst = std::max(worst, (p.P - point(t, int(i))).norm());
    const Differential d = differential(p);
    worst_normal = std::max(worst_normal, (d.normal - t.normal[i]).norm());
    if (!d.undefined_at_ev) {
      EXPECT_EQ(d.H, t.H[i]);
      EXPECT_EQ(d.K, t.K[i]);
    }
  }
  const Polygons& P = t.polygons;
  for (size_t c = 0; c < P.face_vertices.size(); ++c) {
    const int f = t.polygon_face[std::upper_bound(P.face_offsets.begin(), P.face_offsets.end(), int(c)) -
                                 P.face_offsets.begin() - 1];
    const Vec3 q = eval.evaluate(f, t.corner_uv[c][0], t.corner_uv[c][1]).P;
    worst_corner = std::max(worst_corner, (q - point(t, P.face_vertices[c])).norm());
  }
  EXPECT_LE(worst, 1e-12) << what;
  EXPECT_LE(worst_normal, 1e-12) << what;
  EXPECT_LE(worst_corner, 1e-9 * diag) << what << ": a shared vertex is not the same point from its other face";
}

// Independent check of the tolerance: the limit surface sampled on a dense grid in each
// base face (offset from the tessellation's parameter lines) against the nearest triangle
// of that face's output. Returns the largest distance.
double dense_distance(const Mesh& mesh, const LimitEvaluator& eval, const Tessellation& t, int per_patch) {
  const Polygons& P = t.polygons;
  std::vector<std::vector<int>> by_face(mesh.n_faces());
  for (size_t p = 0; p < P.n_faces(); ++p) by_face[t.polygon_face[p]].push_back(int(p));
  double worst = 0;
  for (int f = 0; f < int(mesh.n_faces()); ++f) {
    if (by_face[f].empty()) continue;
    const int n = eval.face_size(f);
    std::vector<std::array<double, 2>> uvs;
    for (int j = 0; j < per_patch; ++j)
      for (int i = 0; i < per_patch; ++i) {
        const double s = (i + 0.2 + 0.6 * ((i * 7 + j * 3) % 5) / 4.0) / per_patch;
        const double r = (j + 0.2 + 0.6 * ((i * 3 + j * 5) % 7) / 6.0) / per_patch;
        if (n == 4) {
          uvs.push_back({s, r});
        } else {
          const int udim = n < 10 ? 2 + (n > 4) : 1 + int(std::sqrt(float(n - 1)));
          for (int k = 0; k < n; ++k) uvs.push_back({k % udim + 0.5 * s, k / udim + 0.5 * r});
        }
      }
    for (auto& uv : uvs) {
      const Vec3 q = eval.evaluate(f, uv[0], uv[1]).P;
      double best = 1e300;
      for (int p : by_face[f]) {
        const int o = P.face_offsets[p], m = P.face_size(p);
        for (int k = 1; k + 1 < m; ++k)
          best =
              std::min(best, point_triangle_distance(q, point(t, P.face_vertices[o]), point(t, P.face_vertices[o + k]),
                                                     point(t, P.face_vertices[o + k + 1])));
      }
      worst = std::max(worst, best);
    }
  }
  return worst;
}

TessellateOptions uniform(int n) {
  TessellateOptions o;
  o.mode = TessMode::Uniform;
  o.grid = n;
  return o;
}
TessellateOptions adaptive(double tol) {
  TessellateOptions o;
  o.tolerance = tol;
  return o;
}

TEST(Tessellate, PointTriangleDistance) {
  const Vec3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
  EXPECT_DOUBLE_EQ(point_triangle_distance(Vec3(0.5, 0.5, 3), a, b, c), 3.0);         // above the interior
  EXPECT_DOUBLE_EQ(point_triangle_distance(Vec3(-3, -4, 0), a, b, c), 5.0);           // nearest corner a
  EXPECT_DOUBLE_EQ(point_triangle_distance(Vec3(1, -2, 0), a, b, c), 2.0);            // nearest edge ab
  EXPECT_DOUBLE_EQ(point_triangle_distance(Vec3(2, 2, 0), a, b, c), std::sqrt(2.0));  // edge bc
}

TEST(Tessellate, UniformCountsAndExactVertices) {
  for (const char* name : {"cube.obj", "torus_grid.obj", "pyramid.obj", "tetrahedron.obj"}) {
    const Mesh mesh = load(subdiv::test::model(name));
    const LimitEvaluator eval(mesh);
    const Tessellation t = tessellate(mesh, eval, uniform(3));
    // Quads: 3 x 3 cells, 2 triangles each; n-gons: n sub-faces of 3 x 3, their quad
    // neighbours' 6-sample sides stitched; with all quads the counts are exact.
    bool all_quads = true;
    for (int f = 0; f < eval.n_faces(); ++f) all_quads &= eval.face_size(f) == 4;
    if (all_quads) {
      EXPECT_EQ(t.n_triangles(), mesh.n_faces() * 18) << name;
      EXPECT_EQ(t.n_vertices(), mesh.n_vertices() + mesh.n_edges() * 2 + mesh.n_faces() * 4) << name;
    }
    check_on_surface(mesh, eval, t, name);
    EXPECT_EQ(check_watertight(t, name), euler(mesh)) << name;
  }
}

TEST(Tessellate, QuadPrimitiveKeepsRegularCells) {
  const Mesh mesh = load(subdiv::test::model("torus_grid.obj"));
  const LimitEvaluator eval(mesh);
  TessellateOptions o = uniform(4);
  o.primitive = TessPrimitive::Quads;
  const Tessellation t = tessellate(mesh, eval, o);
  EXPECT_EQ(t.n_polygons(), 48u * 16u);
  EXPECT_EQ(t.n_triangles(), 48u * 32u);
  EXPECT_EQ(check_watertight(t, "torus quads"), 0);
}

TEST(Tessellate, AdaptiveCrackFreeAndExact) {
  for (const char* name : {"cube.obj", "torus_grid.obj", "genus2.obj", "pyramid.obj", "octahedron.off"}) {
    const Mesh mesh = load(subdiv::test::model(name));
    const LimitEvaluator eval(mesh);
    const Tessellation t = tessellate(mesh, eval, adaptive(2e-3));
    check_on_surface(mesh, eval, t, name);
    EXPECT_EQ(check_watertight(t, name), euler(mesh)) << name;
    EXPECT_TRUE(t.tolerance_met) << name;
    EXPECT_LE(t.max_deviation.distance, t.tolerance) << name;
    EXPECT_EQ(measure_deviation(t, eval, 4).distance, t.max_deviation.distance) << name;
  }
}

// Mixed levels must occur, or the stitching would not be exercised.
TEST(Tessellate, AdaptiveLevelsDifferAndStitch) {
  const Mesh mesh = load(subdiv::test::model("genus2.obj"));
  const LimitEvaluator eval(mesh);
  const Tessellation t = tessellate(mesh, eval, adaptive(subdiv::test::sanitized_build() ? 3e-3 : 1e-3));
  std::set<int> levels(t.face_level.begin(), t.face_level.end());
  EXPECT_GE(levels.size(), 2u);
  EXPECT_EQ(check_watertight(t, "genus2"), -2);
}

// Adaptive meets its tolerance on our cube and torus, checked by dense sampling.
TEST(Tessellate, AdaptiveToleranceDenseOwnModels) {
  for (const char* name : {"cube.obj", "torus_grid.obj", "pyramid.obj"}) {
    const Mesh mesh = load(subdiv::test::model(name));
    const LimitEvaluator eval(mesh);
    for (double tol : subdiv::test::sanitizer_subset(std::vector<double>{1e-2, 1e-3}, 2)) {
      const Tessellation t = tessellate(mesh, eval, adaptive(tol));
      const double d = dense_distance(mesh, eval, t, 6);
      EXPECT_LE(d, tol * t.diagonal) << name << " tol " << tol;
      EXPECT_LE(t.max_deviation.distance, tol * t.diagonal) << name << " tol " << tol;
      // No more than needed: the worst triangle is within a factor 8 of the tolerance
      // (one level less halves the grid, and the deviation drops about 4x per level).
      EXPECT_GT(t.max_deviation.distance, tol * t.diagonal / 8) << name << " tol " << tol;
    }
  }
}

// Spot and representative OpenSubdiv shapes: catmark_torus (regular), catmark_gregory_test8
// (pentagons next to EVs), catmark_hole_test1 (a hole), catmark_righthanded (104 EVs,
// valence up to 5); and our creased_cube (infinitely sharp crease and corners). Faces
// evaluated by local refinement or iteration are slow, so those run at 1e-2.
struct SharedCase {
  const char* path;
  double tol;
};
class TessellateShared : public ::testing::TestWithParam<SharedCase> {};

TEST_P(TessellateShared, AdaptiveToleranceDense) {
  const SharedCase c = GetParam();
  if (c.path[0] != '.') SUBDIV_REQUIRE_SHARED();
  if (c.tol < 1e-3)
    SUBDIV_SKIP_UNDER_SANITIZERS("the finest tolerance; the coarser ones run the same code instrumented");
  const std::string path =
      c.path[0] == '.' ? subdiv::test::model(c.path + 2) : subdiv::test::shared_dir() + "/models/" + c.path;
  const Mesh mesh = load(path);
  const LimitEvaluator eval(mesh);
  const Tessellation t = tessellate(mesh, eval, adaptive(c.tol));
  const double d = dense_distance(mesh, eval, t, 4);
  EXPECT_LE(d, c.tol * t.diagonal) << c.path;
  EXPECT_TRUE(t.tolerance_met) << c.path;
  const bool hole = std::string(c.path).find("hole") != std::string::npos;
  EXPECT_EQ(check_watertight(t, c.path, hole), euler(mesh)) << c.path;
  if (hole) {
    for (int f : t.polygon_face) EXPECT_FALSE(mesh.face_hole[f]) << "hole face tessellated";
  }
  // Approximate evaluation is reported exactly: count it independently.
  int approx = 0;
  for (size_t i = 0; i < t.n_vertices(); ++i) approx += !eval.evaluate(t.face[i], t.u[i], t.v[i]).exact;
  EXPECT_EQ(approx, t.approximate_vertices) << c.path;
  // The reported deviation is the measurement of the output itself.
  EXPECT_EQ(measure_deviation(t, eval, TessellateOptions{}.measure_samples).distance, t.max_deviation.distance)
      << c.path;
  std::printf("%s tol %g: %zu triangles, measured %.3g, dense %.3g (of tolerance %.3g)\n", c.path, c.tol,
              t.n_triangles(), t.max_deviation.distance, d, c.tol * t.diagonal);
}

// Spot and representative OpenSubdiv shapes: catmark_torus (regular), catmark_gregory_test8
// (pentagons next to EVs), catmark_hole_test1 (a hole), catmark_righthanded (104 EVs,
// valence up to 5); and our creased_cube (infinitely sharp crease and corners). Spot also at
// 1e-4 (the quadtrees keep it small).
INSTANTIATE_TEST_SUITE_P(Shapes, TessellateShared,
                         ::testing::Values(SharedCase{"meshes/spot_control_mesh.obj", 1e-3},
                                           SharedCase{"meshes/spot_control_mesh.obj", 1e-4},
                                           SharedCase{"opensubdiv/catmark_torus.obj", 1e-4},
                                           SharedCase{"opensubdiv/catmark_gregory_test8.obj", 1e-2},
                                           SharedCase{"./creased_cube.obj", 2e-2},
                                           SharedCase{"opensubdiv/catmark_hole_test1.obj", 1e-2},
                                           SharedCase{"opensubdiv/catmark_righthanded.obj", 1e-3}));

// Smallest uniform triangle count whose measured deviation meets tol (same order-4 measure),
// by bisection over N in [1, max_n] (the deviation decreases with N); 0 if max_n does not.
size_t best_uniform(const Mesh& mesh, const LimitEvaluator& eval, double tol, int max_n) {
  auto meets = [&](int n, size_t* tris) {
    const Tessellation u = tessellate(mesh, eval, uniform(n));
    *tris = u.n_triangles();
    return u.max_deviation.distance <= tol * u.diagonal;
  };
  size_t tris = 0, best = 0;
  if (!meets(max_n, &best)) return 0;
  int lo = 0, hi = max_n;  // lo fails (0: none tried), hi meets
  while (hi - lo > 1) {
    const int mid = (lo + hi) / 2;
    if (meets(mid, &tris))
      hi = mid, best = tris;
    else
      lo = mid;
  }
  return best;
}

// Against the best uniform grid under the same measurement. At 1e-2 and 1e-3 the cube's
// deviation is nearly uniform over each face (the worst cells at the middles of the base
// edges, the best within 1.6x), so quadtrees can at best match the best N; there the chord
// strips (staggered rows, fewer triangles per area at equal deviation) must win, with the
// ratios measured when they were built (1.12 and 1.28 at this order-4 measure) less a
// margin. At 1e-4 the EV corners dominate and quadtrees need clearly fewer; on Spot (EVs
// everywhere) already at 1e-2.
TEST(Tessellate, AdaptiveAgainstBestUniform) {
  struct Case {
    std::string path;
    double tol;
    int max_n;
    double min_ratio;  // best uniform / adaptive triangles must be at least this
  };
  std::vector<Case> cases = {{subdiv::test::model("cube.obj"), 1e-2, 16, 1.05},
                             {subdiv::test::model("cube.obj"), 1e-3, 32, 1.15},
                             {subdiv::test::model("cube.obj"), 1e-4, 96, 1.5}};
  if (!subdiv::test::shared_dir().empty())
    cases.push_back({subdiv::test::shared_dir() + "/models/meshes/spot_control_mesh.obj", 1e-2, 8, 1.5});
  if (subdiv::test::sanitized_build()) cases = {cases[0], cases[1]};  // the two cheap ones under ASan
  for (const Case& c : cases) {
    const Mesh mesh = load(c.path);
    const LimitEvaluator eval(mesh);
    const Tessellation a = tessellate(mesh, eval, adaptive(c.tol));
    ASSERT_TRUE(a.tolerance_met) << c.path;
    EXPECT_LE(dense_distance(mesh, eval, a, 4), c.tol * a.diagonal) << c.path;
    const size_t u = best_uniform(mesh, eval, c.tol, c.max_n);
    ASSERT_GT(u, 0u) << c.path << " " << c.tol;
    EXPECT_GE(double(u) / a.n_triangles(), c.min_ratio) << c.path << " " << c.tol;
    std::printf("%s %g: adaptive %zu triangles (R %d), best uniform %zu (ratio %.2f)\n", c.path.c_str(), c.tol,
                a.n_triangles(), a.root_grid, u, double(u) / a.n_triangles());
  }
}

// Adaptive output with quads (cells without a finer neighbour) stays watertight, and its
// reported deviation is measure_deviation's of the output.
TEST(Tessellate, AdaptiveQuadsWatertight) {
  for (const char* name : {"torus_grid.obj", "genus2.obj"}) {
    const Mesh mesh = load(subdiv::test::model(name));
    const LimitEvaluator eval(mesh);
    TessellateOptions o = adaptive(1e-3);
    o.primitive = TessPrimitive::Quads;
    const Tessellation t = tessellate(mesh, eval, o);
    EXPECT_LT(t.n_polygons(), t.n_triangles()) << name;
    EXPECT_EQ(check_watertight(t, name), euler(mesh)) << name;
    EXPECT_EQ(measure_deviation(t, eval, o.measure_samples).distance, t.max_deviation.distance) << name;
    check_on_surface(mesh, eval, t, name);
  }
}

// Stopped early (few rounds, or a low max_level), the output is still watertight, reports the
// tolerance as not met, and its reported deviation is still that of the output.
// Chord strips (the cube at 1e-2 and 1e-3): every face a grid or staggered rows with the
// same samples on both sides of each base edge, so watertight and exact like the quadtrees;
// the reported deviation is measure_deviation's of the output; staggered rows occur.
TEST(Tessellate, AdaptiveStripsWatertightAndExact) {
  const Mesh mesh = load(subdiv::test::model("cube.obj"));
  const LimitEvaluator eval(mesh);
  for (double tol : {1e-2, 1e-3}) {
    const Tessellation t = tessellate(mesh, eval, adaptive(tol));
    ASSERT_EQ(t.layout, TessLayout::Strips) << tol;
    const std::string what = "cube strips " + std::to_string(tol);
    check_on_surface(mesh, eval, t, what);
    EXPECT_EQ(check_watertight(t, what), 2);
    EXPECT_TRUE(t.tolerance_met);
    EXPECT_EQ(measure_deviation(t, eval, 4).distance, t.max_deviation.distance) << tol;
    EXPECT_LE(dense_distance(mesh, eval, t, 12), tol * t.diagonal) << tol;
    // Staggered rows: triangles whose three corners have distinct u or distinct v (grid
    // cells split in two always have two corners on one parameter line of each direction).
    int staggered = 0;
    for (size_t p = 0; p < t.n_polygons(); ++p) {
      const auto* c = &t.corner_uv[t.polygons.face_offsets[p]];
      bool distinct = false;
      for (int d = 0; d < 2; ++d)
        distinct = distinct || (c[0][d] != c[1][d] && c[1][d] != c[2][d] && c[0][d] != c[2][d]);
      staggered += distinct;
    }
    EXPECT_GT(staggered, int(t.n_polygons()) / 4) << tol;
  }
  // Quads output and a fixed root grid keep the quadtrees.
  TessellateOptions o = adaptive(1e-3);
  o.primitive = TessPrimitive::Quads;
  EXPECT_EQ(tessellate(mesh, eval, o).layout, TessLayout::Quadtree);
}

// Chord strips wherever they are chosen: our models and OpenSubdiv shapes with boundaries,
// holes, creases, corners and darts (each of these runs picked strips when this was
// written; the test asserts that it still does, so the checks are not vacuous).
TEST(Tessellate, AdaptiveStripsOnOpenCreasedAndHoledShapes) {
  std::vector<std::pair<std::string, double>> cases = {{subdiv::test::model("torus_grid.obj"), 1e-3},
                                                       {subdiv::test::model("genus2.obj"), 1e-3},
                                                       {subdiv::test::model("valences.obj"), 1e-3},
                                                       {subdiv::test::model("creased_cube.obj"), 1e-2}};
  if (!subdiv::test::shared_dir().empty())
    for (auto [name, tol] : std::vector<std::pair<const char*, double>>{{"catmark_hole_test1", 1e-3},
                                                                        {"catmark_tent", 1e-3},
                                                                        {"catmark_flap", 1e-2},
                                                                        {"catmark_cube_creases1", 1e-2},
                                                                        {"catmark_cube_corner0", 1e-3},
                                                                        {"catmark_dart_edgeonly", 1e-2},
                                                                        {"catmark_fvar_bound4", 1e-3},
                                                                        {"catmark_torus_creases0", 1e-3}})
      cases.push_back({subdiv::test::shared_dir() + "/models/opensubdiv/" + name + ".obj", tol});
  for (const auto& [path, tol] : subdiv::test::sanitizer_subset(cases, 3)) {  // every 3rd in the ASan build
    const Mesh mesh = load(path);
    const LimitEvaluator eval(mesh);
    const Tessellation t = tessellate(mesh, eval, adaptive(tol));
    EXPECT_EQ(t.layout, TessLayout::Strips) << path;
    check_on_surface(mesh, eval, t, path);
    EXPECT_EQ(check_watertight(t, path, true), euler(mesh)) << path;
    EXPECT_TRUE(t.tolerance_met) << path;
    EXPECT_EQ(measure_deviation(t, eval, 4).distance, t.max_deviation.distance) << path;
    EXPECT_LE(dense_distance(mesh, eval, t, 8), tol * t.diagonal) << path;
  }
}

TEST(Tessellate, AdaptiveStoppedEarlyIsConsistent) {
  const Mesh mesh = load(subdiv::test::model("genus2.obj"));
  const LimitEvaluator eval(mesh);
  for (int variant = 0; variant < 3; ++variant) {
    TessellateOptions o = adaptive(1e-4);
    if (variant == 0) o.max_passes = 2;
    if (variant == 1) o.max_level = 2;
    if (variant == 2) o.max_passes = 3, o.root_grid = 3;
    const Tessellation t = tessellate(mesh, eval, o);
    EXPECT_FALSE(t.tolerance_met) << variant;
    EXPECT_GT(t.max_deviation.distance, t.tolerance) << variant;
    EXPECT_EQ(measure_deviation(t, eval, o.measure_samples).distance, t.max_deviation.distance) << variant;
    EXPECT_EQ(check_watertight(t, "genus2 stopped"), -2) << variant;
    for (int l : t.face_level) EXPECT_LE(l, o.max_level) << variant;
  }
}

TEST(Tessellate, BadOptions) {
  const Mesh mesh = load(subdiv::test::model("cube.obj"));
  const LimitEvaluator eval(mesh);
  EXPECT_THROW(tessellate(mesh, eval, uniform(0)), EvalError);
  EXPECT_THROW(tessellate(mesh, eval, adaptive(0)), EvalError);
  EXPECT_THROW(tessellate(mesh, eval, adaptive(-1)), EvalError);
  TessellateOptions o = adaptive(1e-3);
  o.root_grid = 65;
  EXPECT_THROW(tessellate(mesh, eval, o), EvalError);
}

}  // namespace
}  // namespace subdiv
