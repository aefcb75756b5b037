// Analytic properties of uniform refinement: planarity, the bicubic B-spline limit mask on
// a regular grid, element counts (Euler characteristic, 4^K growth), the memory guard.
#include "subdiv/refine/limit_mask.h"
#include "osd_oracle.h"

#include <random>

namespace subdiv::test {
namespace {

// A planar control mesh: a jittered grid with some quads split into triangles and two
// merged into a hexagon, then rotated into a tilted plane.
Mesh planar_mesh(Vec3* normal) {
  const int n = 6;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.03, 0.03);
  std::vector<Vec3> pts;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) pts.push_back(Vec3(i / double(n) + jitter(rng), j / double(n) + jitter(rng), 0));
  std::vector<std::vector<int>> faces;
  auto id = [&](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (j == 2 && i == 2) {
        faces.push_back({id(2, 2), id(3, 2), id(4, 2), id(4, 3), id(3, 3), id(2, 3)});  // hexagon
        continue;
      }
      if (j == 2 && i == 3) continue;
      if ((i + j) % 5 == 0) {
        faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  // Rotate the plane z = 0 about an oblique axis and shift it.
  const Vec3 axis = Vec3(1, 2, 0.5).normalized();
  const double a = 0.7, c = std::cos(a), s = std::sin(a);
  auto rot = [&](const Vec3& p) { return p * c + (axis % p) * s + axis * (axis | p) * (1 - c) + Vec3(0.3, -1, 2); };
  for (auto& p : pts) p = rot(p);
  *normal = (rot(Vec3(0, 0, 1)) - rot(Vec3(0, 0, 0))).normalized();
  return make_mesh(pts, faces);
}

TEST(RefineAnalytic, PlanarMeshStaysPlanar) {
  Vec3 nrm;
  Mesh m = planar_mesh(&nrm);
  set_crease(m, 8, 9, 1.5);
  set_crease(m, 9, 10, kInfiniteSharpness);
  m.vertex_sharpness[20] = 2.0;
  const Vec3 origin = m.poly.point(PolyMesh::VertexHandle(0));
  const double diag = bbox_diagonal(m);
  for (BoundaryInterpolation b : {BoundaryInterpolation::EdgeOnly, BoundaryInterpolation::EdgeAndCorner}) {
    m.boundary = b;
    for (int K = 0; K <= 4; ++K)
      for (bool limit : {false, true}) {
        if (K == 0 && !limit) continue;
        RefineOptions o;
        o.limit = limit;
        const Polygons p = refine_uniform(m, K, o);
        double worst = 0;
        for (const auto& q : p.points) worst = std::max(worst, std::abs((Vec3(q[0], q[1], q[2]) - origin) | nrm));
        EXPECT_LE(worst / diag, 1e-13) << "level " << K << (limit ? " limit" : "");
      }
  }
}

// On a regular torus grid the limit of every vertex is the bicubic B-spline corner mask
// (1,4,1) x (1,4,1) / 36 of its 3x3 neighbourhood, at any level (a vertex keeps its index).
TEST(RefineAnalytic, TorusLimitIsBicubicBsplineMask) {
  const int n = 8, m = 6;
  const Mesh torus = torus_mesh(n, m);
  auto P = [&](int i, int j) { return torus.poly.point(PolyMesh::VertexHandle(((j + m) % m) * n + (i + n) % n)); };
  const double w[3] = {1, 4, 1};
  std::vector<Vec3> mask(n * m, Vec3(0, 0, 0));
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i)
      for (int b = -1; b <= 1; ++b)
        for (int a = -1; a <= 1; ++a) mask[j * n + i] += (w[a + 1] * w[b + 1] / 36.0) * P(i + a, j + b);
  const double diag = bbox_diagonal(torus);
  for (int K = 0; K <= 3; ++K) {
    RefineOptions o;
    o.limit = true;
    const Polygons p = refine_uniform(torus, K, o);
    double worst = 0;
    for (int v = 0; v < n * m; ++v)
      worst = std::max(worst, (Vec3(p.points[v][0], p.points[v][1], p.points[v][2]) - mask[v]).norm());
    EXPECT_LE(worst / diag, 1e-14) << "level " << K;
  }
}

TEST(RefineAnalytic, CountsFollowEulerAndQuadGrowth) {
  for (const Mesh& mesh : {cube_mesh(), ngon_mesh(), grid_mesh(3, 2), torus_mesh(5, 4)}) {
    SchemeOptions o;
    const Level base = level_from_mesh(mesh, &o);
    const int chi = base.n_vertices - base.n_edges() + base.n_faces();
    const std::vector<Vec3> pts = mesh_points(mesh);
    int faces1 = 0;
    for (int K = 0; K <= 5; ++K) {
      UniformRefiner R;
      R.refine(base, pts, o, K);
      const Level& L = R.level();
      EXPECT_EQ(L.n_vertices - L.n_edges() + L.n_faces(), chi) << "level " << K;
      const LevelCounts c = level_counts(base, K);
      EXPECT_EQ(c.vertices, L.n_vertices);
      EXPECT_EQ(c.edges, L.n_edges());
      EXPECT_EQ(c.faces, L.n_faces());
      if (K == 1) {
        faces1 = L.n_faces();
        EXPECT_EQ(faces1, static_cast<int>(base.face_verts.size()));  // the first level makes quads
        EXPECT_TRUE(L.all_quads());
      }
      if (K >= 1) {
        EXPECT_EQ(L.n_faces(), faces1 << (2 * (K - 1))) << "level " << K;
      }
    }
  }
}

TEST(RefineAnalytic, LevelZeroReturnsTheControlMesh) {
  const Mesh cube = cube_mesh();
  const Polygons p = refine_uniform(cube, 0);
  ASSERT_EQ(p.points.size(), 8u);
  ASSERT_EQ(p.n_faces(), 6u);
  for (auto v : cube.poly.vertices())
    for (int k = 0; k < 3; ++k) EXPECT_EQ(p.points[v.idx()][k], cube.poly.point(v)[k]);
}

TEST(RefineAnalytic, MemoryGuardRefusesWithOneLine) {
  const Mesh cube = cube_mesh();
  const Level base = level_from_mesh(cube);
  EXPECT_NO_THROW(check_refine_memory(base, 3, std::int64_t(1) << 40));
  try {
    check_refine_memory(base, 6, 1 << 20);  // 24,576 faces do not fit in 1 MiB
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("MemAvailable"), std::string::npos) << msg;
    EXPECT_NE(msg.find("level 6"), std::string::npos) << msg;
    EXPECT_EQ(msg.find('\n'), std::string::npos);
  }
  EXPECT_GT(refine_bytes_estimate(base, 6), 24576 * 4 * 8);
  // Past the 32-bit index range refine_uniform refuses before allocating anything.
  EXPECT_THROW(refine_uniform(cube, 16), std::runtime_error);
  EXPECT_GT(available_memory_bytes(), 0);
}

