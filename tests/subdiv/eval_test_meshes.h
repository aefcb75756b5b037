// Small closed meshes for the limit-evaluation tests, and their OpenSubdiv Far refiner.
#pragma once

#include "far_refiner.h"
#include "test_mesh.h"
#include "mesh/mesh.h"
#include "mesh/primitives.h"

#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

namespace subdiv::test {

// mesh/primitives' quad sphere (the cube with each face split k x k, projected to the unit
// sphere; EVs of valence 3 at the 8 cube corners), each vertex then moved by a little
// deterministic jitter in [-jitter, jitter]^3, in vertex order, when jitter > 0.
inline Mesh quad_sphere(int k, double jitter = 0.0) {
  Mesh m = make_quad_sphere(k);
  if (jitter > 0) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> J(-jitter, jitter);
    for (auto v : m.poly.vertices()) m.poly.point(v) += Vec3(J(rng), J(rng), J(rng));
  }
  return m;
}

// N-gonal prism: N side quads and two N-gon caps (EVs after one step), jittered.
inline Mesh prism(int N, double jitter = 0.05) {
  std::vector<Vec3> pts;
  std::vector<std::vector<int>> faces;
  std::mt19937 rng(N);
  std::uniform_real_distribution<double> J(-jitter, jitter);
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < N; ++i) {
      const double a = 2 * M_PI * i / N;
      pts.push_back(Vec3(std::cos(a) + J(rng), std::sin(a) + J(rng), (z ? 1.0 : -1.0) + J(rng)));
    }
  for (int i = 0; i < N; ++i) faces.push_back({i, (i + 1) % N, N + (i + 1) % N, N + i});
  std::vector<int> top, bottom;
  for (int i = 0; i < N; ++i) {
    top.push_back(N + i);
    bottom.push_back(N - 1 - i);
  }
  faces.push_back(top);
  faces.push_back(bottom);
  return make_mesh(pts, faces);
}

namespace osd = OpenSubdiv;

inline std::unique_ptr<osd::Far::TopologyRefiner> far_refiner(const Mesh& m) { return far_base_refiner(m); }

struct FarPoint {
  double p[3];
  void Clear() { p[0] = p[1] = p[2] = 0; }
  void AddWithWeight(const FarPoint& s, double w) {
    p[0] += w * s.p[0];
    p[1] += w * s.p[1];
    p[2] += w * s.p[2];
  }
};

// Limit positions and tangents of the vertices of Far's uniform level `level`.
struct FarLimit {
  std::vector<Vec3> P, T1, T2;
  // Far orders child vertices from parent vertices first (UniformOptions default), so the
  // child of base vertex v is vertex v of every level.
};
inline FarLimit far_limit(const Mesh& m, int level) {
  auto refiner = far_refiner(m);
  osd::Far::TopologyRefiner::UniformOptions uo(level);
  uo.fullTopologyInLastLevel = true;  // Limit() needs it
  refiner->RefineUniform(uo);
  std::vector<FarPoint> buf(refiner->GetNumVerticesTotal());
  int i = 0;
  for (auto v : m.poly.vertices()) {
    const Vec3& p = m.poly.point(v);
    buf[i++] = FarPoint{{p[0], p[1], p[2]}};
  }
  osd::Far::PrimvarRefinerReal<double> primvar(*refiner);
  FarPoint* src = buf.data();
  for (int l = 1; l <= level; ++l) {
    FarPoint* dst = src + refiner->GetLevel(l - 1).GetNumVertices();
    primvar.Interpolate(l, src, dst);
    src = dst;
  }
  const int n = refiner->GetLevel(level).GetNumVertices();
  std::vector<FarPoint> P(n), T1(n), T2(n);
  primvar.Limit(src, P, T1, T2);
  FarLimit out;
  for (int k = 0; k < n; ++k) {
    out.P.push_back(Vec3(P[k].p[0], P[k].p[1], P[k].p[2]));
    out.T1.push_back(Vec3(T1[k].p[0], T1[k].p[1], T1[k].p[2]));
    out.T2.push_back(Vec3(T2[k].p[0], T2[k].p[1], T2[k].p[2]));
  }
  return out;
}

}  // namespace subdiv::test
