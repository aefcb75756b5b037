// build_mesh: manifold checks and the split_nonmanifold repair, on small hand-made cases
// and on OpenSubdiv's non-manifold regression shapes, checked against a brute-force
// classification written here.
#include "mesh/mesh_io.h"
#include "mesh/polygon_manifold.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <set>
#include <sstream>

using namespace subdiv;
using subdiv::test::shared_dir;

namespace {

std::vector<std::string> warnings;
ReadOptions opts(bool split) {
  warnings.clear();
  ReadOptions o;
  o.split_nonmanifold = split;
  o.warn = [](const std::string& w) { warnings.push_back(w); };
  return o;
}

Polygons parse(const std::string& text) {
  std::istringstream in(text);
  return read_obj_polygons(in, "mem.obj", opts(false));
}

// Brute force: is the polygon list a manifold, consistently oriented surface with simple
// faces? Edge -> faces by direction; vertex fans by flood fill over faces around it.
bool brute_force_manifold(const Polygons& p) {
  std::map<std::pair<int, int>, int> directed;
  std::map<std::pair<int, int>, int> undirected;
  std::map<int, std::vector<int>> faces_at;
  for (size_t f = 0; f < p.n_faces(); ++f) {
    int n = p.face_size(f);
    std::set<int> distinct;
    for (int i = 0; i < n; ++i) {
      int a = p.face_vertices[p.face_offsets[f] + i], b = p.face_vertices[p.face_offsets[f] + (i + 1) % n];
      distinct.insert(a);
      if (++directed[{a, b}] > 1) return false;
      if (++undirected[{std::min(a, b), std::max(a, b)}] > 2) return false;
      faces_at[a].push_back(static_cast<int>(f));
    }
    if (static_cast<int>(distinct.size()) != n) return false;
  }
  for (auto& [v, fs] : faces_at) {
    auto has_edge = [&](int f, int a, int b) {  // face f has undirected edge a-b
      int n = p.face_size(f);
      for (int i = 0; i < n; ++i) {
        int x = p.face_vertices[p.face_offsets[f] + i], y = p.face_vertices[p.face_offsets[f] + (i + 1) % n];
        if ((x == a && y == b) || (x == b && y == a)) return true;
      }
      return false;
    };
    std::set<int> reached{fs[0]};
    std::vector<int> todo{fs[0]};
    while (!todo.empty()) {
      int f = todo.back();
      todo.pop_back();
      for (int g : fs) {
        if (reached.count(g)) continue;
        for (int k = p.face_offsets[g]; k < p.face_offsets[g + 1]; ++k) {
          int w = p.face_vertices[k];
          if (w != v && has_edge(f, v, w) && has_edge(g, v, w)) {
            reached.insert(g), todo.push_back(g);
            break;
          }
        }
      }
    }
    if (reached.size() != std::set<int>(fs.begin(), fs.end()).size()) return false;
  }
  return true;
}

bool openmesh_manifold(const Mesh& m) {
  for (auto v : m.poly.vertices())
    if (!m.poly.is_manifold(v)) return false;
  return true;
}

}  // namespace

TEST(BuildMesh, NonManifoldEdgeSplit) {
  Polygons p = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  EXPECT_THROW(build_mesh(p, "mem.obj"), MeshError);
  Mesh m = build_mesh(p, "mem.obj", opts(true));
  EXPECT_EQ(m.n_faces(), 3u);
  EXPECT_EQ(m.n_vertices(), 7u);  // the third face gets its own copies of 0 and 1
  EXPECT_TRUE(openmesh_manifold(m));
  EXPECT_EQ(m.poly.point(PolyMesh::VertexHandle(5)), Vec3(0, 0, 0));
  EXPECT_EQ(m.poly.point(PolyMesh::VertexHandle(6)), Vec3(1, 0, 0));
  ASSERT_FALSE(warnings.empty());
  EXPECT_NE(warnings[0].find("mem.obj:8: non-manifold edge 0-1"), std::string::npos) << warnings[0];
}

TEST(BuildMesh, BowtieVertexSplit) {
  Polygons p = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\nf 1 2 3\nf 1 4 5\n");
  Mesh m = build_mesh(p, "mem.obj", opts(true));
  EXPECT_EQ(m.n_vertices(), 6u);
  EXPECT_TRUE(openmesh_manifold(m));
  EXPECT_EQ(m.poly.point(PolyMesh::VertexHandle(5)), Vec3(0, 0, 0));
  EXPECT_EQ(m.poly.to_vertex_handle(m.poly.halfedge_handle(PolyMesh::FaceHandle(1))).is_valid(), true);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("mem.obj:7: non-manifold vertex 0"), std::string::npos) << warnings[0];
}

TEST(BuildMesh, InconsistentOrientationSplit) {
  Polygons p = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n");
  Mesh m = build_mesh(p, "mem.obj", opts(true));
  EXPECT_EQ(m.n_vertices(), 6u);
  EXPECT_EQ(m.n_edges(), 6u);
  EXPECT_TRUE(openmesh_manifold(m));
}

