// osd_oracle: OpenSubdiv Far as the reference for our refinement (tests only), plus the
// meshes built in code and the Far comparison shared by the refine_* tests.
//
// The Far refiner is built from the same Mesh our code refines: same face-vertex lists,
// creases (by vertex pair), corners, holes, and Sdc options from the tags. Positions are
// interpolated with PrimvarRefinerReal<double>.
#pragma once

#include "far_refiner.h"
#include "test_mesh.h"
#include "mesh/mesh.h"
#include "mesh/mesh_io.h"
#include "subdiv/refine/refine.h"
#include "test_paths.h"

#include <gtest/gtest.h>

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <memory>
#include <stdexcept>
#include <vector>

namespace subdiv::test {

namespace osd = OpenSubdiv::Far;
namespace sdc = OpenSubdiv::Sdc;

struct OsdPoint {
  double p[3] = {0, 0, 0};
  void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const OsdPoint& s, double w) {
    p[0] += w * s.p[0];
    p[1] += w * s.p[1];
    p[2] += w * s.p[2];
  }
};

// A Far refiner for `mesh`, uniformly refined `levels` times (full topology kept).
inline std::unique_ptr<osd::TopologyRefiner> osd_refiner(const Mesh& mesh, int levels) {
  std::unique_ptr<osd::TopologyRefiner> r = far_base_refiner(mesh);
  osd::TopologyRefiner::UniformOptions uo(levels);
  uo.fullTopologyInLastLevel = true;
  r->RefineUniform(uo);
  return r;
}

// Positions of every level 0..max (level k at result[k]).
inline std::vector<std::vector<OsdPoint>> osd_interpolate(const osd::TopologyRefiner& r, const Mesh& mesh) {
  std::vector<std::vector<OsdPoint>> lv(r.GetMaxLevel() + 1);
  lv[0].resize(mesh.n_vertices());
  for (auto v : mesh.poly.vertices()) {
    const auto& p = mesh.poly.point(v);
    lv[0][v.idx()].p[0] = p[0];
    lv[0][v.idx()].p[1] = p[1];
    lv[0][v.idx()].p[2] = p[2];
  }
  osd::PrimvarRefinerReal<double> pr(r);
  for (int k = 1; k <= r.GetMaxLevel(); ++k) {
    lv[k].resize(r.GetLevel(k).GetNumVertices());
    OsdPoint* src = lv[k - 1].data();
    OsdPoint* dst = lv[k].data();
    pr.Interpolate(k, src, dst);
  }
  return lv;
}

// Far's limit positions of the last level (PrimvarRefiner::Limit; exact only where the
// vertex neighbourhood is stationary, see the oracle notes).
inline std::vector<OsdPoint> osd_limit(const osd::TopologyRefiner& r, const std::vector<OsdPoint>& last) {
  std::vector<OsdPoint> out(last.size());
  osd::PrimvarRefinerReal<double> pr(r);
  const OsdPoint* src = last.data();
  OsdPoint* dst = out.data();
  pr.Limit(src, dst);
  return out;
}

// ---- meshes built in code, and the comparison the refine_* tests share ----

inline void set_crease(Mesh& m, int a, int b, double s) {
  auto h = m.poly.find_halfedge(PolyMesh::VertexHandle(a), PolyMesh::VertexHandle(b));
  ASSERT_TRUE(h.is_valid());
  m.edge_sharpness[m.poly.edge_handle(h).idx()] = s;
}

inline Mesh cube_mesh() {
  return make_mesh({{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}},
                   {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}});
}

// An nx x ny grid of quads over [0,1]^2, z from `height` (open, with boundary).
inline Mesh grid_mesh(int nx, int ny, double (*height)(double, double) = nullptr) {
  std::vector<Vec3> pts;
  std::vector<std::vector<int>> faces;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = double(i) / nx, y = double(j) / ny;
      pts.push_back(Vec3(x, y, height ? height(x, y) : 0.0));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = j * (nx + 1) + i;
      faces.push_back({a, a + 1, a + nx + 2, a + nx + 1});
    }
  return make_mesh(pts, faces);
}

// Regular torus grid (every vertex valence 4), n x m quads.
inline Mesh torus_mesh(int n, int m, double R = 2.0, double r = 0.7) {
  std::vector<Vec3> pts;
  std::vector<std::vector<int>> faces;
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) {
      const double u = 2 * M_PI * i / n, v = 2 * M_PI * j / m;
      pts.push_back(Vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)));
    }
  auto id = [&](int i, int j) { return ((j + m) % m) * n + (i + n) % n; };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < n; ++i) faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return make_mesh(pts, faces);
}

