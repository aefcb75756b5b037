// The mesh's own data through the readers and writers (issue 25, requirement 1): OBJ vt / vn
// with every face form, PLY vertex properties by name and per-corner texcoord lists, written
// back bit-identically; broken files name the file and line.
#include "mesh/mesh_io.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace subdiv {
namespace {

std::vector<std::string> warnings;
ReadOptions quiet() {
  ReadOptions o;
  o.warn = [](const std::string& w) { warnings.push_back(w); };
  return o;
}

Polygons parse_obj(const std::string& text) {
  warnings.clear();
  std::istringstream in(text);
  return read_obj_polygons(in, "mem.obj", quiet());
}

std::string error_of(const std::string& text) {
  try {
    parse_obj(text);
  } catch (const MeshError& e) {
    return e.what();
  }
  return "";
}

std::string tmp(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / ("subdiv_mesh_data_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

const char* kTwoQuads =
    "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
    "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 0.75 0\nvt 1 0\nvt 1 1\nvt 0.75 1\n"
    "vn 0 0 1\nvn 0 0.6 0.8\n";

TEST(MeshDataIo, ObjTextureCoordinatesWithASeam) {
  // The two quads share edge 2-5 in positions but not in texture space: a seam.
  Polygons p = parse_obj(std::string(kTwoQuads) + "f 1/1/1 2/2/1 5/3/2 4/4/2\nf 2/5/1 3/6/1 6/7/2 5/8/2\n");
  ASSERT_EQ(p.data.fvar.size(), 2u);
  const FaceVarying& uv = *p.data.channel("uv");
  EXPECT_EQ(uv.dim, 2);
  EXPECT_EQ(uv.n_values(), 8);
  EXPECT_EQ(uv.corners, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(uv.values[2 * 4], 0.75);
  const FaceVarying& n = *p.data.channel("normal");
  EXPECT_EQ(n.dim, 3);
  EXPECT_EQ(n.corners, (std::vector<int>{0, 0, 1, 1, 0, 0, 1, 1}));
  EXPECT_EQ(n.values[4], 0.6);
  EXPECT_TRUE(warnings.empty());
}

TEST(MeshDataIo, ObjFaceFormsAndNegativeIndices) {
  Polygons a = parse_obj(std::string(kTwoQuads) + "f 1/1 2/2 5/3 4/4\nf 2/-4 3/-3 6/-2 5/-1\n");
  ASSERT_EQ(a.data.fvar.size(), 1u);
  EXPECT_EQ(a.data.fvar[0].corners, (std::vector<int>{0, 1, 2, 3, 4, 5, 6, 7}));
  Polygons b = parse_obj(std::string(kTwoQuads) + "f 1//1 2//1 5//-1 4//2\nf -5//1 -4//1 -1//2 -2//2\n");
  ASSERT_EQ(b.data.fvar.size(), 1u);
  EXPECT_EQ(b.data.fvar[0].name, "normal");
  EXPECT_EQ(b.face_vertices, (std::vector<int>{0, 1, 4, 3, 1, 2, 5, 4}));
  EXPECT_EQ(b.data.fvar[0].corners, (std::vector<int>{0, 0, 1, 1, 0, 0, 1, 1}));
  // 3-component texture coordinates keep their third component.
  Polygons c = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0 0.5\nvt 1 0\nvt 0 1 0.25\nf 1/1 2/2 3/3\n");
  EXPECT_EQ(c.data.fvar[0].dim, 3);
  EXPECT_EQ(c.data.fvar[0].values, (std::vector<double>{0, 0, 0.5, 1, 0, 0, 0, 1, 0.25}));
}

TEST(MeshDataIo, ObjBrokenTextureCoordinatesNameTheLine) {
  const std::string head = kTwoQuads;  // 16 lines
  EXPECT_NE(error_of(head + "f 1/1 2/2 5 4/4\n").find("mem.obj:17: face mixes corners with and without texture"),
            std::string::npos);
  EXPECT_NE(error_of(head + "f 1/1/1 2/2 5/3/1 4/4/1\n").find("mem.obj:17: face mixes corners with and without normals"),
            std::string::npos);
  EXPECT_NE(error_of(head + "f 1/1 2/2 5/3 4/4\nf 2/5 3/6 6/9 5/8\n").find("mem.obj:18: texture coordinate index 9 is out of range (8 defined)"),
            std::string::npos);
  EXPECT_NE(error_of(head + "f 1/1 2/2 5/3 4/-9\n").find("mem.obj:17: texture coordinate index -9 refers before the first texture coordinate"),
            std::string::npos);
  EXPECT_NE(error_of(head + "f 1//1 2//1 5//3 4//1\n").find("mem.obj:17: normal index 3 is out of range"), std::string::npos);
  EXPECT_NE(error_of(head + "f 1/0 2/2 5/3 4/4\n").find("mem.obj:17: texture coordinate index 0"), std::string::npos);
  EXPECT_NE(error_of("vt 0 nan\n" + head).find("mem.obj:1:"), std::string::npos);
  EXPECT_NE(error_of(head + "vn 0 inf 1\n").find("mem.obj:17:"), std::string::npos);
  EXPECT_NE(error_of(head + "vn 0 1\n").find("mem.obj:17: normal needs 3 values"), std::string::npos);
  EXPECT_NE(error_of(head + "vt\n").find("mem.obj:17: texture coordinate needs 1 to 3 values"), std::string::npos);
  EXPECT_NE(error_of(head + "f 1/1/1/1 2/2 5/3 4/4\n").find("mem.obj:17:"), std::string::npos);
  EXPECT_NE(error_of(head + "t facevaryinginterpolateboundary 1/0/0 6\nf 1 2 5 4\n").find("mem.obj:17:"), std::string::npos);
}

TEST(MeshDataIo, ObjRoundTripIsBitIdentical) {
  const std::string in = tmp("seam.obj");
  write_text(in, std::string(kTwoQuads) + "vt 0.1234567890123456789 3e-300\n" +
                     "f 1/1/1 2/2/1 5/3/2 4/4/2\nf 2/5/1 3/6/1 6/9/2 5/8/2\nt facevaryinginterpolateboundary 1/0/0 3\n");
  const Mesh m = read_mesh(in, quiet());
  EXPECT_EQ(m.fvar_interpolation, FVarInterpolation::CornersPlus2);
  const std::string a = tmp("a.obj"), b = tmp("b.obj");
  write_mesh(m, a);
  const Mesh m2 = read_mesh(a, quiet());
  write_mesh(m2, b);
  EXPECT_EQ(slurp(a), slurp(b));
  ASSERT_EQ(m2.data.fvar.size(), 2u);
  EXPECT_EQ(m2.data.fvar[0].values, m.data.fvar[0].values);
  EXPECT_EQ(m2.data.fvar[0].corners, m.data.fvar[0].corners);
  EXPECT_EQ(m2.data.fvar[1].values, m.data.fvar[1].values);
  EXPECT_NE(slurp(a).find("f 2/5/1 3/6/1 6/9/2 5/8/2"), std::string::npos) << slurp(a);
  EXPECT_NE(slurp(a).find("t facevaryinginterpolateboundary 1/0/0 3"), std::string::npos);
}

const char* kPlyHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float nx\nproperty float ny\n"
    "property float nz\nproperty float u\nproperty float v\nproperty double quality\nproperty short s\n"
    "element face 2\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\nend_header\n";
const char* kPlyBody =
    "0 0 0 255 0 0 0 0 1 0 0 0.125 -3\n1 0 0 0 255 0 0 0 1 1 0 0.25 7\n"
    "1 1 0 0 0 255 0 0 1 1 1 0.5 -100\n0 1 0 10 20 30 0 0 1 0 1 1e-300 32000\n"
    "3 0 1 2 6 0 0 0.5 0 0.5 0.5\n3 0 2 3 6 0 0 0.5 0.5 0 0.75\n";

TEST(MeshDataIo, PlyVertexPropertiesAndCornerTexcoords) {
  const std::string in = tmp("props.ply");
  write_text(in, std::string(kPlyHeader) + kPlyBody);
  const Polygons p = read_polygons(in, quiet());
  ASSERT_EQ(p.data.vertex_attributes.size(), 10u);
  const char* names[] = {"red", "green", "blue", "nx", "ny", "nz", "u", "v", "quality", "s"};
  for (int i = 0; i < 10; ++i) EXPECT_EQ(p.data.vertex_attributes[i].name, names[i]);
  EXPECT_EQ(p.data.attribute("red")->type, PlyType::UInt8);
  EXPECT_EQ(p.data.attribute("quality")->type, PlyType::Float64);
  EXPECT_EQ(p.data.attribute("s")->values, (std::vector<double>{-3, 7, -100, 32000}));
  EXPECT_EQ(p.data.attribute("quality")->values[3], 1e-300);
  const FaceVarying& uv = *p.data.channel("uv");
  // Corners 0 and 3 at vertex 0 agree (0, 0): one value; at vertex 2, (0.5, 0.5) twice: one
  // value; vertex 0 of face 1... every vertex has one value except none: 4 values in all.
  EXPECT_EQ(uv.n_values(), 4);
  EXPECT_EQ(uv.corners[0], uv.corners[3]);
  EXPECT_EQ(uv.corners[2], uv.corners[4]);
  EXPECT_TRUE(uv.single_precision);
}

TEST(MeshDataIo, PlyRoundTripAsciiAndBinaryIsBitIdentical) {
  const std::string in = tmp("props2.ply");
  // A seam at vertex 2: its two corners disagree.
  std::string body = kPlyBody;
  body.replace(body.rfind("0.5 0.5 0 0.75"), 14, "0.6 0.5 0 0.75");
  write_text(in, std::string(kPlyHeader) + body);
  const Mesh m = read_mesh(in, quiet());
  EXPECT_EQ(m.data.channel("uv")->n_values(), 5);
  for (bool binary : {false, true}) {
    WriteOptions wo;
    wo.binary = binary;
    const std::string a = tmp(binary ? "a_bin.ply" : "a.ply"), b = tmp(binary ? "b_bin.ply" : "b.ply");
    write_mesh(m, a, wo);
    const Mesh m2 = read_mesh(a, quiet());
    write_mesh(m2, b, wo);
    EXPECT_EQ(slurp(a), slurp(b)) << binary;
    ASSERT_EQ(m2.data.vertex_attributes.size(), m.data.vertex_attributes.size());
    for (size_t i = 0; i < m.data.vertex_attributes.size(); ++i) {
      EXPECT_EQ(m2.data.vertex_attributes[i].name, m.data.vertex_attributes[i].name);
      EXPECT_EQ(m2.data.vertex_attributes[i].type, m.data.vertex_attributes[i].type);
      EXPECT_EQ(m2.data.vertex_attributes[i].values, m.data.vertex_attributes[i].values);
    }
    EXPECT_EQ(m2.data.fvar[0].values, m.data.fvar[0].values);
    EXPECT_EQ(m2.data.fvar[0].corners, m.data.fvar[0].corners);
    EXPECT_NE(slurp(a).find("property uchar red\n"), std::string::npos);
    EXPECT_NE(slurp(a).find("property list uchar float texcoord\n"), std::string::npos);
  }
}

TEST(MeshDataIo, PlyBrokenPropertiesNameTheLine) {
  auto err = [](const std::string& header, const std::string& body) {
    const std::string in = tmp("bad.ply");
    write_text(in, header + body);
    try {
      read_polygons(in, quiet());
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string body = kPlyBody;
  std::string short_tex = body;
  short_tex.replace(short_tex.rfind("6 0 0 0.5 0.5 0 0.75"), 20, "4 0 0 0.5 0.5");
  EXPECT_NE(err(kPlyHeader, short_tex).find("bad.ply:26: face texcoord list has 4 values for 3 corners"), std::string::npos)
      << err(kPlyHeader, short_tex);
  std::string nan_tex = body;
  nan_tex.replace(nan_tex.rfind("0.75"), 4, "nan");
  EXPECT_NE(err(kPlyHeader, nan_tex).find("bad.ply:26: face texcoord value is not finite"), std::string::npos);
  std::string dup = kPlyHeader;
  dup.replace(dup.find("property short s"), 16, "property short u");
  EXPECT_NE(err(dup, body).find("vertex property 'u' is declared twice"), std::string::npos);
  std::string int_tex = kPlyHeader;
  int_tex.replace(int_tex.find("uchar float texcoord"), 20, "uchar int texcoord");
  EXPECT_NE(err(int_tex, body).find("face texcoord values are not floating point"), std::string::npos);
}

TEST(MeshDataIo, BuildMeshKeepsCornersInTheMeshFaceOrder) {
  const std::string in = tmp("seam2.obj");
  write_text(in, std::string(kTwoQuads) + "f 1/1 2/2 5/3 4/4\nf 2/5 3/6 6/7 5/8\n");
  const Mesh m = read_mesh(in, quiet());
  ASSERT_EQ(m.data.channel("uv")->corners.size(), 8u);
  // Directly: vertex 4 (1-based 5) has vt 3 in face 0 and vt 8 in face 1.
  const Polygons p = to_polygons(m);
  for (size_t f = 0; f < p.n_faces(); ++f)
    for (int c = p.face_offsets[f]; c < p.face_offsets[f + 1]; ++c)
      if (p.face_vertices[c] == 4) {
        EXPECT_EQ(p.data.fvar[0].corners[c], f == 0 ? 2 : 7);
      }
}

TEST(MeshDataIo, WhatEachFormatCannotHoldIsNamed) {
  MeshData d;
  FaceVarying uv;
  uv.dim = 3;
  uv.values = {0, 0, 0, 1, 0, 0};
  uv.corners = {0, 1, 0};
  FaceVarying n = uv;
  n.name = "normal";
  d.fvar = {uv, n};
  d.vertex_attributes.push_back({"red", {1, 2, 3}, PlyType::UInt8});
  EXPECT_EQ(data_not_written(d, "a.obj"), "a.obj: .obj cannot hold 1 vertex attributes: not written");
  EXPECT_EQ(data_not_written(d, "a.ply"), "a.ply: .ply cannot hold face-varying 'normal' (3 components): not written");
  d.fvar[0].values[2] = 0.5;  // a texture w PLY cannot hold
  EXPECT_NE(data_not_written(d, "a.ply").find("face-varying 'uv' (3 components)"), std::string::npos);
  EXPECT_NE(data_not_written(d, "a.off").find("face-varying 'uv' (3 components), face-varying 'normal' (3 components), "
                                              "1 vertex attributes"),
            std::string::npos);
  EXPECT_EQ(data_not_written(MeshData{}, "a.off"), "");
}

}  // namespace
}  // namespace subdiv
