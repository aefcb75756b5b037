// OpenSubdiv Bfr as an oracle for the limit evaluator: Bfr surfaces are exact on regular
// faces and converge with their approximation level near extraordinary features; Far's
// Limit() gives positions and tangents at vertices. Shared by the limit-evaluation tests.
#pragma once

#include "eval_test_meshes.h"
#include "subdiv/eval/limit_eval.h"

#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace subdiv::test {

namespace Bfr = OpenSubdiv::Bfr;

struct BfrEval {
  std::unique_ptr<osd::Far::TopologyRefiner> refiner;
  std::unique_ptr<Bfr::RefinerSurfaceFactory<>> factory;
  std::vector<double> points;
  BfrEval(const Mesh& m, int level) : refiner(far_refiner(m)) {
    Bfr::SurfaceFactory::Options o;
    o.SetApproxLevelSmooth(level).SetApproxLevelSharp(std::max(level, 6)).EnableCaching(false);
    factory = std::make_unique<Bfr::RefinerSurfaceFactory<>>(*refiner, o);
    for (auto v : m.poly.vertices())
      for (int c = 0; c < 3; ++c) points.push_back(m.poly.point(v)[c]);
  }
  struct Result {
    bool regular;
    Vec3 P, Du, Dv, Duu, Duv, Dvv;
  };
  // Evaluate several (u, v) of one face.
  std::vector<Result> eval(int f, const std::vector<std::array<double, 2>>& uvs) const {
    Bfr::Surface<double> s;
    if (!factory->InitVertexSurface(f, &s)) return {};  // a hole (no limit surface)
    std::vector<double> pp(3 * s.GetNumPatchPoints());
    s.PreparePatchPoints(points.data(), 3, pp.data(), 3);
    std::vector<Result> out;
    for (auto uv : uvs) {
      double P[3], Du[3], Dv[3], Duu[3], Duv[3], Dvv[3];
      s.Evaluate(uv.data(), pp.data(), 3, P, Du, Dv, Duu, Duv, Dvv);
      out.push_back({s.IsRegular(), Vec3(P[0], P[1], P[2]), Vec3(Du[0], Du[1], Du[2]), Vec3(Dv[0], Dv[1], Dv[2]),
                     Vec3(Duu[0], Duu[1], Duu[2]), Vec3(Duv[0], Duv[1], Duv[2]), Vec3(Dvv[0], Dvv[1], Dvv[2])});
    }
    return out;
  }
};

inline double rel(const Vec3& a, const Vec3& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

// Random points of the face plus points approaching each corner of each (sub-)face square
// geometrically (down to 2^-16), where EVs sit.
inline std::vector<std::array<double, 2>> sample_face(const LimitEvaluator& e, int f, int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0, 1);
  std::vector<std::array<double, 2>> uvs;
  const int size = e.face_size(f);
  const int udim = size == 4 ? 1 : (size < 10 ? 2 + (size > 4) : 1 + static_cast<int>(std::sqrt(size - 1.0)));
  const double side = size == 4 ? 1.0 : 0.5;
  for (int sub = 0; sub < (size == 4 ? 1 : size); ++sub) {
    const double u0 = size == 4 ? 0 : sub % udim, v0 = size == 4 ? 0 : sub / udim;
    for (int i = 0; i < n; ++i) uvs.push_back({u0 + side * U(rng), v0 + side * U(rng)});
    for (int c = 0; c < 4; ++c)
      for (int k = 1; k <= 16; k += 3) {
        const double a = std::ldexp(U(rng), -k), b = std::ldexp(U(rng), -k);
        const double x = (c == 1 || c == 2) ? 1 - a : a, y = c >= 2 ? 1 - b : b;
        uvs.push_back({u0 + side * x, v0 + side * y});
      }
  }
  return uvs;
}

struct Diff {
  double regular_P = 0, regular_D1 = 0, regular_D2 = 0, irregular_P = 0;
  double resolved_P = 0;  // irregular faces, points Bfr resolves by refinement (not Gregory)
  int regular = 0, irregular = 0;
};

