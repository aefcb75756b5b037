// PLY reading: what write_ply() writes (ASCII and binary, per-vertex scalars with NaN, colours)
// reads back bit for bit; files from elsewhere (big-endian, other element and property types,
// face lists of other types) read as their bytes say; malformed files fail naming file and line
// (header, ASCII body) or element and index (binary body).
#include "mesh/mesh_io.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>
#include <vector>

using namespace subdiv;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / ("subdiv_ply_read_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

// The message of read_polygons(path), or "" when it reads.
std::string read_error(const fs::path& p) {
  try {
    read_polygons(p.string());
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

template <class T>
std::string big_endian(T v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  std::string s(b, sizeof v);
  const std::uint16_t one = 1;
  char first;
  std::memcpy(&first, &one, 1);
  if (first == 1) std::reverse(s.begin(), s.end());
  return s;
}

}  // namespace

TEST(PlyRead, WhatWeWriteReadsBackBitForBit) {
  const fs::path dir = temp_dir();
  int files = 0;
  for (const auto& entry : fs::directory_iterator(subdiv::test::model(""))) {
    if (entry.path().extension() != ".obj") continue;
    const Polygons src = to_polygons(read_mesh(entry.path().string()));
    WriteOptions wo;
    std::vector<double> scalar(src.points.size());
    for (size_t v = 0; v < scalar.size(); ++v) scalar[v] = v % 7 == 3 ? std::nan("") : 0.1 * double(v) - 1.0;
    wo.vertex_scalars.push_back({"K", scalar, false});
    wo.vertex_scalars.push_back({"H", scalar, true});
    wo.vertex_colors.assign(src.points.size(), {10, 200, 30});
    for (bool binary : {false, true}) {
      wo.binary = binary;
      const fs::path out = dir / (entry.path().stem().string() + (binary ? "_b.ply" : "_a.ply"));
      write_polygons(src, out.string(), wo);
      const Polygons back = read_polygons(out.string());
      ASSERT_EQ(back.points.size(), src.points.size()) << out;
      for (size_t v = 0; v < src.points.size(); ++v)
        for (int c = 0; c < 3; ++c) ASSERT_EQ(back.points[v][c], src.points[v][c]) << out << " vertex " << v;
      // Hole faces are not written to PLY: the others, in order.
      std::vector<char> hole(src.n_faces(), 0);
      for (int f : src.holes) hole[f] = 1;
      size_t g = 0;
      for (size_t f = 0; f < src.n_faces(); ++f) {
        if (hole[f]) continue;
        ASSERT_LT(g, back.n_faces()) << out;
        ASSERT_EQ(back.face_size(g), src.face_size(f)) << out << " face " << f;
        for (int k = 0; k < src.face_size(f); ++k)
          ASSERT_EQ(back.face_vertices[back.face_offsets[g] + k], src.face_vertices[src.face_offsets[f] + k]);
        ++g;
      }
      EXPECT_EQ(g, back.n_faces()) << out;
      EXPECT_TRUE(back.creases.empty() && back.corners.empty() && back.holes.empty());
      ++files;
    }
  }
  EXPECT_GE(files, 10);
  fs::remove_all(dir);
}

// A big-endian file from elsewhere: a comment, the face element first, ushort list counts with
// uint indices, float coordinates among normals and a uchar colour, an edge element read past.
TEST(PlyRead, BigEndianWithOtherElementsAndTypes) {
  const fs::path dir = temp_dir(), p = dir / "tet.ply";
  std::string s =
      "ply\r\nformat binary_big_endian 1.0\ncomment made by hand\nelement face 2\n"
      "property list ushort uint vertex_indices\nproperty uchar flags\n"
      "element vertex 4\nproperty float nx\nproperty float x\nproperty double y\nproperty short z\n"
      "property uchar red\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (const std::vector<std::uint32_t>& f : {std::vector<std::uint32_t>{0, 1, 2}, {0, 2, 3, 1}}) {
    s += big_endian(static_cast<std::uint16_t>(f.size()));
    for (std::uint32_t i : f) s += big_endian(i);
    s += big_endian(static_cast<std::uint8_t>(7));
  }
  const float xs[4] = {0.5f, 1.25f, -2.0f, 3.0f};
  const double ys[4] = {0.1, -0.2, 1e-7, 4.0};
  const std::int16_t zs[4] = {-3, 0, 5, 32767};
  for (int v = 0; v < 4; ++v)
    s += big_endian(1.0f) + big_endian(xs[v]) + big_endian(ys[v]) + big_endian(zs[v]) +
         big_endian(static_cast<std::uint8_t>(255));
  s += big_endian(std::int32_t{0}) + big_endian(std::int32_t{1});
  write_bytes(p, s);
  const Polygons m = read_polygons(p.string());
  ASSERT_EQ(m.points.size(), 4u);
  for (int v = 0; v < 4; ++v) {
    EXPECT_EQ(m.points[v][0], double(xs[v]));
    EXPECT_EQ(m.points[v][1], ys[v]);
    EXPECT_EQ(m.points[v][2], double(zs[v]));
  }
  ASSERT_EQ(m.n_faces(), 2u);
  EXPECT_EQ(m.face_size(0), 3);
  EXPECT_EQ(m.face_size(1), 4);
  EXPECT_EQ(m.face_vertices, (std::vector<int>{0, 1, 2, 0, 2, 3, 1}));
  // The same file cut anywhere in the body fails naming the element.
  const size_t header = s.find("end_header\n") + 11;
  for (size_t cut : {header + 1, header + 20, s.size() - 1}) {
    write_bytes(p, s.substr(0, cut));
    const std::string e = read_error(p);
    EXPECT_NE(e.find("the file ends inside"), std::string::npos) << cut << ": " << e;
  }
  write_bytes(p, s + "x");
  EXPECT_NE(read_error(p).find("bytes after the last element"), std::string::npos);
  fs::remove_all(dir);
}

TEST(PlyRead, MalformedFilesFailNamingFileAndLine) {
  const fs::path dir = temp_dir(), p = dir / "bad.ply";
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  write_bytes(p, head + body);
  ASSERT_EQ(read_error(p), "");
  const std::string name = p.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", name + ": empty file"},
      {"plx\n", name + ":1: not a PLY file"},
      {"ply\nformat ascii 2.0\nend_header\n", name + ":2: expected 'format"},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n", name + ":3: property before any element"},
      {"ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", name + ":3: element count '-1' is not a count"},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty complex x\nend_header\n",
       name + ":4: unknown property type 'complex'"},
      {"ply\nformat ascii 1.0\nelement vertex 1\n", name + ":3: the file ends inside the PLY header"},
      {"ply\nformat ascii 1.0\nbanana\nend_header\n", name + ":3: unknown header keyword 'banana'"},
      {"ply\nelement vertex 0\nend_header\n", name + ":3: no 'format' line"},
      {head.substr(0, head.find("property float z")) + head.substr(head.find("element face")) + body,
       name + ":3: the vertex element has no x, y and z properties"},
      {head + "0 0 0\n1 0 0\n0 1\n3 0 1 2\n", name + ":12: fewer values than the header's properties of vertex"},
      {head + "0 0 0\n1 0 0\n0 1 0 5\n3 0 1 2\n", name + ":12: more values than the header's properties of vertex"},
      {head + "0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n", name + ":12: vertex coordinate"},
      {head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", name + ":13: face vertex index 3 is out of range"},
      {head + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", name + ":13: face needs at least 3 vertices"},
      {head + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", name + ":13: '1.5' is not an integer"},
      {head + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n9 9 9\n", name + ":14: data after the last element"},
      {head + "0 0 0\n1 0 0\n", name + ":11: the file ends before vertex 2"},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n",
       name + ":9: the header declares more elements than the file"},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
       name + ":7: no faces"},
  };
  for (const auto& [text, expect] : cases) {
    write_bytes(p, text);
    const std::string e = read_error(p);
    EXPECT_EQ(e.substr(0, expect.size()), expect) << "got: " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;  // one line
  }
  fs::remove_all(dir);
}