TEST(BuildMesh, RepeatedVertexRepairs) {
  struct Case {
    const char* faces;
    std::vector<int> sizes;  // faces after the repair
  };
  const std::string v = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 1 0\nv -1 0 0\n";
  for (const Case& c : {Case{"f 1 2 2 3\n", {3}}, Case{"f 1 2 3 4 1\n", {4}}, Case{"f 1 2 3 1 5 6\n", {3, 3}},
                        Case{"f 1 2 1\nf 1 2 3\n", {3}}, Case{"f 1 2 3 3 3 4\n", {4}}}) {
    Polygons p = parse(v + c.faces);
    EXPECT_THROW(build_mesh(p, "mem.obj"), MeshError) << c.faces;
    Mesh m = build_mesh(p, "mem.obj", opts(true));
    std::vector<int> sizes;
    for (auto f : m.poly.faces()) sizes.push_back(static_cast<int>(m.poly.valence(f)));
    EXPECT_EQ(sizes, c.sizes) << c.faces;
    EXPECT_TRUE(openmesh_manifold(m)) << c.faces;
    EXPECT_FALSE(warnings.empty());
  }
}

TEST(BuildMesh, TagsFollowSplitCopies) {
  // Two quads share only vertex 0 (bowtie); crease on edge 0-1, corner at 0, hole on face 1.
  Polygons p = parse(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0 0\nv -1 -1 0\nv 0 -1 0\n"
      "f 1 2 3 4\nf 1 5 6 7\nt crease 2/1/0 0 1 3\nt corner 1/1/0 0 2\nt hole 1/0/0 1\n");
  Mesh m = build_mesh(p, "mem.obj", opts(true));
  ASSERT_EQ(m.n_vertices(), 8u);
  EXPECT_EQ(m.vertex_sharpness[0], 2.0);
  EXPECT_EQ(m.vertex_sharpness[7], 2.0);  // the copy of vertex 0 keeps the corner
  EXPECT_EQ(m.face_hole, (std::vector<char>{0, 1}));
  auto h = m.poly.find_halfedge(PolyMesh::VertexHandle(0), PolyMesh::VertexHandle(1));
  ASSERT_TRUE(h.is_valid());
  EXPECT_EQ(m.edge_sharpness[m.poly.edge_handle(h).idx()], 3.0);
}

TEST(BuildMesh, FindProblemAgreesWithBruteForceOnSmallCases) {
  for (const char* faces : {"f 1 2 3\nf 1 3 4\n", "f 1 2 3\nf 1 4 3\n", "f 1 2 3\nf 3 4 1\nf 1 4 5\n",
                            "f 1 2 3\nf 4 5 1\n", "f 1 2 3 4\nf 4 3 5\n", "f 1 2 3\nf 2 1 4\nf 1 2 5\n"}) {
    Polygons p = parse(std::string("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv -1 0 0\n") + faces);
    EXPECT_EQ(!find_manifold_problem(p).has_value(), brute_force_manifold(p)) << faces;
  }
}

TEST(BuildMesh, SharedShapesErrorIffNonManifoldAndSplitBuilds) {
  SUBDIV_REQUIRE_SHARED();
  int nonmanifold = 0, total = 0;
  for (const auto& entry : std::filesystem::directory_iterator(shared_dir() + "/models/opensubdiv")) {
    if (entry.path().extension() != ".obj") continue;
    const std::string path = entry.path().string(), name = entry.path().filename().string();
    ++total;
    Polygons p = read_polygons(path, opts(false));
    const bool manifold = brute_force_manifold(p);
    if (name.rfind("catmark_nonman_", 0) == 0 && name != "catmark_nonman_bareverts.obj") {
      EXPECT_FALSE(manifold) << name;
    }
    if (name == "catmark_val2_nonman.obj") {
      EXPECT_FALSE(manifold);
    }
    if (manifold) {
      Mesh m = build_mesh(p, path, opts(false));
      EXPECT_TRUE(openmesh_manifold(m)) << name;
      continue;
    }
    ++nonmanifold;
    try {
      build_mesh(p, path, opts(false));
      ADD_FAILURE() << name << " accepted";
    } catch (const MeshError& e) {
      std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path + ":", 0), 0u) << msg;
      EXPECT_TRUE(msg.find("non-manifold") != std::string::npos || msg.find("repeats vertex") != std::string::npos ||
                  msg.find("same direction") != std::string::npos)
          << msg;
      // The line named holds an `f` of the file.
      int line = std::stoi(msg.substr(path.size() + 1));
      EXPECT_NE(std::find(p.lines.faces.begin(), p.lines.faces.end(), line), p.lines.faces.end()) << msg;
    }
    Mesh m = build_mesh(p, path, opts(true));
    EXPECT_TRUE(openmesh_manifold(m)) << name;
    EXPECT_FALSE(warnings.empty()) << name;
    EXPECT_TRUE(brute_force_manifold(to_polygons(m))) << name;
    EXPECT_GE(m.n_vertices(), p.points.size()) << name;
    // Faithful: every output vertex sits where an input vertex is.
    std::set<std::array<double, 3>> input(p.points.begin(), p.points.end());
    for (auto v : m.poly.vertices()) {
      auto q = m.poly.point(v);
      EXPECT_TRUE(input.count({q[0], q[1], q[2]})) << name;
    }
  }
  EXPECT_GE(total, 70);
  EXPECT_GE(nonmanifold, 8);  // nonman_* (7 of them), val2_nonman, fan, gregory_test4
}
