// Display geometry (render/core/surface_mesh.h): the wire's edges and the closed-orientation test,
// both linear-time bucket passes, against brute force (std::set of edges) on refined models,
// open, flipped, duplicated and non-manifold inputs.
#include "render/core/surface_mesh.h"
#include "mesh/mesh_io.h"
#include "subdiv/refine/refine.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <set>
#include <utility>

using namespace subdiv;
using namespace subdiv::render;

namespace {

std::set<std::pair<std::uint32_t, std::uint32_t>> brute_edges(const Polygons& p) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> s;
  std::set<int> holes(p.holes.begin(), p.holes.end());
  for (size_t f = 0; f < p.n_faces(); ++f) {
    if (holes.count(int(f))) continue;
    const int n = p.face_size(f);
    for (int i = 0; i < n; ++i) {
      std::uint32_t a = p.face_vertices[p.face_offsets[f] + i], b = p.face_vertices[p.face_offsets[f] + (i + 1) % n];
      s.insert({std::min(a, b), std::max(a, b)});
    }
  }
  return s;
}

int brute_orientation(const SurfaceMesh& m) {
  std::multiset<std::pair<std::uint32_t, std::uint32_t>> d;
  double volume = 0;
  for (size_t t = 0; t < m.n_triangles(); ++t) {
    const std::uint32_t* v = &m.triangles[3 * t];
    for (int k = 0; k < 3; ++k) d.insert({v[k], v[(k + 1) % 3]});
    volume += glm::dot(glm::dvec3(m.positions[v[0]]),
                       glm::cross(glm::dvec3(m.positions[v[1]]), glm::dvec3(m.positions[v[2]])));
  }
  for (const auto& e : d)
    if (d.count(e) != 1 || d.count({e.second, e.first}) != 1) return 0;
  return volume > 0 ? 1 : volume < 0 ? -1 : 0;
}

void check_edges(const Polygons& p, const std::string& what) {
  const LineSet ls = polygon_edges(p);
  std::set<std::pair<std::uint32_t, std::uint32_t>> got;
  for (size_t i = 0; i + 1 < ls.segments.size(); i += 2)
    EXPECT_TRUE(
        got.insert({std::min(ls.segments[i], ls.segments[i + 1]), std::max(ls.segments[i], ls.segments[i + 1])}).second)
        << what << ": a segment twice";
  EXPECT_EQ(got, brute_edges(p)) << what;
}

TEST(SurfaceMesh, WireEdgesAndOrientationMatchBruteForce) {
  std::vector<std::string> paths = {test::model("cube.obj"), test::model("genus2.obj"), test::model("plane_grid.obj"),
                                    test::model("ngons.obj"), test::model("valences.obj")};
  if (!test::shared_dir().empty())
    for (const char* n : {"catmark_hole_test1", "catmark_nonman_edge100", "catmark_pole360", "catmark_fan", "catmark_torus"})
      paths.push_back(test::shared_dir() + "/models/opensubdiv/" + n + ".obj");
  for (const std::string& path : paths) {
    ReadOptions ro;
    ro.split_nonmanifold = true;  // non-manifold input is split at its edges first
    const Mesh mesh = read_mesh(path, ro);
    for (int level : {0, 2}) {
      const Polygons p = level == 0 ? to_polygons(mesh) : refine_uniform(mesh, level);
      check_edges(p, path + " level " + std::to_string(level));
      SurfaceMesh m = triangulate(p);
      EXPECT_EQ(closed_orientation(m), brute_orientation(m)) << path << " level " << level;
      for (size_t t = 0; t < m.n_triangles(); ++t) std::swap(m.triangles[3 * t + 1], m.triangles[3 * t + 2]);
      EXPECT_EQ(closed_orientation(m), brute_orientation(m)) << path << " flipped, level " << level;
    }
  }
}

TEST(SurfaceMesh, OrientationRejectsBrokenClosedMeshes) {
  const Mesh cube = read_mesh(test::model("cube.obj"));
  SurfaceMesh m = triangulate(refine_uniform(cube, 1));
  ASSERT_EQ(closed_orientation(m), 1);
  SurfaceMesh flipped_one = m;  // one triangle against its neighbours
  std::swap(flipped_one.triangles[1], flipped_one.triangles[2]);
  EXPECT_EQ(closed_orientation(flipped_one), 0);
  SurfaceMesh doubled = m;  // a triangle twice: its edges occur twice
  doubled.triangles.insert(doubled.triangles.end(), m.triangles.begin(), m.triangles.begin() + 3);
  EXPECT_EQ(closed_orientation(doubled), 0);
  SurfaceMesh open = m;  // one triangle removed
  open.triangles.resize(open.triangles.size() - 3);
  EXPECT_EQ(closed_orientation(open), 0);
  SurfaceMesh bad = m;  // an index out of range is not a closed mesh (and no crash)
  bad.triangles[0] = std::uint32_t(bad.positions.size());
  EXPECT_EQ(closed_orientation(bad), 0);
}

}  // namespace
