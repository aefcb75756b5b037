// Limit positions (--limit) against OpenSubdiv Far's PrimvarRefiner::Limit.
//
// Far's Limit applies closed-form masks at the last level, which is the exact limit only
// where the vertex neighbourhood is stationary: no semi-sharp crease or corner left at the
// vertex, all incident faces quads, not a dart (see ../shared/notes/opensubdiv-as-oracle.md).
// Such vertices are compared with Far's Limit at the same level. Every other vertex v is
// compared with Far's Limit at the first deeper level where v (a vertex keeps its index
// in Far's numbering) has become stationary; darts and interior valence-2 vertices never
// do, and are compared with Far's refined positions, whose distance to the limit shrinks
// geometrically: |ours - x_k| <= 3 |x_k - x_{k-1}| (subdominant eigenvalue <= 3/4).
#include "subdiv/refine/limit_mask.h"
#include "osd_oracle.h"

#include <iostream>

namespace subdiv::test {
namespace {

// Far's Limit is exact at vertex v of this level (restated from the oracle notes).
bool far_limit_exact(const Level& L, const VertexFaces& vf, int v) {
  if (L.vertex_n_edges[v] == 0) return true;
  if (is_semi_sharp(L.vertex_sharp(v))) return false;
  for (int i = vf.begin(v); i < vf.end(v); ++i)
    if (L.face_size(vf.faces[i]) != 4) return false;
  return true;
}

// Stationary and given a closed form by Far (not a dart, not interior valence 2).
bool stationary_closed_form(const Level& L, const VertexFaces& vf, int v, const std::vector<int>& sharp,
                            const std::vector<char>& semi) {
  if (!far_limit_exact(L, vf, v) || semi[v]) return false;
  const bool corner = is_sharp(L.vertex_sharp(v));
  if (!corner && sharp[v] == 1) return false;                              // dart
  if (!corner && sharp[v] == 0 && L.vertex_n_edges[v] == 2) return false;  // valence 2
  return true;
}

struct LevelInfo {
  std::vector<int> sharp;
  std::vector<char> semi;
  VertexFaces vf;
};

LevelInfo info_of(const Level& L) {
  LevelInfo I;
  I.sharp.assign(L.n_vertices, 0);
  I.semi.assign(L.n_vertices, 0);
  for (int e = 0; e < L.n_edges(); ++e) {
    const Sharpness s = L.edge_sharp(e);
    for (int k = 0; k < 2; ++k) {
      const int v = L.edge_verts[2 * e + k];
      I.sharp[v] += s > 0;
      I.semi[v] |= is_semi_sharp(s);
    }
  }
  I.vf.build(L);
  return I;
}

struct LimitCheck {
  int same_level = 0, deeper = 0, geometric = 0, unchecked = 0;
  double max_error = 0;
};

// max_faces bounds the deeper levels used for vertices not stationary at level K (0: none).
void check_limit(const Mesh& mesh, int K, const std::string& label, LimitCheck& total, int max_faces = 30000) {
  SchemeOptions o;
  const Level base = level_from_mesh(mesh, &o);
  const std::vector<Vec3> pts = mesh_points(mesh);
  UniformRefiner R;
  R.refine(base, pts, o, K);
  std::vector<Vec3> ours;
  limit_positions(R.level(), o, R.points(), ours);
  const int n = R.level().n_vertices;
  const double diag = bbox_diagonal(mesh);
  std::vector<char> done(n, 0);
  int remaining = n;
  // Deeper levels until every vertex is checked or the mesh gets too large.
  int max_level = K;
  while (max_faces > 0 && level_counts(base, max_level + 1).faces <= max_faces && max_level < K + 8) ++max_level;
  std::vector<std::vector<OsdPoint>> lv;
  if (max_level > K) lv = osd_interpolate(*osd_refiner(mesh, max_level), mesh);
  for (int k = std::max(K, 0); k <= max_level && remaining > 0; ++k) {
    UniformRefiner Rk;
    Rk.refine(base, pts, o, k);
    const Level& Lk = Rk.level();
    const LevelInfo I = info_of(Lk);
    std::vector<OsdPoint> far_limit;
    if (k >= 1 || base.all_quads()) {
      // Far's Limit needs the refiner's last level; build one for level k.
      auto fk = osd_refiner(mesh, k);
      auto lk = osd_interpolate(*fk, mesh);
      far_limit = osd_limit(*fk, lk[k]);
    }
    for (int v = 0; v < n; ++v) {
      if (done[v]) continue;
      if (!far_limit.empty() && stationary_closed_form(Lk, I.vf, v, I.sharp, I.semi)) {
        const double err = distance(ours[v], far_limit[v]) / diag;
        EXPECT_LE(err, 1e-12) << label << " level " << K << " vertex " << v << " (Far limit at level " << k << ")";
        total.max_error = std::max(total.max_error, err);
        (k == K ? total.same_level : total.deeper)++;
        done[v] = 1;
        --remaining;
      } else if (k == max_level && k > K && far_limit_exact(Lk, I.vf, v) && !I.semi[v]) {
        // Dart or valence 2: never a closed form; bound by the geometric convergence.
        const double step = distance(Vec3(lv[k][v].p[0], lv[k][v].p[1], lv[k][v].p[2]), lv[k - 1][v]);
        const double err = distance(ours[v], lv[k][v]);
        EXPECT_LE(err, 3 * step + 1e-12 * diag) << label << " level " << K << " vertex " << v;
        ++total.geometric;
        done[v] = 1;
        --remaining;
      }
    }
  }
  total.unchecked += remaining;
}

void report(const char* what, const LimitCheck& c) {
  std::cout << "  " << what << ": vertices checked against Far's Limit at their own level: " << c.same_level
            << ", at a deeper level: " << c.deeper << ", by geometric convergence (darts, valence 2): " << c.geometric
            << ", not checked (Far not exact there within the size budget): " << c.unchecked << "; max error "
            << c.max_error << " x diagonal\n";
}

TEST(RefineLimit, ProgrammaticMeshes) {
  LimitCheck c;
  for (int K = 0; K <= 2; ++K) {
    check_limit(cube_mesh(), K, "cube", c);
    check_limit(ngon_mesh(), K, "ngon", c);
    check_limit(grid_mesh(4, 3), K, "grid", c);
    Mesh m = cube_mesh();
    set_crease(m, 0, 1, 0.5);
    set_crease(m, 1, 2, 2.3);
    set_crease(m, 4, 5, kInfiniteSharpness);
    set_crease(m, 5, 6, kInfiniteSharpness);
    m.vertex_sharpness[7] = 1.5;
    check_limit(m, K, "creased cube", c);
    Mesh d = cube_mesh();
    set_crease(d, 0, 1, kInfiniteSharpness);  // darts at vertices 0 and 1
    check_limit(d, K, "dart cube", c);
  }
  report("programmatic meshes, K = 0..2", c);
  EXPECT_EQ(c.unchecked, 0);
  EXPECT_GT(c.geometric, 0);
  EXPECT_GT(c.deeper, 0);
}

// K = 1..4 at the same level: every vertex Far's Limit is exact for.
TEST(RefineLimit, SharedShapesLevels1To4) {
  SUBDIV_REQUIRE_SHARED();
  LimitCheck c;
  for (const auto& path : shared_shapes()) {
    const std::string name = std::filesystem::path(path).filename().string();
    Mesh mesh = read_mesh(path, quiet_read(true));
    for (int K = 1; K <= (mesh.n_faces() > 500 ? 3 : 4); ++K) check_limit(mesh, K, name, c, 0);
  }
  report("shapes, K = 1..4", c);
  EXPECT_GT(c.same_level, 0);
}

// K = 0 (limit of the control vertices) and K = 2, following the other vertices deeper.
TEST(RefineLimit, SharedShapesDeeper) {
  SUBDIV_REQUIRE_SHARED();
  LimitCheck c;
  for (const auto& path : shared_shapes()) {
    const std::string name = std::filesystem::path(path).filename().string();
    Mesh mesh = read_mesh(path, quiet_read(true));
    for (int K : {0, 2}) check_limit(mesh, K, name, c, 20000);
  }
  report("shapes, K = 0 and 2, deeper references", c);
  EXPECT_GT(c.deeper, 0);
  EXPECT_GT(c.geometric, 0);
}

// The real meshes in ../shared/models/meshes and every mesh in models/: K = 1..3 at the
// same level, K = 0 followed deeper.
TEST(RefineLimit, RealMeshesAndModels) {
  std::vector<std::string> paths;
  if (!shared_dir().empty())
    for (const char* name :
         {"spot_control_mesh.obj", "geomview_cube.off", "geomview_mushroom.off", "spot_low_resolution.obj"})
      if (std::filesystem::exists(shared_dir() + "/models/meshes/" + name))
        paths.push_back(shared_dir() + "/models/meshes/" + name);
  const std::string models = source_dir() + "/models";
  if (std::filesystem::is_directory(models))
    for (const auto& e : std::filesystem::directory_iterator(models))
      if (e.path().extension() == ".obj" || e.path().extension() == ".off") paths.push_back(e.path().string());
  if (paths.empty()) GTEST_SKIP() << "no shared meshes and no models/";
  std::sort(paths.begin(), paths.end());
  LimitCheck c;
  for (const auto& path : paths) {
    const std::string name = std::filesystem::path(path).filename().string();
    Mesh mesh = read_mesh(path, quiet_read(true));
    for (int K = 1; K <= (mesh.n_faces() > 1000 ? 2 : 3); ++K) check_limit(mesh, K, name, c, 0);
    check_limit(mesh, 0, name, c, 60000);
  }
  report("real meshes and models/, K = 0..3", c);
  EXPECT_GT(c.same_level, 0);
}

}  // namespace
}  // namespace subdiv::test