// A closed mesh mixing triangles, quads and a pentagon (a capped pentagonal prism).
inline Mesh ngon_mesh() {
  std::vector<Vec3> pts;
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * M_PI * k / 5;
    pts.push_back(Vec3(std::cos(a), std::sin(a), -0.5));
  }
  for (int k = 0; k < 5; ++k) {
    const double a = 2 * M_PI * k / 5 + 0.3;
    pts.push_back(Vec3(0.8 * std::cos(a), 0.8 * std::sin(a), 0.6));
  }
  pts.push_back(Vec3(0.1, 0, 1.2));
  std::vector<std::vector<int>> faces{{4, 3, 2, 1, 0}};
  for (int k = 0; k < 5; ++k) faces.push_back({k, (k + 1) % 5, 5 + (k + 1) % 5, 5 + k});
  for (int k = 0; k < 5; ++k) faces.push_back({5 + k, 5 + (k + 1) % 5, 10});
  return make_mesh(pts, faces);
}

inline double bbox_diagonal(const Mesh& m) {
  Vec3 lo(1e300, 1e300, 1e300), hi(-1e300, -1e300, -1e300);
  for (auto v : m.poly.vertices()) {
    lo.minimize(m.poly.point(v));
    hi.maximize(m.poly.point(v));
  }
  return (hi - lo).norm();
}

inline double distance(const Vec3& a, const OsdPoint& b) {
  return std::sqrt((a[0] - b.p[0]) * (a[0] - b.p[0]) + (a[1] - b.p[1]) * (a[1] - b.p[1]) +
                   (a[2] - b.p[2]) * (a[2] - b.p[2]));
}

struct FarComparison {
  double max_error = 0;  // relative to the bounding-box diagonal
  int vertices = 0, faces = 0, holes = 0;
};

// Refine `mesh` K times with our code and with Far; expect identical counts, face-vertex
// lists, hole flags, and positions within 1e-12 of the bounding-box diagonal (1:1, since
// our vertex order is Far's).
inline FarComparison expect_matches_far(const Mesh& mesh, int K, const std::string& label) {
  FarComparison out;
  auto far = osd_refiner(mesh, K);
  auto lv = osd_interpolate(*far, mesh);
  SchemeOptions o;
  const Level base = level_from_mesh(mesh, &o);
  const std::vector<Vec3> pts = mesh_points(mesh);
  UniformRefiner R;
  R.refine(base, pts, o, K);
  const Level& L = R.level();
  const auto& FL = far->GetLevel(K);
  EXPECT_EQ(L.n_vertices, FL.GetNumVertices()) << label;
  EXPECT_EQ(L.n_edges(), FL.GetNumEdges()) << label;
  EXPECT_EQ(L.n_faces(), FL.GetNumFaces()) << label;
  if (L.n_vertices != FL.GetNumVertices() || L.n_faces() != FL.GetNumFaces()) return out;
  int face_mismatch = 0, hole_mismatch = 0;
  for (int f = 0; f < L.n_faces(); ++f) {
    auto fv = FL.GetFaceVertices(f);
    bool same = fv.size() == L.face_size(f);
    for (int i = 0; same && i < fv.size(); ++i) same = fv[i] == L.face_verts[L.face_begin(f) + i];
    face_mismatch += !same;
    hole_mismatch += FL.IsFaceHole(f) != L.is_hole(f);
    out.holes += L.is_hole(f);
  }
  EXPECT_EQ(face_mismatch, 0) << label << ": faces whose vertex list differs from Far's";
  EXPECT_EQ(hole_mismatch, 0) << label << ": hole flags differ from Far's";
  const double diag = bbox_diagonal(mesh);
  for (int v = 0; v < L.n_vertices; ++v)
    out.max_error = std::max(out.max_error, distance(R.points()[v], lv[K][v]) / diag);
  EXPECT_LE(out.max_error, 1e-12) << label;
  out.vertices = L.n_vertices;
  out.faces = L.n_faces();
  return out;
}

// Files of the shared OpenSubdiv shape set, sorted; hierarchical-edit shapes separately.
inline std::vector<std::string> shared_shapes(std::vector<std::string>* hedit = nullptr) {
  std::vector<std::string> out;
  const std::string dir = shared_dir() + "/models/opensubdiv";
  if (shared_dir().empty() || !std::filesystem::is_directory(dir)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".obj") continue;
    std::ifstream in(e.path());
    std::string line;
    bool edits = false;
    while (std::getline(in, line))
      if (line.rfind("t vertexedit", 0) == 0 || line.rfind("t edgeedit", 0) == 0 || line.rfind("t faceedit", 0) == 0)
        edits = true;
    if (edits) {
      if (hedit) hedit->push_back(e.path().string());
    } else {
      out.push_back(e.path().string());
    }
  }
  std::sort(out.begin(), out.end());
  if (hedit) std::sort(hedit->begin(), hedit->end());
  return out;
}

inline ReadOptions quiet_read(bool split) {
  ReadOptions o;
  o.split_nonmanifold = split;
  o.warn = [](const std::string&) {};
  return o;
}

}  // namespace subdiv::test