inline Diff compare(const Mesh& m, const LimitEvaluator& ours, int level, int per_face) {
  BfrEval bfr(m, level);
  std::mt19937 rng(11);
  Diff d;
  for (int f = 0; f < ours.n_faces(); ++f) {
    if (ours.face_method(f) == FaceMethod::Hole) continue;
    auto uvs = sample_face(ours, f, per_face, rng);
    auto ref = bfr.eval(f, uvs);
    if (ref.empty()) continue;
    for (size_t i = 0; i < uvs.size(); ++i) {
      const LimitPoint p = ours.evaluate(f, uvs[i][0], uvs[i][1]);
      const auto& r = ref[i];
      if (r.regular) {
        ++d.regular;
        d.regular_P = std::max(d.regular_P, rel(p.P, r.P));
        d.regular_D1 = std::max({d.regular_D1, rel(p.Du, r.Du), rel(p.Dv, r.Dv)});
        d.regular_D2 = std::max({d.regular_D2, rel(p.Duu, r.Duu), rel(p.Duv, r.Duv), rel(p.Dvv, r.Dvv)});
      } else {
        ++d.irregular;
        d.irregular_P = std::max(d.irregular_P, rel(p.P, r.P));
        // Normalized (sub-)face coordinates and distance to the nearest corner: Bfr refines
        // to `level` and uses Gregory patches inside the last ring around an EV.
        const int size = ours.face_size(f);
        double x = uvs[i][0], y = uvs[i][1];
        if (size != 4) {
          x = 2 * (x - std::floor(x));
          y = 2 * (y - std::floor(y));
        }
        const double dist = std::max(std::min(x, 1 - x), std::min(y, 1 - y));
        if (dist >= std::ldexp(1.0, -(level - (size == 4 ? 1 : 2))))
          d.resolved_P = std::max(d.resolved_P, rel(p.P, r.P));
      }
    }
  }
  return d;
}

inline void check_against_bfr(const Mesh& m, const char* what) {
  SCOPED_TRACE(what);
  LimitEvaluator ours(m);
  for (int f = 0; f < ours.n_faces(); ++f) ASSERT_TRUE(ours.face_is_exact(f)) << f;
  const Diff d2 = compare(m, ours, 2, 4), d6 = compare(m, ours, 6, 4), d10 = compare(m, ours, 10, 4);
  if (d10.regular > 0) {
    EXPECT_LT(d10.regular_P, 1e-12);
    EXPECT_LT(d10.regular_D1, 1e-12);
    EXPECT_LT(d10.regular_D2, 1e-12);
  }
  ASSERT_GT(d10.irregular, 0);
  // Bfr converges to our surface as its level rises.
  EXPECT_LT(d6.irregular_P, d2.irregular_P);
  EXPECT_LT(d10.irregular_P, d6.irregular_P);
  EXPECT_LT(d10.resolved_P, 1e-10);
  std::printf(
      "%s: Bfr vs ours, irregular faces, max |dP| at levels 2, 6, 10: %.3g %.3g %.3g (points "
      "outside Bfr's last Gregory ring at level 10: %.3g); regular faces %.3g\n",
      what, d2.irregular_P, d6.irregular_P, d10.irregular_P, d10.resolved_P, d10.regular_P);
}

inline void check_vertex_limits(const Mesh& m, int level_needed, const char* what) {
  SCOPED_TRACE(what);
  LimitEvaluator ours(m);
  const FarLimit far = far_limit(m, level_needed);
  double eP = 0, eN = 0;
  for (int v = 0; v < static_cast<int>(m.n_vertices()); ++v) {
    const LimitPoint p = evaluate_at_vertex(ours, m, v);
    Vec3 n = p.at_ev ? p.normal_at_ev : OpenMesh::cross(p.Du, p.Dv).normalized();
    const int w = v;
    Vec3 nf = OpenMesh::cross(far.T1[w], far.T2[w]).normalized();
    eP = std::max(eP, rel(p.P, far.P[w]));
    eN = std::max(eN, (n - nf).norm());
  }
  EXPECT_LT(eP, 1e-12);
  EXPECT_LT(eN, 1e-12);
}

}  // namespace subdiv::test
