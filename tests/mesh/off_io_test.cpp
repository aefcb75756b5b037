// OFF reading (header variants, comments, tabs, colours) checked against an independent
// token-by-token reading of the file, and OFF writing read back.
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace subdiv;
using subdiv::test::model;
using subdiv::test::shared_dir;

namespace {

Polygons parse(const std::string& text) {
  std::istringstream in(text);
  ReadOptions o;
  o.warn = [](const std::string& w) { ADD_FAILURE() << "unexpected warning " << w; };
  return read_off_polygons(in, "mem.off", o);
}

// Brute-force reading of a comment-free OFF file whose faces carry `extra` numbers each
// (a colour): whitespace-separated tokens, in order.
Polygons tokens_off(const std::string& path, int face_extra) {
  std::ifstream in(path);
  std::string header;
  in >> header;
  size_t nv, nf, ne;
  in >> nv >> nf >> ne;
  Polygons p;
  for (size_t i = 0; i < nv; ++i) {
    std::array<double, 3> q;
    in >> q[0] >> q[1] >> q[2];
    p.points.push_back(q);
  }
  for (size_t f = 0; f < nf; ++f) {
    int n;
    in >> n;
    std::vector<int> vs(n);
    for (int& v : vs) in >> v;
    for (int k = 0; k < face_extra; ++k) {
      double x;
      in >> x;
    }
    p.add_face(vs.data(), n);
  }
  EXPECT_TRUE(static_cast<bool>(in)) << path;
  return p;
}

void expect_same(const Polygons& a, const Polygons& b, const std::string& what) {
  EXPECT_EQ(a.points, b.points) << what;
  EXPECT_EQ(a.face_offsets, b.face_offsets) << what;
  EXPECT_EQ(a.face_vertices, b.face_vertices) << what;
}

std::string temp_path(const std::string& ext) {
  return (std::filesystem::temp_directory_path() / ("subdiv_off_" + std::to_string(::getpid()) + ext)).string();
}

}  // namespace

TEST(OffRead, HeaderVariantsCommentsTabsAndColours) {
  const std::string body = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n";
  Polygons plain = parse("OFF\n4 1 0\n" + body + "4 0 1 2 3\n");
  ASSERT_EQ(plain.points.size(), 4u);
  ASSERT_EQ(plain.n_faces(), 1u);
  EXPECT_EQ(plain.lines.faces, (std::vector<int>{7}));
  expect_same(parse("OFF 4 1 0\n" + body + "4 0 1 2 3\n"), plain, "counts on the header line");
  expect_same(parse("# leading comment\n\nOFF # kind\n# counts next\n4\t1\t0\n\t0\t0 0\n1 0\t0 # c\n\n1 1 0\n0 1 0\n"
                    "4\t0 1\t2 3\t1.0 0.5 0.25\n"),
              plain, "comments, blank lines, tabs, face colour");
  expect_same(parse("COFF\n4 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n1 1 0 0 0 1 1\n0 1 0 1 1 1 1\n4 0 1 2 3 255 0 0\n"),
              plain, "COFF with vertex colours");
  expect_same(parse("NOFF\n4 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n1 1 0 0 0 1\n0 1 0 0 0 1\n4 0 1 2 3\n"), plain,
              "NOFF with normals");
  expect_same(parse("CNOFF\n4 1 0\n0 0 0 0 0 1 .1 .2 .3 1\n1 0 0 0 0 1 .1 .2 .3 1\n1 1 0 0 0 1 .1 .2 .3 1\n"
                    "0 1 0 0 0 1 .1 .2 .3 1\n4 0 1 2 3\n"),
              plain, "CNOFF");
}

TEST(OffRead, UnsupportedVariantsFailClearly) {
  EXPECT_THROW(parse("4OFF\n1 1 0\n0 0 0 0\n"), MeshError);
  EXPECT_THROW(parse("OFF BINARY\n"), MeshError);
  try {
    parse("PLY\n4 1 0\n");
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("mem.off:1: not an OFF file", 0), 0u) << e.what();
  }
}

TEST(OffRead, GeomviewCubeWithTabsAndFaceColours) {
  SUBDIV_REQUIRE_SHARED();
  std::string path = shared_dir() + "/models/meshes/geomview_cube.off";
  Polygons p = read_polygons(path);
  expect_same(p, tokens_off(path, 3), path);
  EXPECT_EQ(p.points.size(), 8u);
  EXPECT_EQ(p.n_faces(), 6u);
  Mesh m = build_mesh(p, path);
  EXPECT_EQ(m.n_edges(), 12u);
}

TEST(OffRead, GeomviewMushroomAndSpotAgreeWithReferences) {
  SUBDIV_REQUIRE_SHARED();
  std::string mush = shared_dir() + "/models/meshes/geomview_mushroom.off";
  Polygons p = read_polygons(mush);
  expect_same(p, tokens_off(mush, 3), mush);
  Mesh m = build_mesh(p, mush);
  EXPECT_EQ(static_cast<int>(m.n_vertices() - m.n_edges() + m.n_faces()), 2);  // NOTICE.md: closed genus 0
  // The OFF copy of Spot holds the same polygons as the OBJ original.
  Polygons off = read_polygons(shared_dir() + "/models/meshes/spot_control_mesh.off");
  Polygons obj = read_polygons(shared_dir() + "/models/meshes/spot_control_mesh.obj");
  expect_same(off, obj, "spot off vs obj");
}

TEST(OffWrite, RoundTripAndHoleFacesSkipped) {
  Mesh a = read_mesh(model("genus2.obj"));
  std::string path = temp_path(".off");
  write_mesh(a, path);
  Polygons b = read_polygons(path);
  expect_same(to_polygons(a), b, "genus2 via OFF");
  a.face_hole[3] = 1;
  write_mesh(a, path);
  Polygons c = read_polygons(path);
  EXPECT_EQ(c.n_faces(), a.n_faces() - 1);
  EXPECT_EQ(c.points.size(), a.n_vertices());
  WriteOptions keep;
  keep.skip_holes = false;
  write_mesh(a, path, keep);
  EXPECT_EQ(read_polygons(path).n_faces(), a.n_faces());
  std::filesystem::remove(path);
}

TEST(OffRead, ModelsOffFilesMatchTheirObjTwins) {
  expect_same(read_polygons(model("cube.off")), read_polygons(model("cube.obj")), "cube");
  Mesh oct = read_mesh(model("octahedron.off"));
  EXPECT_EQ(oct.n_vertices(), 6u);
  EXPECT_EQ(oct.n_edges(), 12u);
  EXPECT_EQ(oct.n_faces(), 8u);
}
