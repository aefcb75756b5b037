// topology_stats on models with known values, and on every manifold OpenSubdiv regression
// shape against the statistics in its INDEX.md and a brute-force count from the face list.
#include "mesh/mesh_io.h"
#include "mesh/topology_stats.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

using namespace subdiv;
using subdiv::test::model;
using subdiv::test::shared_dir;

namespace {

TopologyStats stats_of(const std::string& path) { return topology_stats(read_mesh(path)); }

int brute_force_edges(const Polygons& p) {
  std::set<std::pair<int, int>> edges;
  for (size_t f = 0; f < p.n_faces(); ++f)
    for (int i = 0; i < p.face_size(f); ++i) {
      int a = p.face_vertices[p.face_offsets[f] + i];
      int b = p.face_vertices[p.face_offsets[f] + (i + 1) % p.face_size(f)];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  return static_cast<int>(edges.size());
}

struct IndexRow {
  int faces = 0, verts = 0, boundary_edges = 0, nonmanifold_edges = 0, max_valence = 0, ev_interior = 0,
      ev_boundary = 0, degenerate = 0, inconsistent = 0;
  std::map<int, int> degrees;
};

// Rows of /work/shared/models/opensubdiv/INDEX.md's table, by shape name.
std::map<std::string, IndexRow> read_index(const std::string& path) {
  std::map<std::string, IndexRow> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("| catmark_", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while (std::getline(ss, cell, '|')) cells.push_back(cell);
    if (cells.size() < 13) continue;
    IndexRow r;
    r.faces = std::stoi(cells[1]);
    r.verts = std::stoi(cells[2]);
    std::stringstream deg(cells[3]);
    std::string item;
    while (std::getline(deg, item, ',')) {
      auto colon = item.find(':');
      r.degrees[std::stoi(item.substr(0, colon))] = std::stoi(item.substr(colon + 1));
    }
    r.boundary_edges = std::stoi(cells[5]);
    r.nonmanifold_edges = std::stoi(cells[6]);
    r.max_valence = std::stoi(cells[8]);
    r.ev_interior = std::stoi(cells[9]);
    r.ev_boundary = std::stoi(cells[10]);
    r.degenerate = std::stoi(cells[11]);
    r.inconsistent = std::stoi(cells[12]);
    std::string name = cells[0];
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    rows[name] = r;
  }
  return rows;
}

}  // namespace

TEST(TopologyStats, Cube) {
  auto s = stats_of(model("cube.obj"));
  EXPECT_EQ(s.vertices, 8);
  EXPECT_EQ(s.edges, 12);
  EXPECT_EQ(s.faces, 6);
  EXPECT_EQ(s.euler(), 2);
  ASSERT_EQ(s.components.size(), 1u);
  EXPECT_EQ(s.components[0].genus(), 0);
  EXPECT_TRUE(s.components[0].closed());
  EXPECT_EQ(s.vertex_valences, (std::map<int, int>{{3, 8}}));
  EXPECT_EQ(s.extraordinary_interior, 8);
  EXPECT_EQ(s.boundary_loops, 0);
  EXPECT_EQ(s.bbox_min, (std::array<double, 3>{-1, -1, -1}));
  EXPECT_EQ(s.bbox_max, (std::array<double, 3>{1, 1, 1}));
}

TEST(TopologyStats, ClosedPolyhedra) {
  auto t = stats_of(model("tetrahedron.obj"));
  EXPECT_EQ(std::make_tuple(t.vertices, t.edges, t.faces), std::make_tuple(4, 6, 4));
  auto p = stats_of(model("pyramid.obj"));
  EXPECT_EQ(std::make_tuple(p.vertices, p.edges, p.faces), std::make_tuple(5, 8, 5));
  EXPECT_EQ(p.face_degrees, (std::map<int, int>{{3, 4}, {4, 1}}));
  EXPECT_EQ(p.vertex_valences, (std::map<int, int>{{3, 4}, {4, 1}}));
  auto o = stats_of(model("octahedron.off"));
  EXPECT_EQ(std::make_tuple(o.vertices, o.edges, o.faces), std::make_tuple(6, 12, 8));
  for (const auto* s : {&t, &p, &o}) {
    EXPECT_EQ(s->euler(), 2);
    EXPECT_EQ(s->components.at(0).genus(), 0);
  }
}

TEST(TopologyStats, TorusGridIsRegularGenusOne) {
  auto s = stats_of(model("torus_grid.obj"));
  EXPECT_EQ(std::make_tuple(s.vertices, s.edges, s.faces), std::make_tuple(48, 96, 48));
  EXPECT_EQ(s.euler(), 0);
  EXPECT_EQ(s.components.at(0).genus(), 1);
  EXPECT_EQ(s.vertex_valences, (std::map<int, int>{{4, 48}}));
  EXPECT_EQ(s.extraordinary_interior + s.extraordinary_boundary, 0);
}

TEST(TopologyStats, GenusTwo) {
  auto s = stats_of(model("genus2.obj"));
  EXPECT_EQ(s.euler(), -2);
  ASSERT_EQ(s.components.size(), 1u);
  EXPECT_EQ(s.components[0].genus(), 2);
  EXPECT_EQ(s.boundary_loops, 0);
  EXPECT_EQ(s.face_degrees.size(), 1u);  // all quads
}

TEST(TopologyStats, PlaneGridHasOneBoundaryLoop) {
  auto s = stats_of(model("plane_grid.obj"));
  EXPECT_EQ(std::make_tuple(s.vertices, s.edges, s.faces), std::make_tuple(25, 40, 16));
  EXPECT_EQ(s.boundary_loops, 1);
  EXPECT_EQ(s.boundary_edges, 16);
  EXPECT_EQ(s.euler(), 1);
  EXPECT_EQ(s.components.at(0).genus(), 0);
  EXPECT_EQ(s.extraordinary_interior, 0);
  EXPECT_EQ(s.extraordinary_boundary, 4);  // the 4 corners have valence 2
  EXPECT_EQ(s.bbox_min[2], 0.0);
  EXPECT_EQ(s.bbox_max[2], 0.0);
}

TEST(TopologyStats, ValenceModelsNgonsAndTags) {
  auto v = stats_of(model("valences.obj"));
  EXPECT_EQ(v.extraordinary_interior, 4);
  for (int n : {5, 6, 8}) EXPECT_EQ(v.vertex_valences[n], 1) << n;
  EXPECT_EQ(v.components.size(), 4u);
  auto vp = stats_of(model("valences_planar.obj"));
  EXPECT_EQ(vp.extraordinary_interior, 3);
  EXPECT_EQ(vp.vertex_valences[5], 1);
  EXPECT_EQ(vp.vertex_valences[8], 1);
  EXPECT_EQ(vp.bbox_min[2], 0.0);
  EXPECT_EQ(vp.bbox_max[2], 0.0);
  auto g = stats_of(model("ngons.obj"));
  EXPECT_EQ(g.face_degrees, (std::map<int, int>{{3, 6}, {5, 6}, {6, 1}}));
  EXPECT_EQ(g.boundary_loops, 1);
  auto c = stats_of(model("creased_cube.obj"));
  EXPECT_EQ(c.crease_edges, 5);
  EXPECT_EQ(c.infinitely_sharp_edges, 1);
  EXPECT_EQ(c.corners, 2);
  EXPECT_EQ(c.holes, 0);
}

TEST(TopologyStats, IsolatedVerticesCountedApart) {
  SUBDIV_REQUIRE_SHARED();
  auto s = stats_of(shared_dir() + "/models/opensubdiv/catmark_nonman_bareverts.obj");
  EXPECT_EQ(s.vertices, 25);
  EXPECT_EQ(s.isolated_vertices, 10);  // INDEX.md: 25 (10 unused)
  int in_components = 0;
  for (auto& c : s.components) in_components += c.vertices;
  EXPECT_EQ(in_components, 15);
}

TEST(TopologyStats, SharedShapesMatchIndexAndBruteForce) {
  SUBDIV_REQUIRE_SHARED();
  const std::string dir = shared_dir() + "/models/opensubdiv";
  auto index = read_index(dir + "/INDEX.md");
  ASSERT_GE(index.size(), 70u);
  int compared = 0, vertex_nonmanifold = 0;
  for (const auto& [name, row] : index) {
    if (row.nonmanifold_edges || row.degenerate || row.inconsistent) continue;
    const std::string path = dir + "/" + name;
    ReadOptions quiet;
    quiet.warn = [](const std::string&) {};
    Polygons p = read_polygons(path, quiet);
    Mesh m;
    try {
      m = build_mesh(p, path, quiet);
    } catch (const MeshError& e) {  // a vertex with several fans: INDEX.md does not look at vertices
      EXPECT_NE(std::string(e.what()).find("non-manifold vertex"), std::string::npos) << e.what();
      ++vertex_nonmanifold;
      continue;
    }
    auto s = topology_stats(m);
    ++compared;
    EXPECT_EQ(s.faces, row.faces) << name;
    EXPECT_EQ(s.vertices, row.verts) << name;
    EXPECT_EQ(s.face_degrees, row.degrees) << name;
    EXPECT_EQ(s.boundary_edges, row.boundary_edges) << name;
    EXPECT_EQ(s.vertex_valences.rbegin()->first, row.max_valence) << name;
    EXPECT_EQ(s.extraordinary_interior, row.ev_interior) << name;
    EXPECT_EQ(s.extraordinary_boundary, row.ev_boundary) << name;
    const int chi = static_cast<int>(p.points.size()) - brute_force_edges(p) + static_cast<int>(p.n_faces());
    EXPECT_EQ(s.euler(), chi) << name;
    int sum = s.isolated_vertices;
    for (const auto& c : s.components) {
      sum += c.euler();
      EXPECT_EQ((2 - c.euler() - c.boundary_loops) % 2, 0) << name;  // orientable: chi + b even
      EXPECT_GE(c.genus(), 0) << name;
    }
    EXPECT_EQ(sum, chi) << name;
  }
  std::cout << "compared " << compared << " shapes with INDEX.md; " << vertex_nonmanifold
            << " rejected for a non-manifold vertex\n";
  EXPECT_GE(compared, 60);
  EXPECT_LE(vertex_nonmanifold, 2);  // catmark_nonman_verts, catmark_gregory_test4
  auto torus = stats_of(dir + "/catmark_torus.obj");
  EXPECT_EQ(torus.components.at(0).genus(), 1);
}