// The two-task mode (connectivity and points concurrently) computes the same level.
TEST(RefineAnalytic, TwoTasksEqualsSerial) {
  Mesh m = ngon_mesh();
  m.crease_method = CreaseMethod::Chaikin;
  set_crease(m, 0, 1, 1.6);
  set_crease(m, 1, 2, 0.4);
  m.vertex_sharpness[10] = 2.5;
  m.face_hole[3] = 1;
  SchemeOptions o;
  const Level base = level_from_mesh(m, &o);
  const std::vector<Vec3> pts = mesh_points(m);
  for (int K = 1; K <= 4; ++K) {
    UniformRefiner a, b;
    a.refine(base, pts, o, K, false);
    b.refine(base, pts, o, K, true);
    EXPECT_EQ(a.level().face_verts, b.level().face_verts);
    EXPECT_EQ(a.level().face_edges, b.level().face_edges);
    EXPECT_EQ(a.level().edge_verts, b.level().edge_verts);
    EXPECT_EQ(a.level().edge_sharpness, b.level().edge_sharpness);
    EXPECT_EQ(a.level().face_hole, b.level().face_hole);
    ASSERT_EQ(a.points().size(), b.points().size());
    for (size_t i = 0; i < a.points().size(); ++i) EXPECT_EQ(a.points()[i], b.points()[i]);
  }
  expect_matches_far(m, 3, "ngon chaikin with hole");
}

}  // namespace
}  // namespace subdiv::test
