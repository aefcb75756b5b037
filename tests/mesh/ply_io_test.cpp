// PLY writing (ASCII and binary, scalars and colours), read back by a minimal PLY reader
// written here from the format description, independent of the writer.
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace subdiv;
using subdiv::test::model;

namespace {

struct PlyProperty {
  std::string type, name, count_type;  // count_type set for lists
};
struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> props;
};
struct PlyData {
  std::string format;
  std::vector<PlyElement> elements;
  std::vector<std::vector<std::vector<double>>> rows;  // element -> row -> values (lists flattened)
};

double read_binary(std::istream& in, const std::string& type) {
  auto get = [&](auto v) {
    in.read(reinterpret_cast<char*>(&v), sizeof v);
    return static_cast<double>(v);
  };
  if (type == "double") return get(double{});
  if (type == "float") return get(float{});
  if (type == "int") return get(std::int32_t{});
  if (type == "uchar") return get(std::uint8_t{});
  ADD_FAILURE() << "type " << type;
  return 0;
}

PlyData read_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  PlyData d;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ply");
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "format")
      ls >> d.format;
    else if (key == "element") {
      d.elements.emplace_back();
      ls >> d.elements.back().name >> d.elements.back().count;
    } else if (key == "property") {
      PlyProperty p;
      ls >> p.type;
      if (p.type == "list") ls >> p.count_type >> p.type;
      ls >> p.name;
      d.elements.back().props.push_back(p);
    }
  }
  const bool binary = d.format != "ascii";
  EXPECT_TRUE(!binary || d.format == "binary_little_endian");
  for (const auto& e : d.elements) {
    d.rows.emplace_back();
    for (size_t i = 0; i < e.count; ++i) {
      std::vector<double> row;
      std::istringstream ls;
      if (!binary) {
        std::getline(in, line);
        ls.str(line);
      }
      for (const auto& p : e.props) {
        size_t n = 1;
        if (!p.count_type.empty()) {
          double c = binary ? read_binary(in, p.count_type) : (ls >> n, double(n));
          n = static_cast<size_t>(c);
          row.push_back(c);
        }
        for (size_t k = 0; k < n; ++k) {
          double v = 0;
          if (binary) {
            v = read_binary(in, p.type);
          } else if (p.type == "float") {  // parse as the declared type, as a PLY reader does
            float x = 0;
            ls >> x;
            v = x;
          } else {
            ls >> v;
          }
          row.push_back(v);
        }
      }
      d.rows.back().push_back(row);
    }
  }
  EXPECT_TRUE(static_cast<bool>(in)) << path;
  in.peek();
  EXPECT_TRUE(in.eof()) << "bytes after the last element in " << path;
  return d;
}

}  // namespace

class PlyWrite : public ::testing::TestWithParam<bool> {};

TEST_P(PlyWrite, PositionsScalarsColoursAndFacesReadBack) {
  const bool binary = GetParam();
  Polygons p = read_polygons(model("ngons.obj"));  // triangles, pentagons, a hexagon
  const size_t nv = p.points.size();
  WriteOptions o;
  o.binary = binary;
  PlyScalar k{"K", {}, true}, h{"H", {}, false};
  for (size_t v = 0; v < nv; ++v) {
    k.values.push_back(0.1 * v + 1.0 / 3.0);
    h.values.push_back(-1e-7 * v + 2.0 / 3.0);
    o.vertex_colors.push_back({static_cast<std::uint8_t>(v), static_cast<std::uint8_t>(255 - v), 7});
  }
  o.vertex_scalars = {k, h};
  std::string path = (std::filesystem::temp_directory_path() /
                      ("subdiv_ply_" + std::to_string(::getpid()) + (binary ? "_b" : "_a") + ".ply"))
                         .string();
  write_polygons(p, path, o);
  PlyData d = read_ply(path);
  std::filesystem::remove(path);
  EXPECT_EQ(d.format, binary ? "binary_little_endian" : "ascii");
  ASSERT_EQ(d.elements.size(), 2u);
  ASSERT_EQ(d.elements[0].name, "vertex");
  std::vector<std::string> names;
  for (auto& pr : d.elements[0].props) names.push_back(pr.type + " " + pr.name);
  EXPECT_EQ(names, (std::vector<std::string>{"double x", "double y", "double z", "float K", "double H", "uchar red",
                                             "uchar green", "uchar blue"}));
  ASSERT_EQ(d.rows[0].size(), nv);
  for (size_t v = 0; v < nv; ++v) {
    const auto& r = d.rows[0][v];
    ASSERT_EQ(r.size(), 8u);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(r[i], p.points[v][i]);
    EXPECT_EQ(r[3], static_cast<double>(static_cast<float>(k.values[v])));
    EXPECT_EQ(r[4], h.values[v]);
    EXPECT_EQ(r[5], static_cast<double>(v));
    EXPECT_EQ(r[6], static_cast<double>(255 - v));
    EXPECT_EQ(r[7], 7.0);
  }
  ASSERT_EQ(d.elements[1].name, "face");
  EXPECT_EQ(d.elements[1].props[0].count_type, "uchar");
  ASSERT_EQ(d.rows[1].size(), p.n_faces());
  for (size_t f = 0; f < p.n_faces(); ++f) {
    const auto& r = d.rows[1][f];
    ASSERT_EQ(r[0], p.face_size(f));
    for (int i = 0; i < p.face_size(f); ++i) EXPECT_EQ(r[1 + i], p.face_vertices[p.face_offsets[f] + i]);
  }
}

INSTANTIATE_TEST_SUITE_P(AsciiAndBinary, PlyWrite, ::testing::Bool());

TEST(PlyWriteErrors, MismatchedScalarsAreRejectedWithoutAFile) {
  Polygons p = read_polygons(model("cube.obj"));
  WriteOptions o;
  o.vertex_scalars = {{"K", {1.0, 2.0}, true}};
  std::string path =
      (std::filesystem::temp_directory_path() / ("subdiv_ply_bad_" + std::to_string(::getpid()) + ".ply")).string();
  EXPECT_THROW(write_polygons(p, path, o), MeshError);
  EXPECT_FALSE(std::filesystem::exists(path));
  o.vertex_scalars = {{"has space", std::vector<double>(8, 0.0), true}};
  EXPECT_THROW(write_polygons(p, path, o), MeshError);
  EXPECT_FALSE(std::filesystem::exists(path));
  // No temporary left behind either.
  for (auto& e : std::filesystem::directory_iterator(std::filesystem::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().find(".subdiv_ply_bad_"), std::string::npos) << e.path();
}
