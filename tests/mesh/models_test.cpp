// models/: every bundled mesh reads without warnings, is manifold, is listed in
// models/README.md, and is oriented counter-clockwise seen from outside (closed meshes:
// positive enclosed volume; open ones, all of which face +z: positive projected area).
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

using namespace subdiv;

TEST(Models, ReadCleanlyListedAndOrientedOutward) {
  const std::string dir = subdiv::test::source_dir() + "/models";
  std::ifstream readme_in(dir + "/README.md");
  std::stringstream readme;
  readme << readme_in.rdbuf();
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".obj" && ext != ".off") continue;
    const std::string name = entry.path().filename().string(), path = entry.path().string();
    ++n;
    EXPECT_NE(readme.str().find(name), std::string::npos) << name << " missing from models/README.md";
    ReadOptions o;
    o.warn = [&](const std::string& w) { ADD_FAILURE() << w; };
    Mesh m = read_mesh(path, o);
    const PolyMesh& pm = m.poly;
    bool closed = true;
    for (auto v : pm.vertices()) {
      EXPECT_TRUE(pm.is_manifold(v)) << name;
      EXPECT_FALSE(pm.is_isolated(v)) << name;
      closed = closed && !pm.is_boundary(v);
    }
    double volume = 0;  // divergence theorem over a fan triangulation of each face
    for (auto f : pm.faces()) {
      std::vector<Vec3> q;
      for (auto v : pm.fv_ccw_range(f)) q.push_back(pm.point(v));
      double area_z = 0;  // shoelace in the xy plane
      for (size_t i = 0; i < q.size(); ++i) {
        const Vec3 &a = q[i], &b = q[(i + 1) % q.size()];
        area_z += a[0] * b[1] - b[0] * a[1];
      }
      for (size_t i = 1; i + 1 < q.size(); ++i) volume += OpenMesh::dot(q[0], OpenMesh::cross(q[i], q[i + 1])) / 6;
      if (!closed) {
        EXPECT_GT(area_z, 0) << name << " face " << f.idx();
      }
    }
    if (closed) {
      EXPECT_GT(volume, 0) << name;
    }
  }
  EXPECT_GE(n, 12);
}
