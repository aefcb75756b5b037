// OBJ reading (all face forms, negative indices, ignored elements, OpenSubdiv tags) and
// OBJ round trips that keep the tags.
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>
#include <unistd.h>

using namespace subdiv;
using subdiv::test::model;
using subdiv::test::shared_dir;

namespace {

std::vector<std::string> warnings;
ReadOptions collecting() {
  ReadOptions o;
  warnings.clear();
  o.warn = [](const std::string& w) { warnings.push_back(w); };
  return o;
}

Polygons parse(const std::string& text) {
  std::istringstream in(text);
  return read_obj_polygons(in, "mem.obj", collecting());
}

std::vector<int> face(const Polygons& p, size_t f) {
  return {p.face_vertices.begin() + p.face_offsets[f], p.face_vertices.begin() + p.face_offsets[f + 1]};
}

double sharpness(const Mesh& m, int a, int b) {
  auto h = m.poly.find_halfedge(PolyMesh::VertexHandle(a), PolyMesh::VertexHandle(b));
  EXPECT_TRUE(h.is_valid()) << a << "-" << b;
  return h.is_valid() ? m.edge_sharpness[m.poly.edge_handle(h).idx()] : -1;
}

const char* kSquare = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n";

}  // namespace

TEST(ObjRead, AllFaceForms) {
  Polygons p = parse(std::string(kSquare) +
                     "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                     "f 1 2 3 4\nf 2/2 5/1 6/3 3/4\nf 1//1 2//1 4//1\nf 3/3/1 6/2/1 4/1/1\n");
  ASSERT_EQ(p.n_faces(), 4u);
  EXPECT_EQ(face(p, 0), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(face(p, 1), (std::vector<int>{1, 4, 5, 2}));
  EXPECT_EQ(face(p, 2), (std::vector<int>{0, 1, 3}));
  EXPECT_EQ(face(p, 3), (std::vector<int>{2, 5, 3}));
  EXPECT_EQ(p.lines.faces, (std::vector<int>{12, 13, 14, 15}));
  // Faces disagree on having texture coordinates and normals: both are dropped, with a warning each.
  EXPECT_TRUE(p.data.fvar.empty());
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("texture coordinates dropped"), std::string::npos) << warnings[0];
}

TEST(ObjRead, NegativeIndicesAreRelativeToVerticesSoFar) {
  Polygons p = parse("v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nf -3/1 -2/-1 -1/-2\nv 0 1 0\nvt 0.5 1\n"
                     "f -4/-1 -2/-2 -1/1\n");
  ASSERT_EQ(p.n_faces(), 2u);
  EXPECT_EQ(face(p, 0), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(face(p, 1), (std::vector<int>{0, 2, 3}));
  ASSERT_EQ(p.data.fvar.size(), 1u);
  EXPECT_EQ(p.data.fvar[0].corners, (std::vector<int>{0, 1, 0, 2, 1, 0}));
}

TEST(ObjRead, NgonsCoordinatesCommentsAndIgnoredElements) {
  Polygons p = parse(
      "# a comment\nmtllib x.mtl\no thing\ng group\ns 1\nusemtl red\n"
      "v 0.5 -1.25e-3 +3   # trailing comment\nv 1 0 0 1.0\nv 1 1 0\nv 0 1 0\nv -1 0.5 0\n\n"
      "f 1 2 3 4 5\nl 1 2\nfoo bar\n");
  ASSERT_EQ(p.points.size(), 5u);
  EXPECT_EQ(p.points[0][0], 0.5);
  EXPECT_EQ(p.points[0][1], -1.25e-3);
  EXPECT_EQ(p.points[0][2], 3.0);
  ASSERT_EQ(p.n_faces(), 1u);
  EXPECT_EQ(p.face_size(0), 5);
  ASSERT_EQ(warnings.size(), 2u);  // `l` ignored, unknown keyword `foo`
  EXPECT_NE(warnings[0].find("mem.obj:14:"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("mem.obj:15: unknown OBJ keyword 'foo'"), std::string::npos) << warnings[1];
}

TEST(ObjRead, CreaseTagsSharedAndPerEdgeSharpness) {
  Polygons p = parse(std::string(kSquare) +
                     "f 1 2 3 4\nf 2 5 6 3\n"
                     "t crease 4/1/0 0 1 1 2 2.5\nt crease 4/2/0 4 5 5 2 1.0 10.0\n");
  ASSERT_EQ(p.creases.size(), 4u);
  EXPECT_EQ(p.creases[0].first, (std::array<int, 2>{0, 1}));
  EXPECT_EQ(p.creases[0].second, 2.5);
  EXPECT_EQ(p.creases[1].second, 2.5);
  EXPECT_EQ(p.creases[2].first, (std::array<int, 2>{4, 5}));
  EXPECT_EQ(p.creases[2].second, 1.0);
  EXPECT_EQ(p.creases[3].second, 10.0);
  EXPECT_EQ(p.lines.creases, (std::vector<int>{9, 9, 10, 10}));
  Mesh m = build_mesh(p, "mem.obj");
  EXPECT_EQ(sharpness(m, 0, 1), 2.5);
  EXPECT_EQ(sharpness(m, 2, 1), 2.5);  // either direction names the edge
  EXPECT_EQ(sharpness(m, 4, 5), 1.0);
  EXPECT_EQ(sharpness(m, 5, 2), 10.0);
  EXPECT_EQ(sharpness(m, 3, 0), 0.0);
  int creased = 0;
  for (double s : m.edge_sharpness) creased += s > 0;
  EXPECT_EQ(creased, 4);
}

TEST(ObjRead, CornerHoleAndOptionTags) {
  Polygons p = parse(std::string(kSquare) +
                     "t hole 1/0/0 1\nf 1 2 3 4\nf 2 5 6 3\n"
                     "t corner 2/1/0 0 5 3.0\nt corner 1/1/0 4 10\n"
                     "t interpolateboundary 1/0/0 1\nt creasemethod 0/0/1 chaikin\nt smoothtriangles 0/0/1 smooth\n");
  ASSERT_EQ(p.corners.size(), 3u);
  EXPECT_EQ(p.corners[1], (std::pair<int, double>{5, 3.0}));
  EXPECT_EQ(p.corners[2], (std::pair<int, double>{4, 10.0}));
  EXPECT_EQ(p.holes, (std::vector<int>{1}));
  EXPECT_EQ(p.boundary, BoundaryInterpolation::EdgeAndCorner);
  EXPECT_TRUE(p.boundary_tag_given);
  EXPECT_EQ(p.crease_method, CreaseMethod::Chaikin);
  EXPECT_EQ(p.triangle_subdivision, TriangleSubdivision::Smooth);
  Mesh m = build_mesh(p, "mem.obj");
  EXPECT_EQ(m.vertex_sharpness, (std::vector<double>{3.0, 0, 0, 0, 10.0, 3.0}));
  EXPECT_EQ(m.face_hole, (std::vector<char>{0, 1}));
  EXPECT_EQ(m.boundary, BoundaryInterpolation::EdgeAndCorner);
  EXPECT_EQ(m.crease_method, CreaseMethod::Chaikin);
  EXPECT_EQ(m.triangle_subdivision, TriangleSubdivision::Smooth);
}

TEST(ObjRead, BoundaryDefaultsToEdgeOnlyAndModesParse) {
  for (int mode = 0; mode <= 2; ++mode) {
    Polygons p = parse(std::string(kSquare) + "f 1 2 3 4\nt interpolateboundary 1/0/0 " + std::to_string(mode) + "\n");
    EXPECT_EQ(static_cast<int>(p.boundary), mode);
  }
  Polygons p = parse(std::string(kSquare) + "f 1 2 3 4\nt creasemethod 0/0/1 normal\n");
  EXPECT_EQ(p.boundary, BoundaryInterpolation::EdgeOnly);
  EXPECT_FALSE(p.boundary_tag_given);
  EXPECT_EQ(p.crease_method, CreaseMethod::Uniform);
}

TEST(ObjRead, UnknownAndHierarchicalEditTagsWarn) {
  Polygons p = parse(std::string(kSquare) +
                     "f 1 2 3 4\nt fancytag 1/0/0 3\n"
                     "t vertexedit 4/2/3 1 2 3 4 0.5 0.5 add P value\nt vertexedit 0/0/0\n");
  EXPECT_EQ(p.n_faces(), 1u);
  ASSERT_EQ(warnings.size(), 2u);  // one per tag name
  EXPECT_NE(warnings[0].find("mem.obj:8: unknown tag 'fancytag'"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("mem.obj:9: hierarchical edit tag 'vertexedit' is ignored"), std::string::npos)
      << warnings[1];
}

TEST(ObjRead, IsolatedVerticesAreKept) {
  Mesh m = build_mesh(parse("v 0 0 0\nv 1 0 0\nv 9 9 9\nv 1 1 0\nf 1 2 4\n"), "mem.obj");
  EXPECT_EQ(m.n_vertices(), 4u);
  EXPECT_TRUE(m.poly.is_isolated(PolyMesh::VertexHandle(2)));
  EXPECT_EQ(m.poly.point(PolyMesh::VertexHandle(2)), Vec3(9, 9, 9));
}

TEST(ObjRoundTrip, KeepsPointsFacesAndTags) {
  Mesh a = read_mesh(model("creased_cube.obj"));
  ASSERT_TRUE(a.has_tags());
  auto tmp = std::filesystem::temp_directory_path() / ("subdiv_obj_rt_" + std::to_string(::getpid()) + ".obj");
  write_mesh(a, tmp.string());
  Mesh b = read_mesh(tmp.string());
  std::filesystem::remove(tmp);
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (auto v : a.poly.vertices()) EXPECT_EQ(a.poly.point(v), b.poly.point(v));  // shortest round-trip text
  Polygons pa = to_polygons(a), pb = to_polygons(b);
  EXPECT_EQ(pa.face_vertices, pb.face_vertices);
  EXPECT_EQ(a.vertex_sharpness, b.vertex_sharpness);
  int n_sharp = 0;
  for (auto e : a.poly.edges()) {
    auto h = a.poly.halfedge_handle(e, 0);
    int u = a.poly.from_vertex_handle(h).idx(), v = a.poly.to_vertex_handle(h).idx();
    EXPECT_EQ(a.edge_sharpness[e.idx()], sharpness(b, u, v)) << u << "-" << v;
    n_sharp += a.edge_sharpness[e.idx()] > 0;
  }
  EXPECT_EQ(n_sharp, 5);
}

TEST(ObjRoundTrip, SharedShapesWithTagsSurvive) {
  SUBDIV_REQUIRE_SHARED();
  for (const char* name : {"catmark_cube_creases1.obj", "catmark_hole_test3.obj", "catmark_chaikin1.obj",
                           "catmark_edgenone.obj", "catmark_smoothtris1.obj"}) {
    Mesh a = read_mesh(shared_dir() + "/models/opensubdiv/" + name, collecting());
    auto tmp = std::filesystem::temp_directory_path() / ("subdiv_obj_rt_" + std::to_string(::getpid()) + ".obj");
    write_mesh(a, tmp.string());
    Mesh b = read_mesh(tmp.string());
    std::filesystem::remove(tmp);
    EXPECT_EQ(a.edge_sharpness, b.edge_sharpness) << name;
    EXPECT_EQ(a.vertex_sharpness, b.vertex_sharpness) << name;
    EXPECT_EQ(a.face_hole, b.face_hole) << name;
    EXPECT_EQ(a.boundary, b.boundary) << name;
    EXPECT_EQ(a.crease_method, b.crease_method) << name;
    EXPECT_EQ(a.triangle_subdivision, b.triangle_subdivision) << name;
    EXPECT_TRUE(a.has_tags()) << name;
  }
}

TEST(ObjRead, ByteOrderMarkAndWindowsLineEnds) {
  Polygons p = parse("\xEF\xBB\xBFv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n");
  EXPECT_EQ(p.points.size(), 3u);
  EXPECT_EQ(p.n_faces(), 1u);
  EXPECT_TRUE(warnings.empty());
}
