// Our uniform refinement against OpenSubdiv Far: same counts, same face-vertex lists and
// hole flags, positions within 1e-12 of the bounding-box diagonal, for K = 1..4.
#include "osd_oracle.h"

#include <iostream>

namespace subdiv::test {
namespace {

void check_levels(const Mesh& mesh, const std::string& label, int max_level = 4) {
  for (int K = 1; K <= max_level; ++K) {
    FarComparison c = expect_matches_far(mesh, K, label + " level " + std::to_string(K));
    if (K == max_level)
      std::cout << "  " << label << ": level " << K << " " << c.vertices << " vertices, " << c.faces << " faces ("
                << c.holes << " holes), max error " << c.max_error << " x diagonal\n";
  }
}

TEST(RefineOsd, ProgrammaticMeshes) {
  check_levels(cube_mesh(), "cube");
  check_levels(ngon_mesh(), "ngon prism");
  check_levels(grid_mesh(3, 2), "grid 3x2 (edge-only boundary)");
  Mesh corner = grid_mesh(3, 3);
  corner.boundary = BoundaryInterpolation::EdgeAndCorner;
  check_levels(corner, "grid 3x3 edge-and-corner");
  Mesh none = grid_mesh(4, 4);
  none.boundary = BoundaryInterpolation::None;
  check_levels(none, "grid 4x4 boundary none");
  Mesh tri = ngon_mesh();
  tri.triangle_subdivision = TriangleSubdivision::Smooth;
  check_levels(tri, "ngon prism smooth triangles");
}

TEST(RefineOsd, CreasesCornersHoles) {
  for (CreaseMethod method : {CreaseMethod::Uniform, CreaseMethod::Chaikin}) {
    const std::string name = method == CreaseMethod::Uniform ? "uniform" : "chaikin";
    Mesh m = cube_mesh();
    m.crease_method = method;
    set_crease(m, 0, 1, 0.5);  // fractional, decays in the first level
    set_crease(m, 1, 2, 2.3);  // semi-sharp over three levels
    set_crease(m, 2, 3, 1.7);
    set_crease(m, 4, 5, kInfiniteSharpness);
    set_crease(m, 5, 6, kInfiniteSharpness);  // crease vertex 5 between two infinite edges
    set_crease(m, 6, 7, 3.0);
    m.vertex_sharpness[7] = 1.5;  // semi-sharp corner
    m.vertex_sharpness[3] = kInfiniteSharpness;
    check_levels(m, "cube creases " + name);
    Mesh d = cube_mesh();  // a dart: one sharp edge at an interior vertex
    d.crease_method = method;
    set_crease(d, 0, 1, kInfiniteSharpness);
    check_levels(d, "cube dart " + name);
  }
  // Chaikin with three semi-sharp edges at one vertex (a float sum of three sharpnesses).
  Mesh c3 = cube_mesh();
  c3.crease_method = CreaseMethod::Chaikin;
  set_crease(c3, 0, 1, 1.1);
  set_crease(c3, 0, 3, 2.3);
  set_crease(c3, 0, 4, 0.7);
  set_crease(c3, 6, 2, 3.3);
  set_crease(c3, 6, 5, 0.35);
  set_crease(c3, 6, 7, 1.9);
  check_levels(c3, "cube chaikin three semi-sharp edges");
  Mesh h = grid_mesh(4, 3);
  h.face_hole[5] = 1;
  check_levels(h, "grid with hole");
}

TEST(RefineOsd, SharedOpenSubdivShapes) {
  SUBDIV_REQUIRE_SHARED();
  std::vector<std::string> hedit;
  const auto shapes = shared_shapes(&hedit);
  ASSERT_FALSE(shapes.empty());
  for (const auto& h : hedit)
    std::cout << "  skipped (hierarchical edits, not supported by Far): " << std::filesystem::path(h).filename()
              << "\n";
  int compared = 0, split = 0;
  for (const auto& path : shapes) {
    const std::string name = std::filesystem::path(path).filename().string();
    Mesh mesh;
    try {
      mesh = read_mesh(path, quiet_read(false));
    } catch (const MeshError& e) {
      // Non-manifold input: a one-line error, then the repaired mesh must still match Far.
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
      mesh = read_mesh(path, quiet_read(true));
      ++split;
    }
    check_levels(mesh, name, mesh.n_faces() > 2000 ? 3 : 4);
    ++compared;
  }
  std::cout << "  " << compared << " shapes compared with Far (" << split << " needed --split-nonmanifold), "
            << hedit.size() << " skipped\n";
}

TEST(RefineOsd, SharedRealMeshes) {
  SUBDIV_REQUIRE_SHARED();
  const std::string dir = shared_dir() + "/models/meshes";
  int n = 0;
  for (const char* name : {"spot_control_mesh.obj", "spot_control_mesh.off", "geomview_cube.off",
                           "geomview_mushroom.off", "spot_low_resolution.obj"}) {
    const std::string path = dir + "/" + name;
    if (!std::filesystem::exists(path)) continue;
    Mesh mesh = read_mesh(path, quiet_read(false));
    check_levels(mesh, name, mesh.n_faces() > 1000 ? 3 : 4);  // level 3 of a 1,240-face mesh: 79k faces
    ++n;
  }
  EXPECT_GT(n, 0);
}

TEST(RefineOsd, RepoModels) {
  const std::string dir = source_dir() + "/models";
  int n = 0;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const auto ext = e.path().extension().string();
      if (ext != ".obj" && ext != ".off") continue;
      Mesh mesh = read_mesh(e.path().string(), quiet_read(true));
      check_levels(mesh, e.path().filename().string(), mesh.n_faces() > 2000 ? 3 : 4);
      ++n;
    }
  if (n == 0) GTEST_SKIP() << "models/ holds no meshes yet";
}

// refine_uniform's Polygons: hole faces omitted, points equal to the engine's.
TEST(RefineOsd, PolygonsOutputOmitsHoles) {
  Mesh h = grid_mesh(4, 3);
  h.face_hole[5] = 1;
  h.face_hole[6] = 1;
  const Polygons p = refine_uniform(h, 2);
  auto far = osd_refiner(h, 2);
  int far_visible = 0;
  for (int f = 0; f < far->GetLevel(2).GetNumFaces(); ++f) far_visible += !far->GetLevel(2).IsFaceHole(f);
  EXPECT_EQ(static_cast<int>(p.n_faces()), far_visible);
  EXPECT_EQ(static_cast<int>(p.n_faces()), (12 - 2) * 16);
  EXPECT_EQ(static_cast<int>(p.points.size()), far->GetLevel(2).GetNumVertices());
}

}  // namespace
}  // namespace subdiv::test
